#pragma once
/// @file
/// Registers the MPC guidance laws with the scenario-driven registry:
///  - "mpc":    MpcGuidance on the nominal or identified reduced model (docs/mpc.md);
///  - "mpc-do": the offset-free variant with the input-disturbance observer.
/// Their builders read `guidance.mpc` / `guidance.mpc-do`: horizon, step, and the nested
/// mappings weights, constraints, solver (and observer for mpc-do); unknown keys are errors that
/// name the file, line and key.

#include <string>
#include <utility>
#include <vector>

#include "wayguide/config/field_reader.hpp"
#include "wayguide/mpc/mpc_params.hpp"
#include "wayguide/scenario/guidance_registry.hpp"

namespace wayguide::mpc {

/// Adds the MPC's laws (the WAYGUIDE_GUIDANCE_LAW lines of mpc/src) to `registry`; the
/// `wayguide` command gets them through CMake (cmake/plugins.cmake), not by calling this.
void register_mpc_guidance(scenario::GuidanceRegistry& registry);

/// Reads MpcParams from a guidance.<name> mapping, with thrust defaults from the context
/// (min 0.2 m g, max 0.8 of the rotors' total); throws config::ConfigError naming file, line, key.
MpcParams read_mpc_params(config::YamlMap& map, const scenario::GuidanceContext& context,
                          bool disturbance_observer);

/// The key tables of docs/mpc.md, (block name, rows), from the field lists that
/// read_mpc_params reads, with the thrust bounds' defaults as it sets them; a test checks that
/// the document holds exactly these.
std::vector<std::pair<std::string, std::vector<config::FieldRow>>> mpc_field_tables();

}  // namespace wayguide::mpc
