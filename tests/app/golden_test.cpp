// The paper scenario's numbers, bit for bit: every guidance law of the build flies the built-in
// paper scenario, and its trajectory (a hash of every step's state and command, and a sample of
// rows written in full precision) and metrics must equal tests/data/golden/paper.txt exactly.
// Any change that alters a single bit of a flight fails here. When a change is meant to alter
// the flights, regenerate with WAYGUIDE_UPDATE_GOLDEN=1 and say why in the commit.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

const std::filesystem::path kGolden =
    std::filesystem::path(WAYGUIDE_TEST_DATA_DIR) / "golden" / "paper.txt";

// FNV-1a over the bytes of every double of every step.
class TrajectoryDigest final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    add(r.t);
    for (int i = 0; i < 3; ++i) {
      add(r.state.r_g(i));
      add(r.state.v_g(i));
      add(r.state.w_b(i));
      add(r.command.position_g(i));
      for (int j = 0; j < 3; ++j) add(r.state.D_bg(i, j));
    }
    for (double w : r.state.rotor_speed) add(w);
    add(r.command.heading);
    if (steps_ % 500 == 0) {
      sample_ += fmt::format("  step {} t {} r {} {} {} v {} {} {} cmd {} {} {} {}\n", steps_, r.t,
                             r.state.r_g.x(), r.state.r_g.y(), r.state.r_g.z(), r.state.v_g.x(),
                             r.state.v_g.y(), r.state.v_g.z(), r.command.position_g.x(),
                             r.command.position_g.y(), r.command.position_g.z(), r.command.heading);
    }
    ++steps_;
  }
  std::uint64_t hash() const { return hash_; }
  const std::string& sample() const { return sample_; }

 private:
  void add(double x) {
    unsigned char bytes[sizeof x];
    std::memcpy(bytes, &x, sizeof x);
    for (unsigned char b : bytes) hash_ = (hash_ ^ b) * 1099511628211ULL;
  }
  std::uint64_t hash_ = 14695981039346656037ULL;
  std::size_t steps_ = 0;
  std::string sample_;
};

std::string fingerprint(const std::string& law, const RunResult& result,
                        const TrajectoryDigest& digest) {
  const RunMetrics& m = result.metrics;
  std::string s =
      fmt::format("law {}\n  status {} waypoints {}/{} steps {}\n", law, to_string(result.status),
                  m.waypoints_reached, m.waypoints_total, m.steps);
  s += fmt::format("  rms {} rms_after_first {} max {} rms_heading {} max_tilt {}\n",
                   m.rms_tracking_error_m, m.rms_tracking_error_after_first_waypoint_m,
                   m.max_tracking_error_m, m.rms_heading_error_rad, m.max_tilt_rad);
  s += fmt::format("  tv {} {} {} {}\n", m.command_total_variation[0], m.command_total_variation[1],
                   m.command_total_variation[2], m.command_total_variation[3]);
  s += "  reach";
  for (double t : m.waypoint_reach_time_s) s += fmt::format(" {}", t);
  s += "\n  kappa";
  for (double k : m.adaptive_gain_final) s += fmt::format(" {}", k);
  s += fmt::format("\n  trajectory_hash {:016x}\n", digest.hash());
  return s + digest.sample();
}

// The golden file, one block per law (a block starts at "law NAME").
std::map<std::string, std::string> read_golden() {
  std::ifstream in(kGolden);
  std::map<std::string, std::string> blocks;
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("law ", 0) == 0) current = line.substr(4);
    if (!current.empty()) blocks[current] += line + "\n";
  }
  return blocks;
}

TEST(Golden, PaperScenarioFlightsAreBitIdentical) {
  const scenario::Scenario scenario = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = cli::make_registry();
  std::map<std::string, std::string> actual;
  for (const std::string& law : registry.names()) {
    TrajectoryDigest digest;
    const RunResult result = app::run_guidance(scenario, law, registry, &digest);
    actual[law] = fingerprint(law, result, digest);
  }

  if (std::getenv("WAYGUIDE_UPDATE_GOLDEN") != nullptr) {
    std::map<std::string, std::string> merged = read_golden();  // keeps laws this build lacks
    for (const auto& [law, block] : actual) merged[law] = block;
    std::ofstream out(kGolden);
    for (const auto& [law, block] : merged) out << block;
    GTEST_SKIP() << "wrote " << kGolden;
  }

  const std::map<std::string, std::string> golden = read_golden();
  ASSERT_FALSE(golden.empty()) << "no golden file at " << kGolden;
  for (const char* core :
       {"agsmc", "unsupervised", "asmc", "smc_fixed", "agsmc_unit", "super_twisting"}) {
    EXPECT_TRUE(golden.count(core)) << "the golden file lacks the core law " << core;
  }
  for (const auto& [law, block] : actual) {
    const auto it = golden.find(law);
    if (it == golden.end()) {
      ADD_FAILURE() << "no golden block for " << law << "; its block:\n" << block;
      continue;
    }
    EXPECT_EQ(block, it->second) << "the paper scenario flown by " << law << " changed";
  }
}

// The position every 10th step, at full precision, of every law's paper flight as recorded in
// tests/data/golden/paper-trajectory.txt: a change meant to move the last bits of the flights
// (a faster evaluation of the same model) must keep every law within 1e-12 m of it. The file
// was written by the code whose trajectory_hash values it names; regenerate it only for a
// change of the model, with WAYGUIDE_UPDATE_TRAJECTORY=1.
const std::filesystem::path kTrajectory =
    std::filesystem::path(WAYGUIDE_TEST_DATA_DIR) / "golden" / "paper-trajectory.txt";

class PositionSampler final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    if (steps_++ % 10 == 0) positions_.push_back(r.state.r_g);
  }
  const std::vector<Vector3>& positions() const { return positions_; }

 private:
  std::size_t steps_ = 0;
  std::vector<Vector3> positions_;
};

std::map<std::string, std::vector<Vector3>> read_trajectories() {
  std::ifstream in(kTrajectory);
  std::map<std::string, std::vector<Vector3>> out;
  std::string line, law;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("law ", 0) == 0) {
      law = line.substr(4);
      continue;
    }
    std::istringstream row(line);
    Vector3 r;
    row >> r.x() >> r.y() >> r.z();
    out[law].push_back(r);
  }
  return out;
}

TEST(Golden, PaperFlightsStayWithinATrillionthOfAMetreOfTheRecordedTrajectory) {
  const scenario::Scenario scenario = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = cli::make_registry();
  std::map<std::string, std::vector<Vector3>> actual;
  for (const std::string& law : registry.names()) {
    PositionSampler sampler;
    (void)app::run_guidance(scenario, law, registry, &sampler);
    actual[law] = sampler.positions();
  }
  if (std::getenv("WAYGUIDE_UPDATE_TRAJECTORY") != nullptr) {
    std::ofstream out(kTrajectory);
    out << "# The paper scenario's position (x y z, m) every 10th step of each law, at full\n"
           "# precision; tests/app/golden_test.cpp keeps every flight within 1e-12 m of it.\n";
    for (const auto& [law, positions] : actual) {
      out << "law " << law << "\n";
      for (const Vector3& r : positions) out << fmt::format("{} {} {}\n", r.x(), r.y(), r.z());
    }
    GTEST_SKIP() << "wrote " << kTrajectory;
  }
  const std::map<std::string, std::vector<Vector3>> recorded = read_trajectories();
  ASSERT_FALSE(recorded.empty()) << "no recorded trajectory at " << kTrajectory;
  for (const auto& [law, positions] : actual) {
    const auto it = recorded.find(law);
    if (it == recorded.end()) continue;  // a law added since: the bit-exact test holds it
    ASSERT_EQ(positions.size(), it->second.size()) << law;
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const double e = (positions[i] - it->second[i]).norm();
      if (!(e <= worst)) {
        worst = e;
        at = i;
      }
    }
    std::printf("%-14s at most %.3g m from the recorded trajectory\n", law.c_str(), worst);
    EXPECT_LE(worst, 1e-12) << law << ": " << worst << " m from the recorded trajectory at step "
                            << 10 * at;
  }
}

}  // namespace
}  // namespace wayguide
