// Real flight logs end to end from the command line (tests/data/: excerpts of the ACSL X8, the
// NanoBench Crazyflie and a PX4 ULog, with their licences): each is identified per channel,
// what a log cannot determine is marked so, and two parts of one flight agree within their
// standard errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"

namespace wayguide::estimators {
namespace {

namespace fs = std::filesystem;

const std::string kData = WAYGUIDE_TEST_DATA_DIR;

struct Cli {
  int rc = 0;
  std::string out;  // stdout
  std::string err;  // stderr
};

Cli run_cli(const std::vector<std::string>& args) {
  CLI::App app("wayguide");
  static const cli::Plugins plugins = cli::make_plugins();  // outlives the parse
  cli::add_identify_command(app, plugins);
  std::vector<std::string> argv = args;
  std::reverse(argv.begin(), argv.end());  // CLI11 takes a reversed vector
  Cli r;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    r.rc = e.get_exit_code();
  }
  r.err = ::testing::internal::GetCapturedStderr();
  r.out = ::testing::internal::GetCapturedStdout();
  return r;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("wayguide_real_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The ACSL X8's trajectory (take-off, the stadium-like trajectory, hover, landing) in the
// documented window: every channel is identified or refused with a reason, no gain sits on a
// bound unflagged, and nothing says "nan" or lets the solver's log through.
TEST(RealLogs, AcslFlightIsIdentifiedPerChannelFromTheCli) {
  const fs::path dir = temp_dir("acsl");
  // The gains alone (the lines' choice is tested on its own; under the sanitizers it triples
  // this test's time).
  const Cli r = run_cli({"identify", kData + "/acsl-x8/log_20240613_115633_flight.log", "--format",
                         "acsl", "--model", "feedforward-integral", "--disturbance-sinusoids", "0",
                         "--window", "9.6,28.5", "--out", (dir / "out").string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string model = read(dir / "out" / "model.yaml");
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  EXPECT_EQ(model.find(".nan"), std::string::npos) << model;
  // Ceres and glog stay quiet without --verbose (their lines start "W1217 ", "E1217 ", ...).
  EXPECT_FALSE(std::regex_search(r.err, std::regex(R"((^|\n)[IWEF]\d{4} )"))) << r.err;
  // The yaw loop acts on yaw directly: its stiffness is K_P,rot,z = 10 of the gains that flew.
  EXPECT_NE(model.find("  heading:\n    identified: true\n    stiffness: "), std::string::npos);
  for (const char* c : {"x", "y", "z", "heading"})
    EXPECT_NE(model.find(std::string("  ") + c + ":\n    identified: "), std::string::npos) << c;
  // A gain at a bound is in the model, next to the gain.
  if (model.find("(at its ") != std::string::npos || r.err.find("(at its ") != std::string::npos)
    EXPECT_NE(model.find("at_bound: ["), std::string::npos);
  fs::remove_all(dir);
}

/// The NanoBench flight in two halves of 15 s (same vehicle, same gains, different motion).
FlightRecord nanobench() {
  return read_flight_log(kData + "/nanobench/pid_aligned_flight.csv", "nanobench");
}

struct Half {
  std::pair<FlightRecord, FlightRecord> parts;
  FlightRecord whole;
};

Half nanobench_half(double from, double to) {
  PreprocessOptions pre;
  const double t0 = 1772687505.47;
  pre.t_begin = t0 + from;
  pre.t_end = t0 + to;
  const FlightRecord log = nanobench();
  return {preprocess(log, pre), preprocess_whole(log, pre)};
}

/// The fit's equation-error stage alone as a model: the plain least-squares fit of the PID loop
/// (acceleration on position error and rate), no output error.
Identification least_squares_model(const Identification& fit) {
  Identification ls = fit;
  for (ChannelFit& ch : ls.channels)
    if (ch.identified) ch.value = ch.initial_guess;
  return ls;
}

// The Crazyflie flies a circle at 1 rad/s, which its validation part continues: disturbance
// lines at that frequency "predict" it better, but they are the setpoint's own response (the x
// stiffness falls from 5.7 ± 0.2 to 2.2 ± 0.5 with three), and the choice refuses them because
// they leave the gains less determined.
TEST(RealLogs, LinesAtAPeriodicReferencesFrequencyAreRefusedAsCollinear) {
  const Half h = nanobench_half(3.0, 32.0);
  IdentifyOptions o;
  o.max_disturbance_sinusoids = kDefaultMaxDisturbanceSinusoids;
  StructureSelection sel;
  const Identification fit =
      identify_best_structure(h.parts.first, h.parts.second, o, sel, {ModelOptions{}});
  ASSERT_EQ(sel.candidates.size(), 4u);
  EXPECT_EQ(sel.chosen, 0u);
  EXPECT_EQ(sel.candidates[0].disturbance_sinusoids, 0);
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_EQ(sel.candidates[i].disturbance_sinusoids, static_cast<int>(i));
    EXPECT_FALSE(sel.candidates[i].fitted);
    EXPECT_NE(sel.candidates[i].reason.find("collinear with the setpoint's response"),
              std::string::npos)
        << sel.candidates[i].reason;
  }
  EXPECT_FALSE(fit.channels[0].disturbance_model.has_value());
  EXPECT_NEAR(fit.channels[0].value[kStiffness], 5.66, 0.05);
}

TEST(RealLogs, TwoPartsOfTheNanobenchFlightAgreeWithinTheirStandardErrors) {
  const Half a = nanobench_half(3.0, 18.0);
  const Half b = nanobench_half(18.0, 33.0);
  const Identification fa = identify(a.parts.first, a.parts.second, IdentifyOptions{});
  const Identification fb = identify(b.parts.first, b.parts.second, IdentifyOptions{});
  int compared = 0;
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& x = fa.channels[c];
    const ChannelFit& y = fb.channels[c];
    if (!x.identified || !y.identified) continue;
    for (int i : {kStiffness, kDamping}) {
      bool flagged = false;
      for (const auto& h : x.at_bound) flagged = flagged || h.parameter == i;
      for (const auto& h : y.at_bound) flagged = flagged || h.parameter == i;
      if (flagged) continue;  // a gain on a bound has no standard error worth comparing
      const double combined = std::hypot(x.standard_error[i], y.standard_error[i]);
      std::cout << x.name << " " << parameter_name(i) << ": " << x.value[i] << " ± "
                << x.standard_error[i] << " and " << y.value[i] << " ± " << y.standard_error[i]
                << ": " << std::abs(x.value[i] - y.value[i]) / combined
                << " combined standard errors\n";
      EXPECT_LE(std::abs(x.value[i] - y.value[i]), 3.0 * combined)
          << x.name << " " << parameter_name(i);
      ++compared;
    }
  }
  EXPECT_GE(compared, 4);  // x and y at least
  // The yaw setpoint stays constant: heading is refused with the reason.
  EXPECT_FALSE(fa.channels[3].identified);
  EXPECT_NE(fa.channels[3].reason.find("setpoint does not move"), std::string::npos);
}

// Fitted on one half and scored on the other, the tracking-error NRMSE is no worse than the plain
// least-squares fit of the PID loop in x and y. With shooting segments of 8 s: the free run that
// scores the other half is closer to a fit over long segments; with the default 4 s the fit is
// 3.6 % worse than least squares in x and 0.4 % better in y (docs/identification.md).
TEST(RealLogs, CrossFlightTrackingErrorIsNoWorseThanAPlainLeastSquaresFit) {
  const Half a = nanobench_half(3.0, 18.0);
  const Half b = nanobench_half(18.0, 33.0);
  IdentifyOptions o;
  o.shooting_segment_s = 8.0;
  Identification fit = identify(a.parts.first, a.parts.second, o);
  Identification ls = least_squares_model(fit);
  evaluate_other_flight(fit, b.whole);
  evaluate_other_flight(ls, b.whole);
  for (int c : {0, 1}) {
    ASSERT_TRUE(fit.channels[c].other_flight);
    const double ours = fit.channels[c].other_flight->nrmse_tracking_error;
    const double plain = ls.channels[c].other_flight->nrmse_tracking_error;
    std::cout << fit.channels[c].name << ": NRMSE of the tracking error on the other half " << ours
              << " (least squares " << plain << ")\n";
    EXPECT_LE(ours, plain) << fit.channels[c].name;
  }
}

// The PX4 ULog whose position setpoint moves (a climb to 2 m and back, from PX4's own test
// logs): its topics are listed, and it is read end to end. Only z moves in this 10 Hz log, and
// its fit puts the damping at its bound (stiffness 188 1/s²): not a model to design on, so no
// channel is identified, each with its reason, and nothing is written.
TEST(RealLogs, Px4UlogListsItsTopicsAndIsRefusedWithEachChannelsReason) {
  const std::string log = kData + "/px4-ulog/sample_px4_events_position.ulg";
  const Cli topics = run_cli({"identify", log, "--list-topics"});
  ASSERT_EQ(topics.rc, 0) << topics.err;
  EXPECT_NE(topics.out.find("vehicle_local_position  313 samples"), std::string::npos)
      << topics.out;
  EXPECT_NE(topics.out.find("trajectory_setpoint"), std::string::npos) << topics.out;

  const fs::path dir = temp_dir("px4");
  const Cli r = run_cli(
      {"identify", log, "--model", "feedforward", "--no-plots", "--out", (dir / "out").string()});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("no channel could be identified"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("channel x: its setpoint does not move"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("channel z: its damping sits at its lower bound"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "model.yaml"));
  fs::remove_all(dir);
}

// Without motion detection the ULog's unexcited channels are refused, never reported as the
// starting guess with "± nan".
TEST(RealLogs, NoMotionDetectOnTheUlogPrintsNoNan) {
  const fs::path dir = temp_dir("px4_nomotion");
  const Cli r = run_cli({"identify", kData + "/px4-ulog/sample_px4_events_position.ulg",
                         "--no-motion-detect", "--no-plots", "--out", (dir / "out").string()});
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  if (r.rc == 0) EXPECT_EQ(read(dir / "out" / "model.yaml").find(".nan"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
