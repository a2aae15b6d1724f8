// Fail closed: `wayguide identify` on hostile logs either fails (exit non-zero, the reason
// naming the channel, no model.yaml) or writes a model without a single non-finite number; a
// key given twice in a column mapping is an error; a log larger than the limit is refused before
// it is read.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "identify_cli.hpp"
#include "six_dof_flight.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/report.hpp"

namespace wayguide::estimators {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("wayguide_fail_closed_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string& good_csv() {
  static const std::string csv = [] {
    testing::ExcitationFlight f;
    f.duration = 30.0;
    f.paper_disturbance = false;
    return testing::excitation_flight_csv(f);
  }();
  return csv;
}

// What identify did with `csv`: its exit status, and every output checked for non-finite text.
struct Outcome {
  int rc = 0;
  bool model_written = false;
  std::string non_finite;  // the first output file holding nan or inf, if any
  std::string model;       // model.yaml, when written
};

// `lines`: --disturbance-sinusoids (the gains alone unless a test asks for the default's
// choice, which fits the structure four times).
Outcome identify_csv(const std::string& name, const std::string& csv, bool window = true,
                     const std::string& lines = "0") {
  const fs::path dir = temp_dir(name);
  std::ofstream(dir / "timeseries.csv", std::ios::binary) << csv;
  Outcome o;
  std::vector<std::string> args = {"identify",
                                   (dir / "timeseries.csv").string(),
                                   "--no-motion-detect",
                                   "--model",
                                   "paper",
                                   "--disturbance-sinusoids",
                                   lines,
                                   "-q",
                                   "--no-plots",
                                   "--out",
                                   (dir / "out").string()};
  if (window) args.insert(args.end(), {"--window", "3,30"});
  o.rc = run_cli(args);
  o.model_written = fs::exists(dir / "out" / "model.yaml");
  if (o.model_written) o.model = read(dir / "out" / "model.yaml");
  if (fs::exists(dir / "out")) {
    const std::regex non_finite(R"((^|[^a-z])(nan|inf)([^a-z]|$))", std::regex::icase);
    for (const auto& entry : fs::recursive_directory_iterator(dir / "out")) {
      if (!entry.is_regular_file()) continue;
      if (std::regex_search(read(entry.path()), non_finite)) {
        o.non_finite = entry.path().filename().string();
        break;
      }
    }
  }
  fs::remove_all(dir);
  return o;
}

// Either a clean failure or a finite model: never a model with NaN, never a failure that leaves
// a model behind.
void expect_fail_closed(const Outcome& o) {
  if (o.rc != 0) EXPECT_FALSE(o.model_written) << "failed, yet wrote model.yaml";
  else EXPECT_TRUE(o.model_written);
  EXPECT_EQ(o.non_finite, "") << "an output holds a non-finite number";
}

// The n-th data line's `column`-th field replaced by `value`.
std::string with_cell(std::string csv, std::size_t line, std::size_t column,
                      const std::string& value) {
  std::size_t begin = 0;
  for (std::size_t k = 0; k < line; ++k) begin = csv.find('\n', begin) + 1;
  for (std::size_t k = 0; k < column; ++k) begin = csv.find(',', begin) + 1;
  const std::size_t end = csv.find_first_of(",\n", begin);
  return csv.replace(begin, end - begin, value);
}

TEST(IdentifyFailClosed, ACleanLogGivesAFiniteModel) {
  const Outcome o = identify_csv("clean", good_csv());
  EXPECT_EQ(o.rc, 0);
  expect_fail_closed(o);
}

TEST(IdentifyFailClosed, AnOutlierOf1e300FailsOrStaysFinite) {
  // Line 1500 (t = 15 s), column 1: r_x.
  expect_fail_closed(identify_csv("outlier", with_cell(good_csv(), 1500, 1, "1e300")));
  // The same through the default's choice of disturbance lines.
  expect_fail_closed(
      identify_csv("outlier_lines", with_cell(good_csv(), 1500, 1, "1e300"), true, "auto"));
  // The setpoint too (column command_x).
  const std::string header = good_csv().substr(0, good_csv().find('\n'));
  std::size_t cmd_x = 0;
  for (std::size_t pos = 0; pos < header.find("command_x"); pos = header.find(',', pos) + 1)
    ++cmd_x;
  expect_fail_closed(identify_csv("outlier_sp", with_cell(good_csv(), 1500, cmd_x - 1, "1e300")));
}

TEST(IdentifyFailClosed, FlippedBytesFailOrStayFinite) {
  // One byte flipped at a spread of places in the data (each flip its own run).
  const std::string& csv = good_csv();
  const std::size_t first_data = csv.find('\n') + 1;
  for (const double where : {0.21, 0.5, 0.77}) {
    std::string bad = csv;
    const auto pos =
        first_data + static_cast<std::size_t>(where * static_cast<double>(csv.size() - first_data));
    bad[pos] = static_cast<char>(bad[pos] ^ 0x10);
    SCOPED_TRACE("flipped byte " + std::to_string(pos));
    expect_fail_closed(identify_csv("flip", bad));
  }
}

// Only x moves: x is identified, the other channels are marked unidentified with the reason
// (a guidance on this model keeps its nominal gains there), and no output holds a NaN.
TEST(IdentifyFailClosed, ALogWhereOnlyOneAxisMovesIdentifiesThatAxisAlone) {
  testing::ExcitationFlight f;
  f.duration = 30.0;
  f.paper_disturbance = false;
  f.amplitude = Eigen::Vector4d(0.1, 0.0, 0.0, 0.0);
  const Outcome o = identify_csv("one_axis", testing::excitation_flight_csv(f));
  ASSERT_EQ(o.rc, 0);
  expect_fail_closed(o);
  EXPECT_NE(o.model.find("identified_channels: [x]"), std::string::npos) << o.model;
  for (const char* c :
       {"  y:\n    identified: false\n    reason: ", "  z:\n    identified: false\n    reason: ",
        "  heading:\n    identified: false\n    reason: "})
    EXPECT_NE(o.model.find(c), std::string::npos) << c << o.model;
}

// The hostile ULog where only x moves (tests/data/hostile/): its other channels once came out
// with NaN standard errors and exit 0. Now x alone is identified, without a NaN anywhere.
TEST(IdentifyFailClosed, TheXOnlyUlogGivesAModelOfXAloneWithoutANaN) {
  const fs::path dir = temp_dir("x_only");
  const int rc = run_cli(
      {"identify", std::string(WAYGUIDE_TEST_DATA_DIR) + "/hostile/ulog-x-only-nan-model.ulg", "-q",
       "--out", (dir / "out").string()});
  ASSERT_EQ(rc, 0);
  const std::string model = read(dir / "out" / "model.yaml");
  EXPECT_NE(model.find("identified_channels: [x]"), std::string::npos) << model;
  EXPECT_EQ(model.find(".nan"), std::string::npos) << model;
  fs::remove_all(dir);
}

TEST(IdentifyFailClosed, OneTimeStampFarInTheFutureIsAnErrorNotAHugeResampling) {
  // The last row stamped 1e12 s: resampled at 0.01 s, 1e14 samples.
  const std::string& csv = good_csv();
  const std::size_t last = csv.rfind('\n', csv.size() - 2) + 1;
  std::string bad = csv;
  bad.replace(last, csv.find(',', last) - last, "1e12");
  const auto start = std::chrono::steady_clock::now();
  const Outcome o = identify_csv("future", bad, false);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_NE(o.rc, 0);
  expect_fail_closed(o);
  try {
    (void)resample(parse_delimited_log(bad, "future.csv", mapping_preset("wayguide")), 0.01);
    FAIL() << "no error";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("future.csv: resampling"), std::string::npos) << e.what();
  }
}

// The last gate, whatever the fit: a non-finite number in any output is an IdentificationError
// naming the channel and the value, and nothing is rendered.
TEST(IdentifyFailClosed, RenderingRefusesANonFiniteNumberNamingTheChannel) {
  Identification fit;
  for (auto& ch : fit.channels) {
    ch.estimated[kStiffness] = ch.estimated[kDamping] = true;
    ch.value[kStiffness] = 3.0;
    ch.value[kDamping] = 4.5;
    ch.standard_error[kStiffness] = ch.standard_error[kDamping] = 0.1;
    ch.validation.nrmse_position = ch.validation.nrmse_tracking_error = 0.1;
  }
  fit.disturbance.rho = 0.5;
  fit.disturbance.rho_quantile = 0.4;
  fit.step = 0.01;
  EXPECT_NO_THROW((void)render_outputs(fit, {"log.csv", "csv", ""}));
  fit.channels[1].standard_error[kStiffness] = std::nan("");
  fit.channels[3].validation.nrmse_position = std::numeric_limits<double>::infinity();
  try {
    (void)render_outputs(fit, {"log.csv", "csv", ""});
    FAIL() << "no error";
  } catch (const IdentificationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("channel y: stiffness_std = nan"), std::string::npos) << what;
    EXPECT_NE(what.find("channel heading: nrmse_position = inf"), std::string::npos) << what;
  }
  // Without a covariance, standard errors are left out, not written as NaN.
  fit.channels[3].validation.nrmse_position = 0.1;
  fit.has_standard_errors = false;
  const std::string yaml = model_yaml(fit, {"log.csv", "csv", ""});
  EXPECT_EQ(yaml.find("_std"), std::string::npos) << yaml;
}

// Free text in model.yaml reads back as it was written (quoted by yaml-cpp's emitter): a reason
// with a line break, quotes, a backslash, a tab and a '#', a log path with a colon and a space,
// a warning that starts like a list item.
TEST(IdentifyFailClosed, ModelYamlFreeTextReadsBackAsItWas) {
  Identification fit;
  for (auto& ch : fit.channels) {
    ch.identified = true;
    ch.estimated[kStiffness] = ch.estimated[kDamping] = true;
    ch.value[kStiffness] = 3.0;
    ch.value[kDamping] = 4.5;
    ch.validation.nrmse_position = ch.validation.nrmse_tracking_error = 0.1;
  }
  fit.disturbance.rho = 0.5;
  fit.disturbance.rho_quantile = 0.4;
  fit.step = 0.01;
  fit.has_standard_errors = false;
  const std::string reason = "no stiffness:\n  the \"x\" channel\\ held\tstill # at rest";
  const std::string log = "C:\\flights/a b: 1.csv";
  const std::string warning = "- looks like a list item: [1, 2]";
  fit.channels[2].identified = false;
  fit.channels[2].reason = reason;
  fit.warnings = {warning};
  const YAML::Node read = YAML::Load(model_yaml(fit, {log, "csv", ""}));
  EXPECT_EQ(read["channels"]["z"]["reason"].as<std::string>(), reason);
  EXPECT_EQ(read["source"].as<std::string>(), log);
  EXPECT_EQ(read["warnings"][0].as<std::string>(), warning);
}

TEST(ColumnMappingFailClosed, ADuplicateKeyIsAnErrorWithBothLines) {
  try {
    (void)parse_column_mapping("time: t\nposition: [x, y, z]\ntime: u\n", "m.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "m.yaml:3: 'time': duplicate key (first at line 1)");
  }
  EXPECT_THROW((void)parse_column_mapping("preset: acsl\npreset: nanobench\n", "m.yaml"),
               std::invalid_argument);
}

TEST(ColumnMappingFailClosed, ACountPastItsRangeOrNotWholeIsAnErrorNamingTheKey) {
  // 21474836482 once reached an int conversion past its range (found by fuzz_column_mapping).
  for (const char* value : {"21474836482", "2.5", "-1", "1001"}) {
    try {
      (void)parse_column_mapping(std::string("time: t\nbracket_prefix_fields: ") + value + "\n",
                                 "m.yaml");
      FAIL() << value << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'bracket_prefix_fields' must be a whole number"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("m.yaml"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(
      parse_column_mapping("time: t\nbracket_prefix_fields: 3\n", "m.yaml").bracket_prefix_fields,
      3);
}

TEST(LogSizeLimit, ALogLargerThanTheLimitIsRefusedBeforeItIsRead) {
  const fs::path dir = temp_dir("size");
  std::ofstream(dir / "timeseries.csv", std::ios::binary) << good_csv();
  const auto size = fs::file_size(dir / "timeseries.csv");
  try {
    (void)read_delimited_log((dir / "timeseries.csv").string(), mapping_preset("wayguide"),
                             size - 1);
    FAIL() << "no error";
  } catch (const LogError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("timeseries.csv: " + std::to_string(size) + " bytes"), std::string::npos)
        << what;
    EXPECT_NE(what.find("more than the limit of " + std::to_string(size - 1) + " bytes"),
              std::string::npos)
        << what;
    // The library names no command-line flag; the command does (below).
    EXPECT_EQ(what.find("--max-log-mb"), std::string::npos) << what;
  }
  EXPECT_GT(read_delimited_log((dir / "timeseries.csv").string(), mapping_preset("wayguide"), size)
                .size(),
            1000);
  // Through the command: a limit of 0 MB refuses any log, exit non-zero, nothing written.
  std::string err;
  EXPECT_NE(run_cli({"identify", (dir / "timeseries.csv").string(), "--max-log-mb", "0", "-q",
                     "--out", (dir / "out").string()},
                    &err),
            0);
  EXPECT_NE(err.find("bytes for a log (raise it with --max-log-mb)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
