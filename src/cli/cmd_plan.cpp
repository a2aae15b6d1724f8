// `wayguide plan SCENARIO --out DIR`: order and connect the scenario's places among its obstacles
// and write the mission that `wayguide run` flies, a table and figures (docs/planning.md).
#include "commands.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "helper_scripts.hpp"
#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/planners/scenario_planning.hpp"
#include "wayguide/scenario/mission_file.hpp"

namespace wayguide::cli {
namespace {

struct PlanArgs {
  std::string scenario;
  CommonOptions common;
  bool reproducible = false;
};

// Every entry `wayguide plan` writes: mission.yaml, mission.plan, mission.waypoints, plan.md,
// plan.json, figures/.
std::filesystem::path foreign_to_plan(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::filesystem::path name = entry.path().filename();
    if (app::is_leftover_of_a_writer(name)) continue;
    if (entry.is_directory() && name == "figures") continue;
    if (entry.is_regular_file() &&
        (name == "mission.yaml" || name == "mission.plan" || name == "mission.waypoints" ||
         name == "plan.md" || name == "plan.json" || name == "manifest.json" ||
         name == "report.html"))
      continue;
    return name;
  }
  return {};
}

void plan(const PlanArgs& args) {
  scenario::Scenario scenario = scenario::load_scenario(args.scenario);
  if (!planners::has_places(scenario))
    throw config::ConfigError(scenario.file + ": the scenario has no `places:` to plan");

  // The mission is read, checked and planned before any output folder exists.
  planners::PlanOptions options;
  const planners::PlanProblem problem = planners::problem_from_scenario(scenario, options);
  const planners::PlanResult result = planners::plan_scenario(scenario, problem, options);
  const std::string mission = planners::mission_scenario_yaml(scenario, result);
  // The same sequence for a ground station: QGroundControl loads either file and flies it.
  const std::vector<Waypoint> sequence = result.waypoints();
  const std::string qgc_plan = scenario::write_qgc_plan(problem.home, sequence);
  const std::string wpl = scenario::write_qgc_wpl(problem.home, sequence);
  const std::string table = planners::plan_table_markdown(problem, result, args.reproducible);
  const std::string json = planners::plan_json(problem, result, args.reproducible).dump(2) + "\n";

  const std::filesystem::path target =
      args.common.out.empty() ? "results/" + folder_name(scenario.name) + "-plan" : args.common.out;
  app::ResultFolder folder(target, foreign_to_plan, "wayguide plan");
  const std::filesystem::path out = folder.dir();
  try {
    config::write_file_atomically(out / "mission.yaml", mission);
    config::write_file_atomically(out / "mission.plan", qgc_plan);
    config::write_file_atomically(out / "mission.waypoints", wpl);
    config::write_file_atomically(out / "plan.md", table);
    config::write_file_atomically(out / "plan.json", json);
    app::Manifest manifest;
    manifest.command = "plan";
    manifest.scenarios.push_back({scenario.name, scenario.file, "", scenario.yaml});
    manifest.seeds = {scenario.sim.seed};
    config::write_file_atomically(out / "manifest.json", app::manifest_json(manifest));
    if (!args.common.no_plots)
      run_plotting_script(
          "plot_plan.py",
          {path_argument(out / "plan.json"), "--out", path_argument(out / "figures")},
          "the plan files");
    folder.commit();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "; " + folder.state_after_failure());
  }
  report_written(args.common, target);
  if (args.common.quiet) return;
  std::cout << table;
  std::cerr << "wrote " << (target / "mission.yaml").string() << "; fly it with `wayguide run "
            << (target / "mission.yaml").string() << "`\n";
}

}  // namespace

void add_plan_command(CLI::App& app, const Plugins& /*plugins*/) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Order and connect a scenario's places among its obstacles (OMPL) and write the "
      "mission (mission.yaml, which `wayguide run` flies; mission.plan and mission.waypoints "
      "for QGroundControl), a table and figures");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file with `places:`")
      ->required()
      ->check(CLI::ExistingFile);
  add_common_options(cmd, args->common, "results/<scenario name>-plan", true);
  cmd->add_flag("--reproducible", args->reproducible,
                "Leave planning times out of the files, so two runs compare byte for byte");
  cmd->callback([args] { plan(*args); });
}

}  // namespace wayguide::cli

WAYGUIDE_COMMAND(plan, wayguide::cli::add_plan_command);
