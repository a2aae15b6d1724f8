/// libFuzzer harness: campaign files (app::parse_campaign). The file is placed in
/// experiments/paper/ so that `scenarios: [scenario.yaml]` resolves to the paper's scenario and
/// the fuzzer reaches the overrides, sweeps and per-combination validation behind it.
#include <cstddef>
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "commands.hpp"
#include "fuzz_common.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/config/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const wayguide::scenario::GuidanceRegistry registry = wayguide::cli::make_registry();
  static const std::string file = std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/fuzz.yaml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // not YAML: load_campaign turns this into a ConfigError before parse_campaign
  }
  try {
    (void)wayguide::app::parse_campaign(root, file, true, registry);
  } catch (const wayguide::config::ConfigError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_campaign", e);
  }
  return 0;
}
