// Flights that start off their reference: the simulator's initial state, the scenario keys
// simulation.initial_*, random initial conditions in campaigns, and what the AGSMC's global term
// does when σ(0) ≠ 0. Also the fairer table columns (all four chattering totals, the adaptive
// gain's name and its ceiling) and quick mode's shorter mission.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "../config_error.hpp"
#include "commands.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

namespace fs = std::filesystem;
const fs::path kRepo = WAYGUIDE_REPO_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string paper_text() { return read(kRepo / "experiments/paper/scenario.yaml"); }

// The paper scenario with `line` added to its simulation section (and another duration).
std::string with_simulation_line(const std::string& line, const std::string& duration = "40.0") {
  std::string text = paper_text();
  const std::string from = "  duration: 40.0";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), "  duration: " + duration);
  const std::string anchor = "  initial_heading: 0.0\n";
  const auto pos = text.find(anchor);
  EXPECT_NE(pos, std::string::npos);
  return text.insert(pos + anchor.size(), line + "\n");
}

void expect_error(const std::string& text, const std::string& pattern) {
  testing::expect_config_error([&] { (void)scenario::parse_scenario(text, "bad.yaml"); }, text,
                               pattern);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cell;
  bool q = false;
  for (char c : line) {
    if (c == '"') q = !q;
    else if (c == ',' && !q) {
      f.push_back(cell);
      cell.clear();
    } else cell += c;
  }
  f.push_back(cell);
  return f;
}

class FirstStep final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    if (!seen_) first_ = r;
    seen_ = true;
  }
  StepRecord first_;
  bool seen_ = false;
};

TEST(InitialConditions, ScenarioKeysSetTheFirstStateAndLeaveTheReferenceAtItsStart) {
  const scenario::Scenario sc =
      scenario::parse_scenario(with_simulation_line("  initial_velocity: [0.5, -0.5, 0.3]\n"
                                                    "  initial_position_offset: [0.1, 0.2, -0.05]\n"
                                                    "  initial_attitude: [0.1, -0.05, 0.2]\n"
                                                    "  initial_rates: [0.3, 0, -0.2]",
                                                    "0.5"),
                               "ic.yaml");
  const auto registry = cli::make_registry();
  FirstStep first;
  (void)app::run_guidance(sc, "agsmc", registry, &first);
  ASSERT_TRUE(first.seen_);
  const PlantState& s = first.first_.state;
  EXPECT_EQ(s.v_g, Vector3(0.5, -0.5, 0.3));
  EXPECT_EQ(s.r_g, Vector3(0.1, 0.2, -0.05));
  EXPECT_EQ(s.w_b, Vector3(0.3, 0.0, -0.2));
  EXPECT_TRUE(angles123_from_dcm(s.D_bg).isApprox(Vector3(0.1, -0.05, 0.2), 1e-12));
  // Rotors at hover trim; the reference at rest at the configured start.
  const double hover = sc.sim.vehicle.hover_rotor_speed();
  for (double w : s.rotor_speed) EXPECT_EQ(w, hover);
  EXPECT_EQ(first.first_.reference.eta, Eigen::Vector4d::Zero());
  EXPECT_EQ(first.first_.reference.eta_dot, Eigen::Vector4d::Zero());
  // σ(0) ≠ 0, and the AGSMC's s(0) = σ(0) − σ(0) = 0: the global term removes the reaching phase.
  ASSERT_NE(first.first_.signal_info, nullptr);  // the AGSMC's list: static, outlives the flight
  for (const char* s : {"s1_x", "s1_y", "s2", "s3"})
    EXPECT_EQ(signal_value(*first.first_.signal_info, first.first_.signals, s), 0.0) << s;
}

TEST(InitialConditions, DefaultsAreTheHoverStartOfThePaper) {
  const scenario::Scenario sc = scenario::paper_scenario();
  EXPECT_EQ(sc.sim.initial_velocity, Vector3::Zero());
  EXPECT_EQ(sc.sim.initial_position_offset, Vector3::Zero());
  EXPECT_EQ(sc.sim.initial_rates, Vector3::Zero());
  EXPECT_FALSE(sc.sim.initial_attitude.has_value());
  const PlantState s = initial_plant_state(sc.sim);
  const PlantState hover = MultirotorPlant(sc.sim.vehicle).hover_state(Vector3::Zero(), 0.0);
  EXPECT_EQ(s.r_g, hover.r_g);
  EXPECT_EQ(s.D_bg, hover.D_bg);
  EXPECT_EQ(s.v_g, hover.v_g);
  EXPECT_EQ(s.rotor_speed, hover.rotor_speed);
}

TEST(InitialConditions, BadValuesNameFileLineAndKey) {
  expect_error(with_simulation_line("  initial_velocity: [.nan, 0, 0]"),
               R"(^bad\.yaml:\d+: simulation\.initial_velocity\[0\]: expected a number)");
  expect_error(with_simulation_line("  initial_rates: [0, 0]"),
               R"(^bad\.yaml:\d+: simulation\.initial_rates)");
  expect_error(with_simulation_line("  initial_position_offset: [3, 0, 0]"),
               R"(^bad\.yaml:\d+: simulation\.initial_position_offset: .*max_tracking_error)");
  expect_error(with_simulation_line("  initial_attitude: [1.2, 0.8, 0]"),
               R"(^bad\.yaml:\d+: simulation\.initial_attitude: .*max_tilt)");
}

// What the global term is for: started at 0.5, −0.5, 0.3 m/s, σ(0) ≠ 0. The AGSMC's s starts at
// zero and it completes the paper's mission; the conventional ASMC has a reaching phase in
// which its gains, adapting from zero, are too small, and it ends differently: it diverges or
// its RMS error is at least 20 % larger.
TEST(GlobalTerm, AgsmcCompletesThePaperMissionStartedOffItsReferenceAndTheAsmcDoesWorse) {
  const scenario::Scenario sc = scenario::parse_scenario(
      with_simulation_line("  initial_velocity: [0.5, -0.5, 0.3]"), "global_term.yaml");
  const auto registry = cli::make_registry();
  const RunResult ag = app::run_guidance(sc, "agsmc", registry);
  const RunResult as = app::run_guidance(sc, "asmc", registry);
  EXPECT_EQ(ag.status, MissionStatus::Completed) << ag.reason;
  EXPECT_EQ(ag.metrics.waypoints_reached, 5u);
  const bool asmc_diverged = as.status == MissionStatus::Diverged;
  EXPECT_TRUE(asmc_diverged ||
              as.metrics.rms_tracking_error_m >= 1.2 * ag.metrics.rms_tracking_error_m)
      << "asmc: " << to_string(as.status) << " (" << as.reason << "), RMS "
      << as.metrics.rms_tracking_error_m << " m against the agsmc's "
      << ag.metrics.rms_tracking_error_m << " m";
}

TEST(AdaptiveGain, SuperTwistingReportsAlphaAndItsCeilingNotKappa) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const auto registry = cli::make_registry();
  const RunResult st = app::run_guidance(sc, "super_twisting", registry);
  const RunResult ag = app::run_guidance(sc, "agsmc", registry);
  EXPECT_EQ(st.metrics.adaptive_gain, "alpha");
  EXPECT_EQ(ag.metrics.adaptive_gain, "kappa");
  // α of the x–y pair and of ψ end at α_max = 2 in the paper flight (golden: "kappa 2 1.12 2").
  EXPECT_EQ(st.metrics.adaptive_gains_at_cap, 2u);
  EXPECT_GT(st.metrics.adaptive_gain_time_at_cap_s, 1.0);
  EXPECT_EQ(ag.metrics.adaptive_gains_at_cap, 0u);  // κ has no ceiling
  EXPECT_EQ(ag.metrics.adaptive_gain_time_at_cap_s, 0.0);
  const nlohmann::json j = app::metrics_json("paper", "super_twisting", 1, st, true);
  EXPECT_FALSE(j.contains("kappa_final"));
  ASSERT_TRUE(j.contains("alpha_final"));
  EXPECT_EQ(j["alpha_final"].size(), 3u);
  EXPECT_EQ(j["adaptive_gains_at_cap"], 2);
}

TEST(AdaptiveGain, TimeseriesKeepsAlphaOutOfTheKappaColumns) {
  const scenario::Scenario sc = scenario::parse_scenario(
      with_simulation_line("  initial_rates: [0, 0, 0]", "0.2"), "short.yaml");
  app::TimeseriesRecorder recorder;
  (void)app::run_guidance(sc, "super_twisting", cli::make_registry(), &recorder);
  std::istringstream csv(recorder.csv());
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  const auto names = fields(header);
  const auto cells = fields(row);
  ASSERT_EQ(names.size(), cells.size());
  const auto at = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return cells[static_cast<std::size_t>(it - names.begin())];
  };
  EXPECT_EQ(at("kappa1"), "");
  EXPECT_EQ(at("alpha_xy"), "1");  // α(0) = alpha0 = 1
}

// ---- campaigns ----------------------------------------------------------------------------

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("wayguide_global_term_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path campaign_file(const fs::path& dir, const std::string& initial_conditions,
                       const std::string& quick = "") {
  const fs::path file = dir / "campaign.yaml";
  std::ofstream(file) << "name: ic\n"
                      << "scenarios: [" << (kRepo / "experiments/paper/scenario.yaml").string()
                      << "]\n"
                      << "methods: [agsmc]\n"
                      << "seeds: [1, 2, 3]\n"
                      << "settings:\n"
                      << "  - name: drawn\n"
                      << "    set: {simulation.duration: 0.2}\n"
                      << "    initial_conditions: " << initial_conditions << "\n"
                      << quick;
  return file;
}

std::size_t column(const std::string& name) {
  const auto& c = app::campaign_columns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

TEST(RandomInitialConditions, DrawsDependOnlyOnTheSeedAndRespectTheirShape) {
  app::InitialConditionDraws d;
  d.velocity.shape = app::RandomVector::Shape::Sphere;
  d.velocity.radius = 0.7;
  d.position_offset.shape = app::RandomVector::Shape::Box;
  d.position_offset.half_width = Vector3(0.3, 0.2, 0.0);
  SimulationConfig a, b, c;
  d.apply(5, a);
  d.apply(5, b);
  d.apply(6, c);
  EXPECT_EQ(a.initial_velocity, b.initial_velocity);
  EXPECT_EQ(a.initial_position_offset, b.initial_position_offset);
  EXPECT_NE(a.initial_velocity, c.initial_velocity);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    SimulationConfig s;
    d.apply(seed, s);
    EXPECT_NEAR(s.initial_velocity.norm(), 0.7, 1e-12);
    EXPECT_LE(std::abs(s.initial_position_offset.x()), 0.3);
    EXPECT_LE(std::abs(s.initial_position_offset.y()), 0.2);
    EXPECT_EQ(s.initial_position_offset.z(), 0.0);
  }
}

TEST(RandomInitialConditions, CampaignRecordsEachRunsDrawIdenticallyAtAnyThreadCount) {
  const fs::path dir = temp_dir("draws");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(
      campaign_file(dir, "{velocity: {sphere: 0.5}, position_offset: {ball: 0.2}}").string(), false,
      registry);
  app::CampaignOptions o;
  o.progress = app::CampaignOptions::Progress::Never;
  o.out_dir = dir / "one";
  o.threads = 1;
  app::run_campaign(c, registry, o);
  o.out_dir = dir / "two";
  o.threads = 2;
  app::run_campaign(c, registry, o);
  const std::string one = read(dir / "one" / "runs.csv");
  EXPECT_EQ(one, read(dir / "two" / "runs.csv"));
  std::istringstream in(one);
  std::string line;
  std::getline(in, line);
  std::vector<double> offsets;
  while (std::getline(in, line)) {
    const auto f = fields(line);
    EXPECT_NEAR(std::stod(f[column("initial_speed_m_s")]), 0.5, 1e-12);
    offsets.push_back(std::stod(f[column("initial_offset_m")]));
    EXPECT_LE(offsets.back(), 0.2);
  }
  ASSERT_EQ(offsets.size(), 3u);
  EXPECT_NE(offsets[0], offsets[1]);
  fs::remove_all(dir);
}

TEST(RandomInitialConditions, BadDrawsAreErrorsNamingTheKey) {
  const fs::path dir = temp_dir("bad");
  const auto registry = cli::make_registry();
  const auto message = [&](const std::string& ic) -> std::string {
    try {
      app::load_campaign(campaign_file(dir, ic).string(), false, registry);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_TRUE(std::regex_search(message("{velocity: {box: [0.5, -1, 0]}}"),
                                std::regex(R"(campaign\.yaml:\d+: .*velocity\.box)")))
      << message("{velocity: {box: [0.5, -1, 0]}}");
  EXPECT_TRUE(std::regex_search(message("{velocity: {sphere: 1, ball: 2}}"),
                                std::regex(R"(campaign\.yaml:\d+: .*velocity: give exactly one)")))
      << message("{velocity: {sphere: 1, ball: 2}}");
  EXPECT_TRUE(std::regex_search(message("{speed: {sphere: 1}}"),
                                std::regex(R"(campaign\.yaml:\d+: .*speed: unknown key)")))
      << message("{speed: {sphere: 1}}");
  EXPECT_NE(message("{position_offset: {sphere: 3.5}}").find("max_tracking_error"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(QuickMode, KeepsTheFirstWaypointsSoThatAShortRunCanComplete) {
  const fs::path dir = temp_dir("quick");
  const auto registry = cli::make_registry();
  const fs::path file = dir / "campaign.yaml";
  std::ofstream(file) << "scenarios: [" << (kRepo / "experiments/paper/scenario.yaml").string()
                      << "]\nmethods: [agsmc]\nseeds: [1]\n"
                      << "quick: {duration: 8, waypoints: 1}\n";
  const app::Campaign c = app::load_campaign(file.string(), true, registry);
  ASSERT_EQ(c.combinations.size(), 1u);
  const scenario::Scenario sc = scenario::parse_scenario(c.combinations[0].yaml, "quick.yaml");
  EXPECT_EQ(sc.sim.waypoints.size(), 1u);
  const app::CampaignRowResult r = app::run_campaign_entry(c, c.runs[0], registry);
  const auto f = fields(r.row);
  EXPECT_EQ(f[7], "completed") << r.row;  // the first waypoint is reached at 5.22 s
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide
