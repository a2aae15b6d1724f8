/// libFuzzer harness: scenario YAML (io::parse_scenario). Bad input must be a ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/io/scenario.hpp"
#include "wayguide/io/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wayguide::io::Scenario s = wayguide::io::parse_scenario(text, "fuzz/scenario.yaml");
    // Building the disturbance is part of reading: its terms are validated there.
    (void)wayguide::io::build_disturbance(s);
  } catch (const wayguide::io::ConfigError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_scenario", e);
  }
  return 0;
}
