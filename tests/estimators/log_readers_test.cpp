#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/ulog.hpp"

namespace wayguide::estimators {
namespace {

const std::string kData = WAYGUIDE_TEST_DATA_DIR;

std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ColumnMapping simple_mapping() {
  return parse_column_mapping(
      "time: t\nposition: [x, y, z]\nsetpoint: [sx, sy, sz]\nheading: psi\nsetpoint_heading: "
      "spsi\n",
      "mapping.yaml");
}

std::string simple_log(int rows, double dt = 0.01) {
  std::ostringstream o;
  o << "t,x,y,z,psi,sx,sy,sz,spsi\n";
  for (int k = 0; k < rows; ++k) {
    const double t = k * dt;
    o << t << "," << 0.1 * t << ",0,1," << 0.01 * k << ",1,0,1,0\n";
  }
  return o.str();
}

bool any_contains(const std::vector<std::string>& lines, const std::string& needle) {
  for (const auto& l : lines) {
    if (l.find(needle) != std::string::npos) return true;
  }
  return false;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(UlogReader, ReadsTheWholeSampleWithoutError) {
  const UlogFile u = read_ulog(kData + "/px4-ulog/sample_log_small.ulg");
  EXPECT_TRUE(u.warnings.empty());
  const UlogTopic* lp = u.topic("vehicle_local_position");
  ASSERT_NE(lp, nullptr);
  EXPECT_EQ(lp->size(), 636u);
  EXPECT_TRUE(lp->has_field("vx"));
  EXPECT_GT(u.topics.size(), 50u);
  // Nested types are flattened with dotted names.
  const UlogTopic* triplet = u.topic("position_setpoint_triplet");
  ASSERT_NE(triplet, nullptr);
  EXPECT_TRUE(triplet->has_field("current.x"));
  // Timestamps of a topic increase.
  const auto t = lp->column("timestamp");
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_GT(t[i], t[i - 1]);
}

TEST(UlogReader, LoggedMessagesAreExactlyThoseOfTheReferenceList) {
  const UlogFile u = read_ulog(kData + "/px4-ulog/sample_log_small.ulg");
  EXPECT_EQ(u.messages_text(), slurp(kData + "/px4-ulog/sample_log_small_messages.txt"));
}

TEST(UlogReader, RejectsAFileWithoutTheMagic) {
  const std::string e = error_of([] { parse_ulog("not a ulog file at all", "bad.ulg"); });
  EXPECT_NE(e.find("bad.ulg"), std::string::npos);
  EXPECT_NE(e.find("magic"), std::string::npos);
}

TEST(UlogReader, WarnsAboutATruncatedLastMessage) {
  const std::string bytes = slurp(kData + "/px4-ulog/sample_log_small.ulg");
  const UlogFile u = parse_ulog(bytes.substr(0, bytes.size() - 7), "cut.ulg");
  ASSERT_FALSE(u.warnings.empty());
  EXPECT_NE(u.warnings.front().find("truncated"), std::string::npos);
}

TEST(UlogReader, FlightRecordTakesLocalPositionAndTheSetpointTriplet) {
  const UlogFile u = read_ulog(kData + "/px4-ulog/sample_log_small.ulg");
  const FlightRecord r = flight_record_from_ulog(u, "sample.ulg");
  EXPECT_NE(r.source.find("position_setpoint_triplet"), std::string::npos);
  EXPECT_GT(r.size(), 100);
  EXPECT_TRUE(r.position.allFinite());
  EXPECT_TRUE(r.setpoint.allFinite());
  for (Eigen::Index k = 1; k < r.size(); ++k) ASSERT_GT(r.t(k), r.t(k - 1));
}

TEST(AcslPreset, ReadsTheExcerptZUpWithSetpointDerivatives) {
  const FlightRecord r =
      read_flight_log(kData + "/acsl-x8/log_20240613_115633_excerpt.log", "acsl");
  EXPECT_EQ(r.size(), 151);
  EXPECT_TRUE(r.has_setpoint_velocity);
  EXPECT_TRUE(r.has_setpoint_acceleration);
  // In flight the logged z is about −1 m (z down); read z-up it is about +1 m.
  EXPECT_GT(r.position.col(2).mean(), 0.5);
  EXPECT_GT(r.setpoint.col(2).mean(), 0.5);
  for (Eigen::Index k = 1; k < r.size(); ++k) ASSERT_GT(r.t(k), r.t(k - 1));
}

TEST(NanobenchPreset, ReadsTheExcerptWithHeadingInRadians) {
  const FlightRecord r = read_flight_log(kData + "/nanobench/pid_aligned_excerpt.csv", "nanobench");
  EXPECT_EQ(r.size(), 201);
  EXPECT_LT(r.position.col(3).cwiseAbs().maxCoeff(), 0.5);  // a few degrees, in rad
  EXPECT_TRUE(any_contains(r.warnings, "heading: rate not logged"));
  EXPECT_FALSE(r.has_setpoint_velocity);
}

TEST(CsvMapping, ConvertsDegreesMillimetresAndZDown) {
  ColumnMapping m = simple_mapping();
  apply_mapping_override(m, "angles_in_degrees=true");
  apply_mapping_override(m, "length_scale=0.001");
  apply_mapping_override(m, "z_down=true");
  const FlightRecord r = parse_delimited_log(simple_log(20), "log.csv", m);
  EXPECT_NEAR(r.position(0, 2), -0.001, 1e-12);
  EXPECT_NEAR(r.position(10, 3), 0.1 * M_PI / 180.0, 1e-12);
}

TEST(CsvQuoting, AQuotedHeaderAndAByteOrderMarkReadAsThePlainLog) {
  const std::string plain = simple_log(20);
  const FlightRecord expected = parse_delimited_log(plain, "log.csv", simple_mapping());
  // RFC 4180: every header field quoted, one with a doubled quote, a quoted number; and the
  // UTF-8 byte-order mark a spreadsheet writes first.
  std::string quoted =
      "\xEF\xBB\xBF\"t\",\"x\",\"y\",\"z\", \"psi\" ,\"sx\",\"sy\",\"sz\",\"spsi\"\r\n" +
      plain.substr(plain.find('\n') + 1);
  const std::size_t second_row = quoted.find('\n', quoted.find('\n') + 1) + 1;
  quoted.insert(second_row, "\"");
  quoted.insert(quoted.find(',', second_row), "\"");
  const FlightRecord r = parse_delimited_log(quoted, "quoted.csv", simple_mapping());
  ASSERT_EQ(r.t.size(), expected.t.size());
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_EQ(r.t(k), expected.t(k));
    EXPECT_EQ(r.position.row(k), expected.position.row(k));
    EXPECT_EQ(r.setpoint.row(k), expected.setpoint.row(k));
  }
  // A quoted name keeps its delimiter and its doubled quote.
  ColumnMapping m = simple_mapping();
  apply_mapping_override(m, "time=time, \"s\"");
  const std::string odd =
      "\"time, \"\"s\"\"\",x,y,z,psi,sx,sy,sz,spsi\n" + plain.substr(plain.find('\n') + 1);
  EXPECT_EQ(parse_delimited_log(odd, "odd.csv", m).t.size(), expected.t.size());
}

TEST(CsvMapping, UnknownKeyIsAnErrorNamingIt) {
  const std::string e =
      error_of([] { parse_column_mapping("time: t\nposition_x: a\n", "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:2"), std::string::npos);
  EXPECT_NE(e.find("position_x"), std::string::npos);
}

TEST(CsvMapping, MissingColumnIsAnErrorNamingItAndTheHeader) {
  ColumnMapping m = simple_mapping();
  apply_mapping_override(m, "position=x:y:altitude");
  const std::string e = error_of([&] { parse_delimited_log(simple_log(20), "log.csv", m); });
  EXPECT_NE(e.find("altitude"), std::string::npos);
  EXPECT_NE(e.find("the header has"), std::string::npos);
}

TEST(BadLogs, TimeGoingBackwardsIsAnErrorNamingTheLine) {
  std::string log = simple_log(20);
  log += "0.05,0,0,1,0,1,0,1,0\n";
  const std::string e = error_of([&] { parse_delimited_log(log, "log.csv", simple_mapping()); });
  EXPECT_NE(e.find("line 22"), std::string::npos);
  EXPECT_NE(e.find("backwards"), std::string::npos);
}

TEST(BadLogs, NanRowsAreDroppedWithACountedWarning) {
  std::string log = simple_log(20);
  log += "0.2,nan,0,1,0,1,0,1,0\n0.21,,0,1,0,1,0,1,0\n0.22,0,0,1,0,1,0,1,0\n";
  const FlightRecord r = parse_delimited_log(log, "log.csv", simple_mapping());
  EXPECT_EQ(r.size(), 21);
  EXPECT_TRUE(any_contains(r.warnings, "2 rows dropped"));
}

TEST(BadLogs, RepeatedTimeStampsAreDroppedWithAWarning) {
  std::string log = simple_log(20);
  log += "0.19,0,0,1,0,1,0,1,0\n";
  const FlightRecord r = parse_delimited_log(log, "log.csv", simple_mapping());
  EXPECT_EQ(r.size(), 20);
  EXPECT_TRUE(any_contains(r.warnings, "repeated time stamp"));
}

TEST(BadLogs, GapIsAWarningAndResamplingBridgesIt) {
  std::string log = simple_log(20);
  log += "1.0,0.1,0,1,0.2,1,0,1,0\n";
  FlightRecord r = parse_delimited_log(log, "log.csv", simple_mapping());
  EXPECT_TRUE(any_contains(r.warnings, "gap of"));
  const FlightRecord u = resample(r, 0.01);
  EXPECT_EQ(u.size(), 101);
  EXPECT_TRUE(u.position.allFinite());
}

TEST(BadLogs, TooShortLogIsAnError) {
  const std::string e =
      error_of([] { parse_delimited_log(simple_log(5), "log.csv", simple_mapping()); });
  EXPECT_NE(e.find("only 5 valid rows"), std::string::npos);
}

TEST(BadLogs, TooShortToIdentifyFromIsAnError) {
  PreprocessOptions pre;
  pre.detect_motion = false;
  const FlightRecord r = parse_delimited_log(simple_log(200), "log.csv", simple_mapping());
  const std::string e = error_of([&] { preprocess(r, pre); });
  EXPECT_NE(e.find("log too short"), std::string::npos);
}

TEST(Preprocess, SetpointThatNeverMovesIsAnErrorWhenDetectingMotion) {
  const FlightRecord r = parse_delimited_log(simple_log(200), "log.csv", simple_mapping());
  const std::string e = error_of([&] { select_moving_segment(r, 0.02, 1.0); });
  EXPECT_NE(e.find("never moves"), std::string::npos);
}

TEST(Preprocess, SplitKeepsTheLastFractionForValidation) {
  const FlightRecord r = parse_delimited_log(simple_log(1000), "log.csv", simple_mapping());
  const auto [id, val] = split_for_validation(r, 0.3);
  EXPECT_EQ(id.size(), 700);
  EXPECT_EQ(val.size(), 300);
  EXPECT_DOUBLE_EQ(val.t(0), r.t(700));
}

}  // namespace
}  // namespace wayguide::estimators
