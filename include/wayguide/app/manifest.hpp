#pragma once
/// @file
/// manifest.json, the provenance of a result folder (`run`, `campaign`, `identify`, `plan`):
/// wayguide's version and commit, when and where it was written, how the build was made (its
/// compiler and libraries), the command line, the scenarios as flown (YAML text, after every
/// override) and the seeds. docs/files.md describes it.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace wayguide::app {

/// One scenario a folder's results were flown on.
struct ManifestScenario {
  std::string name;     ///< the scenario's `name`
  std::string file;     ///< where it was read from ("<built-in paper scenario>" for the default)
  std::string setting;  ///< a campaign's setting; empty for `wayguide run`
  std::string yaml;     ///< the scenario as flown (Scenario::yaml)
};

struct Manifest {
  std::string command;  ///< "run", "campaign", "identify", "plan"
  std::vector<ManifestScenario> scenarios;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> guidance;  ///< the guidance laws flown (empty: none)
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();  ///< command-specific fields
};

/// The command line of this process, one argument per entry (/proc/self/cmdline; empty where
/// it cannot be read).
std::vector<std::string> process_command_line();

/// How this build was made: {"commit": the full hash, "dirty": tracked files differed from it,
/// "type": the build type, "compiler", "libraries": {name: version}} (wayguide/version.hpp).
nlohmann::ordered_json build_provenance();

/// manifest.json's text: {"wayguide": version, "commit": build commit (git describe), "created":
/// UTC date and time, "host", "build": build_provenance(), "command", "command_line", "seeds",
/// "guidance", "scenarios": [{name, file, setting, yaml}], then `extra`'s fields}.
std::string manifest_json(const Manifest& manifest);

}  // namespace wayguide::app
