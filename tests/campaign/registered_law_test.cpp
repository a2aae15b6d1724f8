// A guidance law registered from outside the library (tests/campaign/example_law/, the worked
// example of docs/architecture.md) is in the command's choices, its help and its list, and flies;
// the contract suite (guidance_contract_test.cpp) runs on it like on every other law.
#include <gtest/gtest.h>

#include <algorithm>

#include "example_law/test_laws.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

int parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(RegisteredLaw, IsInTheRegistryBesideTheBuiltInLaws) {
  const std::vector<std::string> names = testing::registry_with_test_laws().names();
  EXPECT_NE(std::find(names.begin(), names.end(), "proportional"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "agsmc"), names.end());
  const std::vector<std::string> builtin = cli::make_registry().names();
  EXPECT_EQ(std::find(builtin.begin(), builtin.end(), "proportional"), builtin.end());
}

TEST(RegisteredLaw, IsListedInTheRunCommandsHelpAndList) {
  const cli::Plugins plugins = testing::plugins_with_test_laws();
  CLI::App app("wayguide");
  cli::add_run_command(app, plugins);
  const std::string help = app.get_subcommand("run")->help();
  EXPECT_NE(help.find("proportional"), std::string::npos) << help;
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(parse(app, {"run", "--list-guidance"}), 0);
  const std::string list = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(list.find("proportional\treference plus a proportional correction"), std::string::npos)
      << list;
}

TEST(RegisteredLaw, IsAChoiceOfGuidanceAndAnUnregisteredNameIsNot) {
  const cli::Plugins plugins = testing::plugins_with_test_laws();
  CLI::App with("wayguide");
  cli::add_run_command(with, plugins);
  // Parsing alone: --list-guidance makes the callback list instead of flying.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(parse(with, {"run", "--guidance", "proportional,agsmc", "--list-guidance"}), 0);
  (void)::testing::internal::GetCapturedStdout();
  CLI::App without("wayguide");
  const cli::Plugins builtin = cli::make_plugins();
  cli::add_run_command(without, builtin);
  ::testing::internal::CaptureStderr();
  EXPECT_NE(parse(without, {"run", "--guidance", "proportional", "--list-guidance"}), 0);
  (void)::testing::internal::GetCapturedStderr();
}

TEST(RegisteredLaw, FliesThePaperScenarioAndReadsItsParameters) {
  scenario::Scenario sc = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = testing::registry_with_test_laws();
  const RunResult r = app::run_guidance(sc, "proportional", registry);
  EXPECT_EQ(r.status, MissionStatus::Completed) << r.reason;
  sc.guidance_params["proportional"] = YAML::Load("{gain: 11}");
  try {
    (void)app::run_guidance(sc, "proportional", registry);
    FAIL() << "no exception";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("guidance.proportional.gain"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wayguide
