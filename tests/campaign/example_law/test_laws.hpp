#pragma once
// The guidance laws registered from this test binary (its WAYGUIDE_GUIDANCE_LAW lines, listed by
// CMake as the library's are), and the registry the contract suite runs on.
#include "commands.hpp"
#include "wayguide/scenario/guidance_registry.hpp"

void wayguide_test_guidance_laws(wayguide::scenario::GuidanceRegistry& registry);

namespace wayguide::testing {

/// The command's plug-ins plus the test binary's laws.
inline cli::Plugins plugins_with_test_laws() {
  cli::Plugins plugins = cli::make_plugins();
  wayguide_test_guidance_laws(plugins.guidance);
  return plugins;
}

inline scenario::GuidanceRegistry registry_with_test_laws() {
  return plugins_with_test_laws().guidance;
}

}  // namespace wayguide::testing
