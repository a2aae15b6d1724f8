#include "yaml_bridge.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace py = pybind11;

namespace wayguide::python {

namespace {

// A scenario is a shallow tree (its deepest key is five levels down): a Python value nested
// deeper than this, or one that contains itself, is refused before it reaches yaml-cpp, whose
// recursive copy and destructor would otherwise overflow the stack and take the interpreter down.
constexpr int kMaxDepth = 64;

struct Conversion {
  std::string path;                   // where in the value, for the error ("x.list[0][3]")
  std::vector<const PyObject*> open;  // the containers being converted, outermost first
};

[[noreturn]] void refuse(const Conversion& c, const std::string& why) {
  std::string where = c.path;
  if (where.size() > 100) where = where.substr(0, 60) + "..." + where.substr(where.size() - 30);
  throw py::value_error(where + ": " + why);
}

YAML::Node convert(const py::handle& value, Conversion& c);

// Enters a container: depth and cycle checked; leaves it on destruction.
class Enter {
 public:
  Enter(const py::handle& value, Conversion& c) : c_(c) {
    if (static_cast<int>(c.open.size()) >= kMaxDepth)
      refuse(c, "nested more than " + std::to_string(kMaxDepth) +
                    " levels deep (a scenario's values are a few levels deep)");
    if (std::find(c.open.begin(), c.open.end(), value.ptr()) != c.open.end())
      refuse(c, "contains itself (a list or dict that holds itself cannot be written as YAML)");
    c.open.push_back(value.ptr());
  }
  ~Enter() { c_.open.pop_back(); }
  Enter(const Enter&) = delete;
  Enter& operator=(const Enter&) = delete;

 private:
  Conversion& c_;
};

YAML::Node child(const py::handle& value, Conversion& c, const std::string& step) {
  const std::size_t before = c.path.size();
  c.path += step;
  YAML::Node out = convert(value, c);
  c.path.resize(before);
  return out;
}

YAML::Node convert(const py::handle& value, Conversion& c) {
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
    const Enter entered(value, c);
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : value.cast<py::dict>()) {
      const std::string key = py::str(item.first).cast<std::string>();
      map[key] = child(item.second, c, "." + key.substr(0, 40));
    }
    return map;
  }
  if (py::hasattr(value, "tolist") && !py::isinstance<py::str>(value))
    return convert(value.attr("tolist")(), c);  // numpy arrays and numpy scalars
  if (py::isinstance<py::sequence>(value)) {
    const Enter entered(value, c);
    YAML::Node list(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : value.cast<py::sequence>())
      list.push_back(child(item, c, "[" + std::to_string(i++) + "]"));
    return list;
  }
  if (py::hasattr(value, "__fspath__")) return YAML::Node(py::str(value).cast<std::string>());
  throw py::type_error("cannot put a " + py::str(value.get_type()).cast<std::string>() +
                       " into a scenario (numbers, text, lists and dicts only)");
}

}  // namespace

YAML::Node to_yaml(const py::handle& value, const std::string& name) {
  Conversion c;
  c.path = name;
  return convert(value, c);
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
