#include "wayguide/app/manifest.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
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

nlohmann::ordered_json build_provenance() {
  nlohmann::ordered_json b;
  b["commit"] = build_commit_full();
  b["dirty"] = build_tree_dirty();
  b["type"] = build_type();
  b["compiler"] = build_compiler();
  nlohmann::ordered_json libraries = nlohmann::ordered_json::object();
  for (const auto& [name, version] : build_dependencies()) libraries[name] = version;
  b["libraries"] = libraries;
  return b;
}

namespace {

// Now, in UTC, to the second: "2026-12-25T07:59:03Z".
std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text.data();
}

std::string host_name() {
  std::array<char, 256> name{};
  if (::gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

}  // namespace

std::string manifest_json(const Manifest& manifest) {
  nlohmann::ordered_json j;
  j["wayguide"] = version_string();
  j["commit"] = build_commit();
  j["created"] = utc_now();
  j["host"] = host_name();
  j["build"] = build_provenance();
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
