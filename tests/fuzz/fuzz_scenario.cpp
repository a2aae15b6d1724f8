/// libFuzzer harness: scenario YAML (scenario::parse_scenario). Bad input must be a ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wayguide::scenario::Scenario s =
        wayguide::scenario::parse_scenario(text, "fuzz/scenario.yaml");
    // Building the disturbance is part of reading: its terms are validated there.
    (void)wayguide::scenario::build_disturbance(s);
  } catch (const wayguide::config::ConfigError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_scenario", e);
  }
  return 0;
}
