#pragma once
/// @file
/// The key tables of docs/scenarios.md that are made from parameter structs' field lists
/// (wayguide/fields.hpp); a test checks that the document holds exactly these.

#include <string>
#include <utility>
#include <vector>

#include "wayguide/config/field_reader.hpp"

namespace wayguide::scenario {

/// (block name, rows) for each section of a scenario file that is one parameter struct.
std::vector<std::pair<std::string, std::vector<config::FieldRow>>> scenario_field_tables();

}  // namespace wayguide::scenario
