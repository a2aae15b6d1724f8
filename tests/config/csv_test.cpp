// CSV cells as every result file writes them, and lines as the campaign runner reads them back.
#include "wayguide/config/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "wayguide/config/number_format.hpp"

namespace wayguide::config {
namespace {

TEST(CsvCells, TextWithCommasQuotesAndLineBreaksSplitsBackToItself) {
  const std::vector<std::string> texts = {"plain", "a,b", "say \"hi\"", "", "\"", ",,", "x\"y,z"};
  std::string line;
  for (std::size_t i = 0; i < texts.size(); ++i) line += (i ? "," : "") + csv_field(texts[i]);
  EXPECT_EQ(split_csv_line(line), texts) << line;
  // A line break cannot live in a field of a line-based file: it becomes a space.
  EXPECT_EQ(split_csv_line(csv_field("two\nlines")), std::vector<std::string>{"two lines"});
}

TEST(CsvCells, PlainTextIsLeftUnquoted) {
  EXPECT_EQ(csv_field("completed"), "completed");
  EXPECT_EQ(csv_quoted("completed"), "\"completed\"");
}

TEST(CsvCells, NDelimitersMakeNPlusOneFields) {
  EXPECT_EQ(split_csv_line(""), std::vector<std::string>{""});
  EXPECT_EQ(split_csv_line(",,"), (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(split_csv_line("a;b", ';'), (std::vector<std::string>{"a", "b"}));
}

TEST(CsvCells, NumbersAreShortestRoundTripAndNonFiniteIsEmpty) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.0588})
    EXPECT_EQ(std::stod(csv_number(v)), v) << csv_number(v);
  EXPECT_EQ(csv_number(0.1), "0.1");
  EXPECT_EQ(format_number(3.0), "3");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::infinity()), "");
}

}  // namespace
}  // namespace wayguide::config
