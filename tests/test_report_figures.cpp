// vsgrasp_report (common/report): the one percentile of the benchmarks, the
// rounding of reported figures, their table text ({fmt}) and the JSON writer.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"

using namespace vsgrasp::report;

TEST(ReportFigures, PercentileIsTheSampleValueAtTheRoundedIndex) {
  const std::vector<double> v = {5, 1, 4, 2, 3};  // sorted: 1 2 3 4 5
  EXPECT_EQ(percentile(v, 0.0), 1);
  EXPECT_EQ(percentile(v, 0.5), 3);
  EXPECT_EQ(percentile(v, 1.0), 5);
  EXPECT_EQ(percentile(v, 0.99), 5);  // index round(3.96) = 4
  EXPECT_EQ(percentile(v, 0.3), 2);   // index round(1.2) = 1
  EXPECT_EQ(percentile({1, 2, 3, 4}, 0.5), 3);  // round(1.5) = 2: the upper middle
  EXPECT_EQ(percentile({7}, 0.95), 7);
  EXPECT_EQ(percentile(v, 2.0), 5);  // p clamped to [0, 1]
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(ReportFigures, RoundedAndFigureText) {
  EXPECT_EQ(rounded(12.3456, 2), 12.35);
  EXPECT_EQ(rounded(-0.125, 0), -0.0);
  EXPECT_EQ(rounded(1234.5, -2), 1200);
  EXPECT_TRUE(std::isnan(rounded(std::nan(""), 3)));
  EXPECT_EQ(figure_text(150.7, 0), "151");
  EXPECT_EQ(figure_text(3.14159, 2, "ms"), "3.14 ms");
  EXPECT_EQ(figure_text(std::nan(""), 2, "ms"), "-");
  EXPECT_EQ(figure_text(INFINITY, 1, "", "never"), "never");
}

TEST(ReportJson, KeysInOrderNanAsNullWholeNumbersAsIntegers) {
  Json j;
  j["zeta"] = 1;
  j["alpha"] = std::nan("");
  j["count"] = whole_number(41.6);
  j["none"] = whole_number(std::nan(""));
  j["text"] = "bad \xff byte";
  std::ostringstream os;
  write_json(os, j);
  EXPECT_EQ(os.str(), "{\n  \"zeta\": 1,\n  \"alpha\": null,\n  \"count\": 42,\n  \"none\": null,\n"
                      "  \"text\": \"bad \xef\xbf\xbd byte\"\n}\n");
  EXPECT_TRUE(Json::parse(os.str()).at("count").is_number_integer());  // "42", not "42.0"
  EXPECT_TRUE(Json::parse(os.str()).at("zeta").is_number_integer());
}
