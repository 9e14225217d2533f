#pragma once
// The figures a benchmark or a campaign reports: a percentile of a sample, a
// value rounded to the precision it is stated with, and its text in a table.
#include <string>
#include <vector>

namespace vsgrasp::report {

// The p-quantile (0 <= p <= 1) of a sample: the sorted value at index
// round(p * (n - 1)), so always one of the values (p = 0.5 the median, 1 the
// largest). NaN for an empty sample, which the JSON writer turns into null.
double percentile(std::vector<double> sample, double p);

// v rounded to `decimals` places after the point (0: a whole number); NaN and
// infinities are returned as they are.
double rounded(double v, int decimals);

// v with `decimals` places and, after a space, its unit ("12.3 ms"), or
// `missing` alone when v is not finite.
std::string figure_text(double v, int decimals, const std::string& unit = "", const std::string& missing = "-");

}  // namespace vsgrasp::report
