#pragma once
/// @file
/// Dotted paths into a YAML tree ("guidance.agsmc.c1", "waypoints.list.2.0"): setting a value
/// (a scenario override from a command line or a campaign setting) and scaling the numbers
/// under one (a campaign's mismatch sweep).

#include <yaml-cpp/yaml.h>

#include <string>

namespace wayguide::config {

/// Applies `value` at the dotted `path` of `tree` (map keys, or indices into lists), creating
/// maps as needed; throws ConfigError naming `where` and the path when a step is impossible.
void set_yaml_path(YAML::Node tree, const std::string& path, const YAML::Node& value,
                   const std::string& where);
/// Multiplies every number under `path` by `factor`; throws ConfigError naming `where` and the
/// path when it does not exist or holds what is not a number.
void scale_yaml_path(YAML::Node tree, const std::string& path, double factor,
                     const std::string& where);

}  // namespace wayguide::config
