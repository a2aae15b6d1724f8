#include "wayguide/config/yaml_path.hpp"

#include <algorithm>
#include <optional>
#include <sstream>
#include <vector>

#include "wayguide/config/csv.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/config/yaml_util.hpp"

namespace wayguide::config {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// An index into a list of `size`, or nothing: "99999999999999999999" is no index of any list,
// not an exception from std::stoul.
std::optional<std::size_t> list_index(const std::string& s, std::size_t size) {
  if (!is_digits(s) || s.size() > 18) return std::nullopt;
  const auto i = static_cast<std::size_t>(std::stoull(s));
  if (i >= size) return std::nullopt;
  return i;
}

void set_at(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
            const YAML::Node& value, const std::string& where, const std::string& path) {
  const std::string& key = parts[i];
  const bool last = i + 1 == parts.size();
  if (node.IsSequence()) {
    const std::optional<std::size_t> index = list_index(key, node.size());
    if (!index)
      throw ConfigError(where + ": override '" + path + "': '" + key +
                        "' is not an index of a list of " + std::to_string(node.size()));
    YAML::Node child = node[*index];
    if (last) node[*index] = YAML::Clone(value);
    else set_at(child, parts, i + 1, value, where, path);
    return;
  }
  if (node.IsScalar())
    throw ConfigError(where + ": override '" + path + "': '" + parts[i - 1] +
                      "' is a value, not a mapping");
  if (last) {
    node[key] = YAML::Clone(value);
    return;
  }
  if (!node[key] || node[key].IsNull()) node[key] = YAML::Node(YAML::NodeType::Map);
  set_at(node[key], parts, i + 1, value, where, path);
}

void scale_all(YAML::Node node, double factor, const std::string& where) {
  if (node.IsScalar()) {
    const double v = parse_number(node, where);
    node = format_number(v * factor);
  } else if (node.IsSequence() || node.IsMap()) {
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) scale_all(node[i], factor, where);
    } else {
      for (auto it = node.begin(); it != node.end(); ++it) scale_all(it->second, factor, where);
    }
  }
}

YAML::Node find_path(YAML::Node node, const std::vector<std::string>& parts,
                     const std::string& where, const std::string& path) {
  YAML::Node cur = node;
  for (const std::string& key : parts) {
    YAML::Node next;
    const std::optional<std::size_t> index =
        cur.IsSequence() ? list_index(key, cur.size()) : std::nullopt;
    if (index) next = cur[*index];
    else if (cur.IsMap() && cur[key]) next = cur[key];
    else throw ConfigError(where + ": path '" + path + "' does not exist in the scenario");
    cur.reset(next);
  }
  return cur;
}

}  // namespace

void set_yaml_path(YAML::Node tree, const std::string& path, const YAML::Node& value,
                   const std::string& where) {
  const std::vector<std::string> parts = split_path(path);
  if (parts.empty() ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
    throw ConfigError(where + ": '" + path + "' is not a dotted path");
  set_at(tree, parts, 0, value, where, path);
}

void scale_yaml_path(YAML::Node tree, const std::string& path, double factor,
                     const std::string& where) {
  YAML::Node target = find_path(tree, split_path(path), where, path);
  scale_all(target, factor, where + ": " + path);
}

}  // namespace wayguide::config
