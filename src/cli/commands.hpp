#pragma once
/// @file
/// The subcommands of `wayguide` and what the built targets plug into them. Each command lives
/// in its own file (cmd_<name>.cpp) and registers itself with one WAYGUIDE_COMMAND line; the
/// files of a command that needs an optional target are compiled only when that target is built
/// (CMakeLists.txt), so no code here asks which targets exist.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::cli {

/// The exit codes of every command (README.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed =
      1,           ///< the command ran, but a flight, fit or plan failed, or a file was not written
  kExitUsage = 2,  ///< a bad command line or bad input (scenario, campaign, log): nothing ran
  // 130 and 143: stopped by SIGINT or SIGTERM (wayguide/app/interrupt.hpp).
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

/// `text` with its words wrapped at `width` columns (its own line breaks kept).
std::string wrap_words(const std::string& text, std::size_t width);
/// A help formatter that wraps every description at `width` columns (src/cli/help_format.cpp);
/// set on the top-level app before the commands are added, which inherit it.
std::shared_ptr<CLI::Formatter> wrapping_help_formatter(std::size_t width);

/// A bash completion script for `app`: every subcommand and option, and the choices of the
/// options that have a fixed set (src/cli/completion.cpp).
std::string bash_completion(const CLI::App& app);

/// What the built targets plug into the command: every guidance law, and the steps that turn a
/// scenario into one that flies (the planners' planning of `places`).
using ScenarioSteps = std::vector<std::function<void(scenario::Scenario&)>>;
struct Plugins {
  scenario::GuidanceRegistry guidance;
  ScenarioSteps scenario_steps;
  /// Runs every scenario step on `scenario`; throws ConfigError when it still has no waypoints.
  void prepare(scenario::Scenario& scenario) const;
};

/// The plug-ins of this build: the core's laws, those of the optional targets (listed by CMake),
/// and the scenario steps of the command's own files.
Plugins make_plugins();

/// Every guidance law the built targets provide (make_plugins().guidance).
scenario::GuidanceRegistry make_registry();

/// Runs the scenario steps of this build on `scenario` (make_plugins().prepare(scenario)).
void prepare_scenario(scenario::Scenario& scenario);

/// Adds one subcommand to `app`; `plugins` outlives the parse.
using CommandAdder = void (*)(CLI::App& app, const Plugins& plugins);

/// The subcommands of this build, in the order of their files in CMakeLists.txt.
struct Commands {
  std::vector<CommandAdder> adders;
  void add(CommandAdder adder) { adders.push_back(adder); }
};
Commands make_commands();

/// The number of single-character insertions, deletions, substitutions and swaps of neighbours
/// that turn a into b (optimal string alignment).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// What is wrong with a command line (argv without the program's name) whose command or long
/// option `app` does not know and a close known name exists ("unknown option '--guidence' for
/// 'wayguide run'; did you mean '--guidance'?"); empty otherwise, for CLI11 to judge the rest.
std::string unknown_name_error(const CLI::App& app, const std::vector<std::string>& args);

/// The `wayguide` application: every command of this build added to `app`.
void add_commands(CLI::App& app, const Plugins& plugins);

void add_run_command(CLI::App& app, const Plugins& plugins);
void add_campaign_command(CLI::App& app, const Plugins& plugins);
/// Only in a build with the estimators (src/cli/cmd_identify.cpp).
void add_identify_command(CLI::App& app, const Plugins& plugins);
/// Only in a build with the planners (src/cli/cmd_plan.cpp).
void add_plan_command(CLI::App& app, const Plugins& plugins);

}  // namespace wayguide::cli

/// Registers a subcommand: one line in its file, outside any namespace.
#define WAYGUIDE_COMMAND(id, adder)                                                        \
  void wayguide_command_##id(::wayguide::cli::Commands& registry);                         \
  void wayguide_command_##id(::wayguide::cli::Commands& registry) { registry.add(adder); } \
  static_assert(true, "WAYGUIDE_COMMAND ends with a semicolon")

/// Registers a scenario step (`void step(scenario::Scenario&)`): one line in its file, outside any
/// namespace.
#define WAYGUIDE_SCENARIO_STEP(id, step)                                       \
  void wayguide_scenario_step_##id(::wayguide::cli::ScenarioSteps& registry);  \
  void wayguide_scenario_step_##id(::wayguide::cli::ScenarioSteps& registry) { \
    registry.emplace_back(step);                                               \
  }                                                                            \
  static_assert(true, "WAYGUIDE_SCENARIO_STEP ends with a semicolon")
