#include "yaml_bridge.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace py = pybind11;

namespace wayguide::python {

YAML::Node to_yaml(const py::handle& value) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (std::isnan(v)) return YAML::Node(".nan");
    if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
    // repr() is the shortest text that reads back to the same double.
    return YAML::Node(py::repr(py::float_(v)).cast<std::string>());
  }
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : value.cast<py::dict>())
      map[py::str(item.first).cast<std::string>()] = to_yaml(item.second);
    return map;
  }
  if (py::hasattr(value, "tolist") && !py::isinstance<py::str>(value))
    return to_yaml(value.attr("tolist")());  // numpy arrays and numpy scalars
  if (py::isinstance<py::sequence>(value)) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& item : value.cast<py::sequence>()) list.push_back(to_yaml(item));
    return list;
  }
  if (py::hasattr(value, "__fspath__")) return YAML::Node(py::str(value).cast<std::string>());
  throw py::type_error("cannot put a " + py::str(value.get_type()).cast<std::string>() +
                       " into a scenario (numbers, text, lists and dicts only)");
}

py::object from_yaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return py::none();
    case YAML::NodeType::Sequence: {
      py::list out;
      for (const auto& item : node) out.append(from_yaml(item));
      return std::move(out);
    }
    case YAML::NodeType::Map: {
      py::dict out;
      for (const auto& item : node) out[py::str(item.first.Scalar())] = from_yaml(item.second);
      return std::move(out);
    }
    case YAML::NodeType::Scalar:
      break;
  }
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return py::str(text);  // quoted in the file: text, whatever it reads
  if (text == "true" || text == "True") return py::bool_(true);
  if (text == "false" || text == "False") return py::bool_(false);
  long long integer = 0;
  const char* end = text.data() + text.size();
  if (auto [p, ec] = std::from_chars(text.data(), end, integer); ec == std::errc() && p == end)
    return py::int_(integer);
  double number = 0.0;
  if (YAML::convert<double>::decode(node, number)) return py::float_(number);
  return py::str(text);
}

}  // namespace wayguide::python
