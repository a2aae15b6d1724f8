// The log formats as a registry: identify's --format choices, the guess from a file name and the
// reader of each come from their one registration line each.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "wayguide/estimators/log_formats.hpp"

namespace wayguide::estimators {
namespace {

TEST(LogFormats, EveryReaderIsRegisteredOnce) {
  const std::vector<std::string> names = log_formats().names();
  EXPECT_EQ(names, (std::vector<std::string>{"wayguide", "csv", "acsl", "nanobench", "ulog"}));
}

TEST(LogFormats, GuessesUlogFromItsExtensionAndOtherwiseTheDefault) {
  const LogFormatRegistry formats = log_formats();
  EXPECT_EQ(formats.guess("flights/log_1.ulg", kDefaultLogFormat), "ulog");
  EXPECT_EQ(formats.guess("results/paper/agsmc/timeseries.csv", kDefaultLogFormat), "wayguide");
  EXPECT_EQ(formats.guess("ulg", kDefaultLogFormat), "wayguide");  // no ".ulg" ending
}

TEST(LogFormats, AnUnknownFormatNamesTheKnownOnes) {
  try {
    (void)read_flight_log("log.txt", "px5");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown log format 'px5' (known: wayguide, csv, acsl, "
                                         "nanobench, ulog)"),
              std::string::npos)
        << e.what();
  }
}

TEST(LogFormats, CsvNeedsAMappingAndThePresetsStartFromTheirOwn) {
  const LogFormatRegistry formats = log_formats();
  EXPECT_THROW((void)formats.read("log.csv", "csv", std::nullopt, kDefaultMaxLogBytes),
               std::invalid_argument);
  EXPECT_FALSE(formats.find("csv")->base_mapping);
  ASSERT_TRUE(formats.find("acsl")->base_mapping);
  EXPECT_EQ(formats.find("acsl")->base_mapping("log.txt").time, mapping_preset("acsl").time);
}

}  // namespace
}  // namespace wayguide::estimators
