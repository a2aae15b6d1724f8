#include "helper_scripts.hpp"

#include <cstdlib>
#include <system_error>

#include "wayguide/config/messages.hpp"
#include "wayguide/config/subprocess.hpp"

namespace wayguide::cli {

std::filesystem::path helper_script(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path().parent_path() / "share" / "wayguide" / "tools" / name;
    if (fs::exists(installed, ec)) return installed;
  }
  fs::path source = fs::path(WAYGUIDE_SOURCE_DIR) / "tools" / name;
  if (fs::exists(source, ec)) return source;
  return {};
}

std::string plotting_interpreter() {
  const char* chosen = std::getenv("WAYGUIDE_PYTHON");
  return chosen != nullptr && *chosen != '\0' ? chosen : "/usr/bin/python3";
}

bool run_plotting_script(const std::string& name, const std::vector<std::string>& args,
                         const std::string& complete, bool quiet) {
  const std::filesystem::path script = helper_script(name);
  const std::string python = plotting_interpreter();
  std::error_code ec;
  if (script.empty() || !std::filesystem::exists(python, ec)) {
    config::warning("no figures: " + config::shortened(python, 200) + " or tools/" + name +
                    " is missing; " + complete + " are complete" +
                    (std::getenv("WAYGUIDE_PYTHON") != nullptr
                         ? " (the interpreter is WAYGUIDE_PYTHON's)"
                         : ""));
    return false;
  }
  // An argument vector, never a shell command line: no path can be read as shell syntax.
  std::vector<std::string> argv = {python, script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  if (quiet) argv.emplace_back("--quiet");  // its progress only: its errors still show
  int rc = 0;
  try {
    rc = config::run_program(argv);
  } catch (const std::exception& e) {
    config::warning(std::string("the figures were not drawn: ") + e.what() + "; " + complete +
                    " are complete");
    return false;
  }
  if (rc != 0) {
    config::warning("the figures were not drawn (" + script.string() + " exited with " +
                    std::to_string(rc) + "); " + complete + " are complete");
    return false;
  }
  return true;
}

std::string path_argument(const std::filesystem::path& path) {
  const std::string text = path.string();
  return !text.empty() && text[0] == '-' ? "./" + text : text;
}

bool make_figures(const std::filesystem::path& results_dir, const std::filesystem::path& shown_as,
                  bool quiet) {
  std::vector<std::string> args = {path_argument(results_dir)};
  if (!shown_as.empty()) args.insert(args.end(), {"--shown-as", path_argument(shown_as)});
  return run_plotting_script("plot_run.py", args, "the CSV and JSON results", quiet);
}

bool make_campaign_report(const std::filesystem::path& campaign_dir, bool quiet) {
  return run_plotting_script("campaign_report.py", {path_argument(campaign_dir)},
                             "the CSV and JSON results", quiet);
}

}  // namespace wayguide::cli
