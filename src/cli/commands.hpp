#pragma once
/// @file
/// The subcommands of `wayguide`. Each lives in its own file (cmd_<name>.cpp); commands of
/// optional targets exist only when that target is built.

#include <CLI/CLI.hpp>

#include "wayguide/io/guidance_registry.hpp"
#include "wayguide/io/scenario.hpp"

namespace wayguide::cli {

/// Every guidance law the built targets provide.
io::GuidanceRegistry make_registry();

/// Hook run on every scenario before it flies: plans an unordered set of places into waypoints
/// when the planners are built (src/cli/plan_hook.cpp), otherwise rejects such a scenario.
void prepare_scenario(io::Scenario& scenario);

void add_run_command(CLI::App& app);
#ifdef WAYGUIDE_HAS_CAMPAIGN
void add_campaign_command(CLI::App& app);
#endif
#ifdef WAYGUIDE_HAS_ESTIMATORS
void add_identify_command(CLI::App& app);
#endif
#ifdef WAYGUIDE_HAS_PLANNERS
void add_plan_command(CLI::App& app);
#endif

}  // namespace wayguide::cli
