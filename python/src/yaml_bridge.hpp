#pragma once
// YAML nodes to and from Python objects (dicts, lists, numbers, strings, bools, None), for the
// scenario overrides, the model files and a Python law's parameters.

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace wayguide::python {

/// A Python value as a YAML node; throws TypeError for a type YAML cannot hold, ValueError (naming
/// where in the value, from `name`) for one nested more than 64 levels deep or that contains itself.
YAML::Node to_yaml(const pybind11::handle& value, const std::string& name = "value");
/// A YAML node as a Python value (numbers as int or float where they read as such).
pybind11::object from_yaml(const YAML::Node& node);

}  // namespace wayguide::python
