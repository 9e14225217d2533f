#pragma once
// Reads back what csv_writer writes (RFC 4180 quoting): a header line and
// rows, each row as column name -> text.
#include <istream>
#include <map>
#include <string>
#include <vector>

namespace vsgrasp::trials {

// One line split into fields ("a,\"b,c\",d" -> a | b,c | d).
std::vector<std::string> split_csv_line(const std::string& line);

using CsvRow = std::map<std::string, std::string>;
// Rows of a CSV with a header; a row with another number of fields than the
// header throws std::runtime_error naming its line.
std::vector<CsvRow> read_csv(std::istream& is);

}  // namespace vsgrasp::trials
