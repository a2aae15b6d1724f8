// The plug-ins of this build, from the lists CMake generates (cmake/plugins.cmake).
#include "commands.hpp"

// Generated: the guidance laws of the optional targets this build has.
void wayguide_optional_guidance_laws(wayguide::scenario::GuidanceRegistry& registry);
// Generated: the WAYGUIDE_SCENARIO_STEP and WAYGUIDE_COMMAND lines of the command's files.
void wayguide_cli_scenario_steps(wayguide::cli::ScenarioSteps& registry);
void wayguide_cli_commands(wayguide::cli::Commands& registry);

namespace wayguide::cli {

void Plugins::prepare(scenario::Scenario& scenario) const {
  for (const auto& step : scenario_steps) step(scenario);
  if (scenario.sim.waypoints.empty())
    throw config::ConfigError(
        scenario.file +
        ": the scenario has no waypoint list, and no part of this build "
        "makes one from its other sections (places to plan need the planners: "
        "configure with -DWAYGUIDE_WITH_PLANNERS=ON and install libompl-dev)");
}

Plugins make_plugins() {
  Plugins plugins;
  plugins.guidance = scenario::GuidanceRegistry::with_core_laws();
  wayguide_optional_guidance_laws(plugins.guidance);
  wayguide_cli_scenario_steps(plugins.scenario_steps);
  return plugins;
}

scenario::GuidanceRegistry make_registry() { return make_plugins().guidance; }

void prepare_scenario(scenario::Scenario& scenario) { make_plugins().prepare(scenario); }

Commands make_commands() {
  Commands commands;
  wayguide_cli_commands(commands);
  return commands;
}

void add_commands(CLI::App& app, const Plugins& plugins) {
  for (const CommandAdder add : make_commands().adders) add(app, plugins);
}

}  // namespace wayguide::cli
