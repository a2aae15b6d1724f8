#pragma once
/// @file
/// The Python helper scripts that draw figures from result files (tools/*.py), found and run
/// without a shell: the command's, not the libraries' (which take a callback that draws, e.g.
/// app::RunOptions::figures). Figures are an extra: a missing interpreter or a failing script is
/// a warning, never an error, because the CSV and JSON files they read are already complete.

#include <filesystem>
#include <string>
#include <vector>

namespace wayguide::cli {

/// The helper script `name` (e.g. "plot_run.py"): from `share/wayguide/tools/` beside an installed
/// binary when there is one, else from the source tree's `tools/`. Empty when neither exists.
std::filesystem::path helper_script(const std::string& name);

/// The interpreter the scripts run with: $WAYGUIDE_PYTHON when set (a venv's or conda's python
/// with matplotlib and plotly), else Debian's /usr/bin/python3.
std::string plotting_interpreter();

/// Runs `PYTHON tools/<name> ARGS... [--quiet]` (plotting_interpreter()). Returns false, after a warning
/// (config::warning) that ends with "; <complete> are complete", when the interpreter or the
/// script is missing, cannot start or fails. `quiet` silences the script's progress, not its
/// errors.
bool run_plotting_script(const std::string& name, const std::vector<std::string>& args,
                         const std::string& complete, bool quiet = false);

/// A path as a script's argument: one that starts with '-' (a folder named "-h") as "./-h", so
/// that the script cannot read it as an option.
std::string path_argument(const std::filesystem::path& path);

/// Runs tools/plot_run.py on a results folder: the figures and report.html. `shown_as` is the
/// folder's name in the script's messages (a run writes into a temporary folder renamed at the
/// end); `quiet` as for run_plotting_script(). Returns false (with a warning) when
/// /usr/bin/python3 or matplotlib is missing or the script fails.
bool make_figures(const std::filesystem::path& results_dir,
                  const std::filesystem::path& shown_as = {}, bool quiet = false);

/// Runs tools/campaign_report.py on a campaign folder: DIR/report/ (tables.md, tables.tex,
/// summary.csv, the figures) and DIR/report.html. Returns false (with a warning) when
/// /usr/bin/python3 is missing or the script fails; `quiet` as for make_figures().
bool make_campaign_report(const std::filesystem::path& campaign_dir, bool quiet = false);

}  // namespace wayguide::cli
