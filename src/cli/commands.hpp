#pragma once
/// @file
/// The subcommands of `wayguide`. Each lives in its own file (cmd_<name>.cpp); commands of
/// optional targets exist only when that target is built.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::cli {

/// The exit codes of every command (README.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed =
      1,           ///< the command ran, but a flight, fit or plan failed, or a file was not written
  kExitUsage = 2,  ///< a bad command line or bad input (scenario, campaign, log): nothing ran
  // 130 and 143: stopped by SIGINT or SIGTERM (io/interrupt.hpp).
};

/// The options every command has, with one meaning everywhere.
struct CommonOptions {
  std::string out;                ///< -o/--out: the output folder (a default per command)
  bool no_plots = false;          ///< --no-plots: no figures (no Python run)
  bool quiet = false;             ///< -q/--quiet: nothing on stderr but warnings and errors
  bool verbose = false;           ///< -v/--verbose: also every file written
  std::string progress = "auto";  ///< --progress auto|always|never
  bool show_progress() const { return !quiet && progress != "never"; }
};

/// Adds -o/--out, --no-plots (when the command draws figures), -q/--quiet, -v/--verbose and
/// --progress to `cmd`. `out_help` says what the output folder's default is.
void add_common_options(CLI::App* cmd, CommonOptions& options, const std::string& out_help,
                        bool plots);

/// With --verbose: lists every file under `dir` on stderr ("wrote DIR/FILE").
void report_written(const CommonOptions& options, const std::filesystem::path& dir);

/// A name for a default output folder: letters, digits, '.', '-' and '_' kept, anything else '_'.
std::string folder_name(const std::string& text);

/// A bash completion script for `app`: every subcommand and option, and the choices of the
/// options that have a fixed set (src/cli/completion.cpp).
std::string bash_completion(const CLI::App& app);

/// Every guidance law the built targets provide.
scenario::GuidanceRegistry make_registry();

/// Hook run on every scenario before it flies: plans an unordered set of places into waypoints
/// when the planners are built (src/cli/plan_hook.cpp), otherwise rejects such a scenario.
void prepare_scenario(scenario::Scenario& scenario);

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
