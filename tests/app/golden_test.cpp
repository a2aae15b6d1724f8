// The paper scenario's numbers, bit for bit: every guidance law of the build flies the built-in
// paper scenario, and its trajectory (a hash of every step's state and command, and a sample of
// rows written in full precision) and metrics must equal tests/data/golden/paper.txt exactly.
// Any change that alters a single bit of a flight fails here. When a change is meant to alter
// the flights, regenerate with WAYGUIDE_UPDATE_GOLDEN=1 and say why in the commit.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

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

}  // namespace
}  // namespace wayguide
