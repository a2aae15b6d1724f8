#pragma once
/// @file
/// The Python helper scripts that draw figures from result files (tools/*.py), found and run
/// without a shell. Figures are an extra: a missing interpreter or a failing script is a warning,
/// never an error, because the CSV and JSON files they read are already complete.

#include <filesystem>
#include <string>
#include <vector>

namespace wayguide::app {

/// The helper script `name` (e.g. "plot_run.py"): from `share/wayguide/tools/` beside an installed
/// binary when there is one, else from the source tree's `tools/`. Empty when neither exists.
std::filesystem::path helper_script(const std::string& name);

/// Runs `/usr/bin/python3 tools/<name> ARGS... [--quiet]`. Returns false, after a warning on
/// stderr that ends with "; <complete> are complete", when the interpreter or the script is
/// missing, cannot start or fails. `quiet` silences the script's progress, not its errors.
bool run_plotting_script(const std::string& name, const std::vector<std::string>& args,
                         const std::string& complete, bool quiet = false);

}  // namespace wayguide::app
