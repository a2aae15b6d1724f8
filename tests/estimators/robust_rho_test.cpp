// ρ̂ that survives sensor noise, and the identify-and-fly loop on the paper scenario with the
// guidance seeing noisy measurements.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "synthetic.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/report.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::estimators {
namespace {

// The paper scenario's effective input-referred disturbance bound: max ‖(γ, β)‖ at hover with
// the torque-induced tilt, measured on the true state (experiments/identified/effective_truth.py).
constexpr double kEffectiveTruth = 0.1667;

MeasurementParams base_noise() {
  MeasurementParams m;
  m.position_noise = 0.01;
  m.velocity_noise = 0.02;
  m.heading_noise = 0.01;
  m.heading_rate_noise = 0.02;
  return m;
}

/// timeseries.csv of the AGSMC on the paper scenario (its disturbance unless `calm`).
std::string paper_flight_csv(const MeasurementParams& measurement, bool calm,
                             std::uint64_t seed = 1) {
  scenario::Scenario sc = scenario::paper_scenario();
  sc.measurement = measurement;
  sc.sim.seed = seed;
  if (calm) sc.disturbances = YAML::Node();
  app::TimeseriesRecorder recorder;
  const RunResult r =
      app::run_guidance(sc, "agsmc", scenario::GuidanceRegistry::with_core_laws(), &recorder);
  EXPECT_EQ(r.status, MissionStatus::Completed) << r.reason;
  return recorder.csv();
}

/// What `wayguide identify timeseries.csv` does: the measured columns, motion detection, the
/// last 30 % for validation, the paper structure.
Identification identify_log(const std::string& csv) {
  const FlightRecord raw =
      parse_delimited_log(csv, "timeseries.csv", mapping_preset("wayguide_measured"));
  const auto [id, val] = preprocess(raw, PreprocessOptions{});
  return identify(id, val, IdentifyOptions{});
}

TEST(WayguideLog, IsReadFromItsMeasuredColumnsWhenItHasThem) {
  // `identify --format wayguide` on a flight with a measurement model fits on what the guidance
  // saw, as a real log would hold it, and says so.
  const auto file = std::filesystem::temp_directory_path() /
                    ("wayguide_measured_log_test_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(file);
    out << paper_flight_csv(base_noise(), false);
  }
  const FlightRecord read = read_flight_log(file.string(), "wayguide");
  const FlightRecord measured =
      read_delimited_log(file.string(), mapping_preset("wayguide_measured"));
  const FlightRecord truth = read_delimited_log(file.string(), mapping_preset("wayguide"));
  EXPECT_EQ(read.position, measured.position);
  EXPECT_EQ(read.velocity, measured.velocity);
  EXPECT_GT((read.position - truth.position).cwiseAbs().maxCoeff(), 0.01);
  bool said = false;
  for (const auto& w : read.warnings)
    said = said || w.find("measured signals") != std::string::npos;
  EXPECT_TRUE(said);
  std::filesystem::remove(file);
}

TEST(RobustRho, NoiseAloneLeavesASmallBound) {
  // No disturbance at all: what is left in d̂ is sensor noise and the attitude loop's lag. The
  // bound as identify computed it before (max ‖d̂‖ from the fit's 4 Hz smoothing) is dominated
  // by the noise; the robust bound is not.
  const std::string csv = paper_flight_csv(base_noise(), true);
  const Identification fit = identify_log(csv);
  IdentifyOptions before;
  before.disturbance_cutoff_hz = before.smoothing_cutoff_hz;
  const FlightRecord raw =
      parse_delimited_log(csv, "timeseries.csv", mapping_preset("wayguide_measured"));
  const auto [id, val] = preprocess(raw, PreprocessOptions{});
  const Identification old = identify(id, val, before);
  std::cerr << "calm, noisy: rho " << fit.disturbance.rho << " (before: max at 4 Hz "
            << old.disturbance.rho_max << ")\n";
  EXPECT_LT(fit.disturbance.rho, 0.5 * kEffectiveTruth);
  EXPECT_GT(old.disturbance.rho_max, 2.5 * fit.disturbance.rho);
}

TEST(RobustRho, NoiseFloorIsTheNoiseCarriedThroughTheChain) {
  // Identical reduced-model flights, with and without sensor noise: with the same gains, the
  // difference of their d̂ is the noise's share alone, whose σ the fit predicts.
  testing::SyntheticFlight s;
  for (auto& t : s.truth) t = testing::paper_parameters(3.0, 4.5);
  s.duration = 40.0;
  s.disturbance_amplitude = 0.05;
  s.position_noise = 0.01;
  s.velocity_noise = 0.02;
  const FlightRecord noisy = make_synthetic_flight(s);
  s.position_noise = s.velocity_noise = 0.0;
  const FlightRecord clean = make_synthetic_flight(s);
  const auto [id, val] = split_for_validation(noisy, 0.3);
  Identification fit = identify(id, val, IdentifyOptions{});
  Identification on_noisy = fit, on_clean = fit;
  estimate_disturbance(on_noisy, noisy);
  estimate_disturbance(on_clean, clean);
  const Eigen::Index n = noisy.size(), trim = 100;
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(c);
    const Eigen::VectorXd diff =
        (on_noisy.disturbance.d_hat.col(c) - on_clean.disturbance.d_hat.col(c))
            .segment(trim, n - 2 * trim);
    const double sigma = std::sqrt(diff.squaredNorm() / static_cast<double>(diff.size()));
    EXPECT_NEAR(on_noisy.channels[c].disturbance_noise, sigma, 0.15 * sigma);
    EXPECT_LT(on_clean.channels[c].disturbance_noise, 0.05 * sigma);
    // The bound with the noise removed is near the clean flight's, and below the noisy max.
    EXPECT_NEAR(on_noisy.channels[c].disturbance_bound, on_clean.channels[c].disturbance_bound,
                0.25 * on_clean.channels[c].disturbance_bound);
  }
}

/// timeseries.csv of a calm excitation flight (PRBS around (0, 0, 1, 0), 60 s) with the noise.
std::string excitation_flight_csv(const MeasurementParams& measurement) {
  scenario::Scenario sc = scenario::parse_scenario(
      "seed: 1\nsimulation: {end: fixed_duration, duration: 60.0}\n"
      "waypoints:\n  list:\n    - [0, 0, 1, 0]\n"
      "guidance:\n  laws: [excitation]\n  excitation: {type: prbs, seed: 1}\n",
      "excitation.yaml");
  sc.measurement = measurement;
  app::TimeseriesRecorder recorder;
  app::run_guidance(sc, "excitation", scenario::GuidanceRegistry::with_core_laws(), &recorder);
  return recorder.csv();
}

TEST(IdentifyAndFly, NoisyPaperFlightGivesRhoNearTheTruthAndItsDesignFlies) {
  // What `wayguide identify excitation.csv --window 3,60 --no-motion-detect --rho-from
  // mission.csv` does: the gains from a calm excitation flight, d̂ and ρ̂ on the paper mission
  // flown with noisy measurements, both read from their measured columns. (The mission log alone
  // does not determine the heading channel, whose setpoint holds π/6.)
  const MeasurementParams noise = base_noise();
  const FlightRecord excitation = parse_delimited_log(
      excitation_flight_csv(noise), "excitation.csv", mapping_preset("wayguide_measured"));
  PreprocessOptions pre;
  pre.detect_motion = false;
  pre.t_begin = 3.0;
  pre.t_end = 60.0;
  const auto [id, val] = preprocess(excitation, pre);
  Identification fit = identify(id, val, IdentifyOptions{});
  const FlightRecord mission = parse_delimited_log(paper_flight_csv(noise, false), "mission.csv",
                                                   mapping_preset("wayguide_measured"));
  PreprocessOptions whole = pre;
  whole.t_begin = 3.0;
  whole.t_end = 60.0;
  whole.step = fit.step;
  estimate_disturbance(fit, preprocess_whole(mission, whole));
  std::cerr << "paper, noisy: rho " << fit.disturbance.rho << ", raw max "
            << fit.disturbance.rho_max << "\n";
  EXPECT_GT(fit.disturbance.rho, 0.5 * kEffectiveTruth);
  EXPECT_LT(fit.disturbance.rho, 2.0 * kEffectiveTruth);

  // model.yaml → guidance_model.from_file, κ(0) from the per-channel bounds, margin 1.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("wayguide_identify_and_fly_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  write_outputs(dir.string(), render_outputs(fit, {"timeseries.csv", "wayguide", ""}));
  const std::string yaml =
      "seed: 2\nwaypoints:\n  list:\n    - [0, 0, 1, pi/6]\n    - [0, 1, 1, pi/6]\n"
      "    - [1, 1, 1, pi/6]\n    - [1, 0, 1, pi/6]\n    - [1, 0, 0, pi/6]\n"
      "disturbances:\n  - type: sinusoid\n    force: {amplitude: [0.2, 0.2, 0.2], "
      "angular_frequency: [1, 1, 1], phase: [0, 0, 0]}\n    torque: {amplitude: [0.01, 0.01, "
      "0.01], angular_frequency: [2, 2, 2], phase: [0, 0, 0]}\n"
      "measurement: {position_noise: 0.01, velocity_noise: 0.02, heading_noise: 0.01, "
      "heading_rate_noise: 0.02}\n"
      "guidance_model: {from_file: model.yaml}\n"
      "guidance:\n  laws: [agsmc]\n  agsmc:\n    kappa0_from_rho: {margin: 1.0}\n";
  const scenario::Scenario sc = scenario::parse_scenario(yaml, (dir / "identified.yaml").string());
  EXPECT_TRUE((sc.channel_rho_hat.array() >= 0.0).all());
  const RunResult r = app::run_guidance(sc, "agsmc", scenario::GuidanceRegistry::with_core_laws());
  EXPECT_EQ(r.status, MissionStatus::Completed) << r.reason;
  EXPECT_EQ(r.metrics.waypoints_reached, 5u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
