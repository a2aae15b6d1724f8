// A guidance law registered from outside the library (tests/campaign/example_law/, the worked
// example of docs/architecture.md) is in the command's choices, its help and its list, and flies;
// the contract suite (guidance_contract_test.cpp) runs on it like on every other law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_files.hpp"
#include "example_law/test_laws.hpp"
#include "wayguide/app/results.hpp"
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

TEST(RegisteredLaw, ItsDeclaredSignalIsAColumnOfItsTimeseriesWithItsUnit) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = testing::registry_with_test_laws();
  app::TimeseriesRecorder recorder;
  (void)app::run_guidance(sc, "proportional", registry, &recorder);
  const std::vector<std::string> columns = recorder.columns();
  ASSERT_EQ(columns.back(), "correction");  // after the file's fixed columns
  EXPECT_EQ(columns.size(), app::timeseries_columns().size() + 1);
  const nlohmann::json units = nlohmann::json::parse(recorder.units_json());
  EXPECT_EQ(units.at("correction"), "m");
  // The fixed signal columns it does not log (κ, ...) are empty; its own column has numbers,
  // the last row's equal to ‖r̄ − η‖ of that row.
  const std::string csv = recorder.csv();
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  std::vector<std::string> cells;
  std::stringstream in(last);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  ASSERT_EQ(cells.size(), columns.size());
  const auto at = [&](const std::string& name) {
    const auto i = std::find(columns.begin(), columns.end(), name) - columns.begin();
    return cells[static_cast<std::size_t>(i)];
  };
  EXPECT_EQ(at("kappa1"), "");
  const double cx = std::stod(at("command_x")) - std::stod(at("eta_x"));
  const double cy = std::stod(at("command_y")) - std::stod(at("eta_y"));
  const double cz = std::stod(at("command_z")) - std::stod(at("eta_z"));
  EXPECT_NEAR(std::stod(at("correction")), std::sqrt(cx * cx + cy * cy + cz * cz), 1e-12);
}

TEST(RegisteredLaw, ThePlottingScriptDrawsItsDeclaredSignals) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, pandas' 2>/dev/null") != 0)
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib or pandas";
  const testing::TempDir dir("plot-signals");
  const scenario::GuidanceRegistry registry = testing::registry_with_test_laws();
  for (const char* law : {"proportional", "unsupervised"}) {
    app::TimeseriesRecorder recorder;
    (void)app::run_guidance(scenario::paper_scenario(), law, registry, &recorder);
    std::filesystem::create_directories(dir.path() / law);
    std::ofstream(dir.path() / law / "timeseries.csv") << recorder.csv();
    std::ofstream(dir.path() / law / "timeseries.units.json") << recorder.units_json();
  }
  const std::string command = "/usr/bin/python3 '" WAYGUIDE_REPO_DIR "/tools/plot_run.py' '" +
                              dir.path().string() + "' --formats png --no-html -q";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_TRUE(
      std::filesystem::is_regular_file(dir.path() / "figures" / "signals_proportional.png"));
  // A law that declares no signals of its own gets no such figure.
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "figures" / "signals_unsupervised.png"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / "figures" / "fig2_proportional.png"));
}

}  // namespace
}  // namespace wayguide
