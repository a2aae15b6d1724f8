#include "wayguide/app/manifest.hpp"

#include <fstream>
#include <iterator>

#include "wayguide/version.hpp"

namespace wayguide::app {

std::vector<std::string> process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::string arg;
  for (char c : text) {
    if (c == '\0') {
      args.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  if (!arg.empty()) args.push_back(arg);
  return args;
}

std::string manifest_json(const Manifest& manifest) {
  nlohmann::ordered_json j;
  j["wayguide"] = version_string();
  j["commit"] = build_commit();
  j["command"] = manifest.command;
  j["command_line"] = process_command_line();
  j["seeds"] = manifest.seeds;
  j["guidance"] = manifest.guidance;
  nlohmann::ordered_json scenarios = nlohmann::ordered_json::array();
  for (const ManifestScenario& s : manifest.scenarios) {
    nlohmann::ordered_json e;
    e["name"] = s.name;
    e["file"] = s.file;
    if (!s.setting.empty()) e["setting"] = s.setting;
    e["yaml"] = s.yaml;
    scenarios.push_back(e);
  }
  j["scenarios"] = scenarios;
  for (const auto& [key, value] : manifest.extra.items()) j[key] = value;
  // Text that is not UTF-8 (a command-line argument) is replaced, never a failed write.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace wayguide::app
