// Fail closed: bounds on work and memory checked before anything runs, and duplicate keys in
// any YAML the project reads. Each input is a regression test that must end in a clear error,
// naming file, line and key, well within a second.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wayguide/app/campaign.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/subprocess.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/mission_file.hpp"
#include "wayguide/scenario/model_file.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::scenario {

using app::Campaign;
using app::load_campaign;
using app::parse_campaign;
using config::ConfigError;
using config::parse_yaml_text;
using config::run_program;
using config::SpawnOptions;
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string paper_text() {
  std::ifstream in(std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/scenario.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string edited(const std::string& from, const std::string& to) {
  std::string text = paper_text();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// The 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// Parses and expects a ConfigError matching `pattern`, within a second.
void expect_scenario_error(const std::string& text, const std::string& pattern) {
  const auto start = Clock::now();
  try {
    parse_scenario(text, "bad.yaml");
    ADD_FAILURE() << "no error; expected " << pattern;
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern)))
        << e.what() << "\n  expected: " << pattern;
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
}

// ---- the number of steps ------------------------------------------------------------------

TEST(ScenarioLimits, HugeDurationIsAnErrorNamingTheKeyAndTheLimit) {
  const std::string text = edited("duration: 40.0", "duration: 1e300");
  expect_scenario_error(text, "^bad\\.yaml:" + std::to_string(line_of(text, "duration: 1e300")) +
                                  R"(: simulation\.duration: 1e\+300 s at a step of 0\.01 s is )"
                                  R"(1e\+302 steps, more than limits\.max_steps = 1000000)");
}

TEST(ScenarioLimits, TinyStepIsAnErrorNamingTheStep) {
  const std::string text = edited("step: 0.01", "step: 1e-300");
  expect_scenario_error(text, "^bad\\.yaml:" + std::to_string(line_of(text, "step: 1e-300")) +
                                  R"(: simulation\.step: .*limits\.max_steps)");
}

TEST(ScenarioLimits, TimeLimitCountsWhenTheFlightEndsAfterTheLastWaypoint) {
  expect_scenario_error(
      edited("end: fixed_duration", "end: after_last_waypoint\n  time_limit: 1e12"),
      R"(simulation\.time_limit: 1000000000000 s at a step of 0\.01 s is 1e\+14 steps, .*limits\.max_steps)");
}

TEST(ScenarioLimits, MaxStepsIsRaisedOrLoweredInTheLimitsSection) {
  // 40 s at 0.01 s: 4000 steps.
  expect_scenario_error(paper_text() + "limits: {max_steps: 3999}\n",
                        R"(simulation\.duration: 40 s .* 4e\+03 steps, .*max_steps = 3999)");
  EXPECT_NO_THROW(parse_scenario(paper_text() + "limits: {max_steps: 4000}\n", "ok.yaml"));
  const Scenario long_flight = parse_scenario(
      edited("duration: 40.0", "duration: 20000") + "limits: {max_steps: 2000000}\n", "ok.yaml");
  EXPECT_EQ(long_flight.limits.max_steps, 2000000u);
  expect_scenario_error(paper_text() + "limits: {max_steps: 0}\n",
                        R"(limits\.max_steps: must be >= 1)");
  expect_scenario_error(paper_text() + "limits: {max_step: 10}\n", R"(limits\.max_step: unknown)");
}

TEST(ScenarioLimits, TheDefaultsLeaveThePaperScenarioAlone) {
  const Scenario sc = paper_scenario();
  EXPECT_EQ(sc.limits.max_steps, ScenarioLimits{}.max_steps);
  EXPECT_EQ(sc.sim.end.duration, 40.0);
  EXPECT_EQ(sc.sim.step, 0.01);
}

TEST(ScenarioLimits, TooManyWaypointsNameTheList) {
  expect_scenario_error(paper_text() + "limits: {max_waypoints: 4}\n",
                        R"(^bad\.yaml:\d+: waypoints\.list: 5 waypoints, more than )"
                        R"(limits\.max_waypoints = 4)");
  EXPECT_NO_THROW(parse_scenario(paper_text() + "limits: {max_waypoints: 5}\n", "ok.yaml"));
}

// `wayguide run` with a duration of 1e300 hung before; now it exits non-zero at once and
// creates no output folder.
TEST(ScenarioLimits, TheCommandExitsNonZeroAtOnceAndWritesNothing) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_limits_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "long.yaml") << edited("duration: 40.0", "duration: 1e300");
  SpawnOptions to_file;
  to_file.stderr_file = dir / "err.txt";
  const auto start = Clock::now();
  const int rc = run_program({WAYGUIDE_BINARY, "run", (dir / "long.yaml").string(), "--no-plots",
                              "--out", (dir / "out").string()},
                             to_file);
  // A process start on a loaded machine: generous, but a hang would take forever.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 10.0);
  EXPECT_NE(rc, 0);
  std::ifstream err(dir / "err.txt");
  std::stringstream s;
  s << err.rdbuf();
  EXPECT_NE(s.str().find("simulation.duration"), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("limits.max_steps"), std::string::npos) << s.str();
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// A list far past the default limit is refused at the limit, while the file is parsed: a line
// that cannot be parsed after the 100 001st waypoint is never reached. (The yaml-cpp tree of 10⁶
// waypoints took 23 s and 2.7 GB before it was refused; now 0.5 s and 60 MB in a Release build.)
TEST(ScenarioLimits, AListPastTheDefaultLimitIsRefusedThereBeforeTheRestIsRead) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_biglist_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = paper_text();
  const std::string list = "  list:                    # [x, y, z, ψ]\n";
  const auto at = text.find(list);
  ASSERT_NE(at, std::string::npos);
  std::string items;
  for (int i = 0; i <= 100000; ++i) items += "    - [1, 2, 1, 0]\n";
  items += "    - [1, 2, {unclosed\n";
  text.insert(at + list.size(), items);
  const int first_item_line = line_of(text, list) + 1;
  std::ofstream(dir / "big.yaml") << text;
  std::ofstream(dir / "named.yaml") << "# limits.max_waypoints is not raised, only named\n" << text;

  const std::string big = (dir / "big.yaml").string();
  try {
    (void)load_scenario(big);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              big + ":" + std::to_string(first_item_line + 100000) +
                  ": waypoints.list: more than limits.max_waypoints = 100000 waypoints (raise it "
                  "in the scenario's limits section); not read further");
  }
  // A file that names the limit is read whole: the broken line is what it reports.
  try {
    (void)load_scenario((dir / "named.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
  // So is the file when `wayguide run --set` changes a limit; without it, the bound holds.
  SpawnOptions to_file;
  to_file.stderr_file = dir / "err.txt";
  const auto stderr_of = [&](std::vector<std::string> args) {
    EXPECT_EQ(run_program(args, to_file), 2);
    std::ifstream err(dir / "err.txt");
    std::stringstream s;
    s << err.rdbuf();
    return s.str();
  };
  const std::string out = (dir / "out").string();
  EXPECT_NE(stderr_of({WAYGUIDE_BINARY, "run", big, "--no-plots", "-o", out})
                .find("more than limits.max_waypoints = 100000"),
            std::string::npos);
  EXPECT_NE(stderr_of({WAYGUIDE_BINARY, "run", big, "--set", "limits.max_waypoints=200000",
                       "--no-plots", "-o", out})
                .find("YAML syntax error"),
            std::string::npos);
  // A --set that replaces the list may make the file's list irrelevant: read whole too.
  EXPECT_NE(stderr_of({WAYGUIDE_BINARY, "run", big, "--set", "waypoints.list=[[0, 0, 1, 0]]",
                       "--no-plots", "-o", out})
                .find("YAML syntax error"),
            std::string::npos);
  EXPECT_TRUE(scenario::changes_bounded_lists("places.list"));
  EXPECT_TRUE(scenario::changes_bounded_lists("limits"));
  EXPECT_FALSE(scenario::changes_bounded_lists("limits_of_something"));
  EXPECT_FALSE(scenario::changes_bounded_lists("vehicle.mass"));
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// yaml-cpp stops at 500 nested levels (it recursed without a bound before its 0.7) and calls
// that "bad file"; the message says what is wrong, with the line.
TEST(ScenarioLimits, AValueNestedPastFiveHundredLevelsNamesTheLineAndTheDepth) {
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  try {
    (void)parse_scenario("seed: 1\nname: " + nested + "\n", "deep.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(R"(^deep\.yaml:2: lists or mappings )"
                                                       R"(nested 500 levels deep)")))
        << e.what();
  }
}

// A 100 MB scenario name was read and echoed whole on stderr: text values are bounded where they
// are read, and what a message echoes is cut to a readable length.
TEST(ScenarioLimits, TextPastFourKilobytesIsRefusedAndEchoesAreCut) {
  expect_scenario_error(edited("name: paper", "name: " + std::string(5000, 'x')),
                        R"(^bad\.yaml:3: name: 5000 bytes of text, more than the 4096 )");
  EXPECT_NO_THROW(parse_scenario(edited("name: paper", "name: " + std::string(4096, 'x')), "ok"));
  EXPECT_EQ(config::shortened("short"), "short");
  EXPECT_EQ(config::shortened(std::string(100, 'a'), 10), "aaaaaaaaaa... (100 bytes)");
  // Never inside a character: "é" is two bytes.
  EXPECT_EQ(config::shortened("abcdefghé" + std::string(20, 'z'), 9), "abcdefgh... (30 bytes)");
}

TEST(ScenarioLimits, AHeadingPastAMillionRadiansIsRefused) {
  expect_scenario_error(edited("[1, 0, 0, pi/6]", "[1, 0, 0, 1e308]"),
                        R"(waypoints\.list\[4\]\[3\]: a heading of 1e\+308 rad is past the )"
                        R"(±1e\+06 rad a heading may have)");
  expect_scenario_error(edited("initial_heading: 0.0", "initial_heading: -1.5e6"),
                        R"(simulation\.initial_heading: a heading of -1\.5e\+06 rad)");
  EXPECT_NO_THROW(parse_scenario(edited("initial_heading: 0.0", "initial_heading: 1e6"), "ok"));
}

// ---- duplicate keys ---------------------------------------------------------------------------

TEST(DuplicateKeys, ASecondMassIsAnErrorWithBothLines) {
  const std::string text = edited("mass: 1.0", "mass: 1.0\n  mass: -5");
  const int first = line_of(text, "mass: 1.0");
  expect_scenario_error(text, "^bad\\.yaml:" + std::to_string(first + 1) +
                                  R"(: vehicle\.mass: duplicate key \(first at line )" +
                                  std::to_string(first) + R"(\))");
}

TEST(DuplicateKeys, ASecondDurationIsAnError) {
  // First-wins would have kept 10 s and ignored 1e300 without a word.
  expect_scenario_error(edited("duration: 40.0", "duration: 10\n  duration: 1e300"),
                        R"(simulation\.duration: duplicate key)");
}

TEST(DuplicateKeys, TopLevelAndListItemsAreCheckedToo) {
  expect_scenario_error(paper_text() + "seed: 3\nseed: 4\n", R"(:\d+: seed: duplicate key)");
  expect_scenario_error(
      edited("  - type: sinusoid", "  - {type: constant, force: 1, force: 2}\n  - type: sinusoid"),
      R"(disturbances\[0\]\.force: duplicate key)");
  // Equal text in different mappings is no duplicate.
  EXPECT_NO_THROW(parse_yaml_text("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n", "ok.yaml"));
  // Quoting does not make a key different.
  EXPECT_THROW(parse_yaml_text("x: 1\n\"x\": 2\n", "q.yaml"), ConfigError);
}

TEST(DuplicateKeys, AliasesAreCheckedAsWrittenNotExpanded) {
  // Each level refers to the one below ten times: expanded, 10^8 nodes; as written, a few lines.
  std::string text = "l0: &l0 {a: 1, b: 2}\n";
  for (int i = 1; i <= 8; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  const auto start = Clock::now();
  EXPECT_NO_THROW(parse_yaml_text(text, "aliases.yaml"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
}

TEST(DuplicateKeys, ModelFilesAndCampaignFilesAreChecked) {
  const fs::path dir = fs::temp_directory_path() / ("wayguide_dup_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.yaml") << "channels:\n  x: {stiffness: 3, damping: 4.5}\n"
                                    << "  y: {stiffness: 3, damping: 4.5}\n"
                                    << "  z: {stiffness: 3, damping: 4.5, stiffness: 30}\n"
                                    << "  heading: {stiffness: 3, damping: 4.5}\n";
  try {
    (void)load_model_file((dir / "model.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model.yaml:4: channels.z.stiffness: duplicate key "
                                         "(first at line 4)"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "campaign.yaml") << "scenarios: [a.yaml]\nmethods: [agsmc]\n"
                                       << "methods: [unsupervised]\n";
  try {
    (void)load_campaign((dir / "campaign.yaml").string(), false,
                        GuidanceRegistry::with_core_laws());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.yaml:3: methods: duplicate key (first at "
                                         "line 2)"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// ---- campaigns --------------------------------------------------------------------------------

const std::string kCampaignFile =
    std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/limits-test.yaml";

void expect_campaign_error(const std::string& yaml, const std::string& pattern) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  const auto start = Clock::now();
  try {
    (void)parse_campaign(parse_yaml_text(yaml, kCampaignFile), kCampaignFile, false, registry);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern)))
        << e.what() << "\n  expected: " << pattern;
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
}

TEST(CampaignLimits, ATrillionSeedsIsAnErrorNotBadAlloc) {
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\n"
      "seeds: {count: 1000000000000}\n",
      R"(limits-test\.yaml:3: seeds\.count: 1000000000000 seeds, more than )"
      R"(limits\.max_runs = 1000000)");
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\n"
      "seeds: {first: 18446744073709551615, count: 2}\n",
      R"(seeds\.first: first \+ count - 1 is past the largest seed)");
}

TEST(CampaignLimits, TheProductOfSettingsMethodsAndSeedsIsBounded) {
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc, unsupervised]\n"
      "seeds: {count: 600000}\n",
      R"(:3: seeds: 1 scenarios x 1 settings x 2 methods x 600000 seeds = )"
      R"(1\.2e\+06 runs, more than limits\.max_runs = 1000000)");
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\nseeds: [1, 2, 3]\n"
      "limits: {max_runs: 2}\n",
      R"(seeds: .* = 3 runs, more than limits\.max_runs = 2)");
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  const Campaign c = parse_campaign(
      parse_yaml_text("scenarios: [scenario.yaml]\nmethods: [agsmc]\nseeds: [1, 2, 3]\n"
                      "limits: {max_runs: 3}\n",
                      kCampaignFile),
      kCampaignFile, false, registry);
  EXPECT_EQ(c.runs.size(), 3u);
}

TEST(CampaignLimits, AHugeListIndexInAPathIsAConfigErrorWithTheLine) {
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\nsettings:\n"
      "  - name: far\n    set: {waypoints.list.99999999999999999999.0: 1}\n",
      R"(limits-test\.yaml:4: setting 'far': override )"
      R"('waypoints\.list\.99999999999999999999\.0': '99999999999999999999' is )"
      R"(not an index of a list of 5)");
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\nsettings:\n"
      "  - sweep: {name: s, paths: [waypoints.list.18446744073709551616.0], scale: [2]}\n",
      R"(path 'waypoints\.list\.18446744073709551616\.0' does not exist)");
}

TEST(CampaignLimits, ALongFlightInASettingIsCheckedAgainstTheScenarioLimit) {
  expect_campaign_error(
      "scenarios: [scenario.yaml]\nmethods: [agsmc]\nsettings:\n"
      "  - name: long\n    set: {simulation.duration: 1e300}\n",
      R"(setting 'long' .*simulation\.duration: .*limits\.max_steps)");
}

// A device or an oversized file as a scenario, a model or a mission file: refused after 64 MiB
// with the file named, not read until the memory or the patience runs out.
TEST(InputFileLimits, ADeviceOrAFileLargerThan64MiBIsRefusedNamingIt) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    if (!fs::exists(device)) continue;
    const auto start = Clock::now();
    for (const auto& load : {+[](const std::string& f) { (void)load_scenario(f); },
                             +[](const std::string& f) { (void)load_model_file(f); },
                             +[](const std::string& f) { (void)read_mission_file(f); }}) {
      try {
        load(device);
        FAIL() << device << ": no error";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(std::string(device) + ": larger than 64 MiB", 0), 0u)
            << e.what();
      }
    }
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 30.0) << device;
  }
  // An ordinary file just past the bound: the same; one at the bound is read (and parsed).
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_input_limit_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "big.yaml", std::ios::binary)
        << std::string(config::kMaxInputFileBytes + 1, ' ');
    std::ofstream(dir / "edge.yaml", std::ios::binary)
        << std::string(config::kMaxInputFileBytes, ' ');
  }
  EXPECT_THROW((void)config::read_input_file((dir / "big.yaml").string()), ConfigError);
  EXPECT_EQ(config::read_input_file((dir / "edge.yaml").string()).size(),
            config::kMaxInputFileBytes);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::scenario
