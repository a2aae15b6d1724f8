#pragma once
/// @file
/// Disturbance types by the name scenario files give in `disturbances[i].type`. Each type
/// registers its reader with one WAYGUIDE_DISTURBANCE line in the file that reads it
/// (src/scenario/disturbance_config.cpp for the core's); docs/scenarios.md lists their keys.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wayguide/config/yaml_util.hpp"
#include "wayguide/vehicle/disturbance.hpp"

namespace wayguide::scenario {

/// Reads a disturbance's mapping (its keys besides `type`) and builds it; errors name the key.
using DisturbanceBuilder = std::function<std::unique_ptr<Disturbance>(config::YamlMap& map)>;

struct DisturbanceType {
  std::string name;         ///< the `type` that selects it
  std::string description;  ///< one line
  DisturbanceBuilder build;
};

class DisturbanceRegistry {
 public:
  /// Every type of the core (none, sinusoid, constant, step, sum_of_sines, dryden).
  static DisturbanceRegistry with_core_types();

  void add(DisturbanceType type);
  /// In the order they were registered.
  std::vector<std::string> names() const;
  /// Builds the mapping's `type`; a ConfigError naming file, line and key for an unknown type,
  /// a bad value or an unknown key.
  std::unique_ptr<Disturbance> build(config::YamlMap& map) const;

 private:
  std::vector<DisturbanceType> types_;
};

}  // namespace wayguide::scenario

/// Registers a disturbance type: one line in its reader's source file, outside any namespace:
///
///     WAYGUIDE_DISTURBANCE(gust, {"gust", "what it is, one line", read_gust});
#define WAYGUIDE_DISTURBANCE(id, ...)                                                   \
  void wayguide_disturbance_##id(::wayguide::scenario::DisturbanceRegistry& registry);  \
  void wayguide_disturbance_##id(::wayguide::scenario::DisturbanceRegistry& registry) { \
    registry.add(__VA_ARGS__);                                                          \
  }                                                                                     \
  static_assert(true, "WAYGUIDE_DISTURBANCE ends with a semicolon")
