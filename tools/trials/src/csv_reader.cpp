#include "vsgrasp/trials/csv_reader.hpp"

#include <stdexcept>

namespace vsgrasp::trials {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

std::vector<CsvRow> read_csv(std::istream& is) {
  std::string line;
  std::vector<CsvRow> rows;
  if (!std::getline(is, line)) return rows;
  const std::vector<std::string> header = split_csv_line(line);
  int n = 1;
  while (std::getline(is, line)) {
    ++n;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != header.size())
      throw std::runtime_error("CSV line " + std::to_string(n) + ": " + std::to_string(f.size()) + " fields, the header has " +
                               std::to_string(header.size()));
    CsvRow r;
    for (std::size_t i = 0; i < f.size(); ++i) r[header[i]] = f[i];
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace vsgrasp::trials
