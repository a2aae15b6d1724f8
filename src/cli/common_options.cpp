// The options every `wayguide` command shares, with one meaning everywhere.
#include <algorithm>
#include <iostream>
#include <vector>

#include "commands.hpp"

namespace wayguide::cli {

void add_common_options(CLI::App* cmd, CommonOptions& options, const std::string& out_help,
                        bool plots) {
  cmd->add_option("-o,--out", options.out,
                  out_help.empty() ? "Output folder" : "Output folder (default: " + out_help + ")");
  if (plots) cmd->add_flag("--no-plots", options.no_plots, "Draw no figures");
  cmd->add_flag("-q,--quiet", options.quiet, "Print nothing on stderr but warnings and errors");
  cmd->add_flag("-v,--verbose", options.verbose, "Also list every file written");
  cmd->add_option("--progress", options.progress,
                  "Progress on stderr: auto (a line in place on a terminal, plain lines "
                  "otherwise), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
}

void report_written(const CommonOptions& options, const std::filesystem::path& dir) {
  if (!options.verbose || options.quiet) return;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file()) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) std::cerr << "wrote " << f.string() << "\n";
}

std::string folder_name(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '-' || c == '_';
    out += keep ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "results";
  return out;
}

}  // namespace wayguide::cli
