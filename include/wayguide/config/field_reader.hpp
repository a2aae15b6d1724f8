#pragma once
/// @file
/// Reading a parameter struct from a YAML mapping through its field list (wayguide/fields.hpp):
/// every key the list names, each checked against its rule, with errors naming the file, the
/// line and the key; absent keys keep the struct's defaults. And the list as rows of a table,
/// for the documentation.

#include <string>
#include <vector>

#include "wayguide/config/number_format.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/fields.hpp"

namespace wayguide::config {

/// A visitor that reads each field from a YamlMap (see read_fields).
class FieldReader {
 public:
  explicit FieldReader(YamlMap& map) : map_(map) {}

  void field(const FieldInfo& f, double& value);
  template <int N>
  void field(const FieldInfo& f, Eigen::Matrix<double, N, 1>& value) {
    const Eigen::VectorXd fallback = value;
    value = checked_vector(f, fallback, N);
  }
  void field(const FieldInfo& f, bool& value) { value = map_.boolean(f.key, value); }
  void field(const FieldInfo& f, std::uint64_t& value);
  /// A non-negative integer below 2^32 (a seed of a 32-bit generator): a larger one is an
  /// error rather than kept modulo 2^32, which would give two seeds the same stream.
  void field(const FieldInfo& f, std::uint32_t& value);
  template <class E>
  void choice(const FieldInfo& f, E& value, const FieldChoices<E>& choices) {
    std::vector<std::string> names;
    for (const auto& [name, v] : choices) names.emplace_back(name);
    const std::string chosen = map_.choice(f.key, choice_name(choices, value), names);
    for (const auto& [name, v] : choices)
      if (chosen == name) value = v;
  }
  template <class T>
  void nested(const char* key, T& value) {
    YamlMap inner = map_.map(key);
    FieldReader reader(inner);
    T::visit_fields(value, reader);
    inner.finish();
  }

 private:
  Eigen::VectorXd checked_vector(const FieldInfo& f, const Eigen::VectorXd& fallback, int n);

  YamlMap& map_;
};

/// Reads every field of `value` that `map` has (nested structs from nested mappings, each
/// finished: an unknown key in them is an error). `map` itself is not finished, so that the
/// caller may read keys of its own from it first.
template <class T>
void read_fields(YamlMap& map, T& value) {
  FieldReader reader(map);
  T::visit_fields(value, reader);
}

/// One row of a field table.
struct FieldRow {
  std::string key;            ///< dotted path below the struct's own key
  std::string default_value;  ///< the struct's default as a file would write it
  std::string unit;
  std::string rule;  ///< "> 0", ">= 0", "in [0, 1]", or a choice's "a or b"
  std::string doc;
};

/// A visitor that lists each field with its default (see field_rows).
class FieldTableWriter {
 public:
  FieldTableWriter(std::string prefix, std::vector<FieldRow>& rows)
      : prefix_(std::move(prefix)), rows_(rows) {}

  void field(const FieldInfo& f, double value) { add(f, number_text(value), rule_text(f.rule)); }
  template <int N>
  void field(const FieldInfo& f, const Eigen::Matrix<double, N, 1>& value) {
    std::string text = "[";
    for (int i = 0; i < N; ++i) text += (i ? ", " : "") + number_text(value[i]);
    add(f, text + "]", rule_text(f.rule));
  }
  void field(const FieldInfo& f, bool value) { add(f, value ? "true" : "false", "true or false"); }
  void field(const FieldInfo& f, std::uint64_t value) {
    add(f, std::to_string(value), f.rule == FieldRule::Positive ? "integer >= 1" : "integer >= 0");
  }
  void field(const FieldInfo& f, std::uint32_t value) {
    add(f, std::to_string(value),
        f.rule == FieldRule::Positive ? "integer in [1, 2^32)" : "integer in [0, 2^32)");
  }
  template <class E>
  void choice(const FieldInfo& f, E value, const FieldChoices<E>& choices) {
    std::string names;
    for (std::size_t i = 0; i < choices.size(); ++i)
      names += std::string(i == 0                    ? ""
                           : i + 1 == choices.size() ? " or "
                                                     : ", ") +
               "`" + choices[i].first + "`";
    add(f, std::string("`") + choice_name(choices, value) + "`", names);
  }
  template <class T>
  void nested(const char* key, const T& value) {
    FieldTableWriter inner(prefix_ + key + ".", rows_);
    T::visit_fields(value, inner);
  }

  /// A number as the tables write it: shortest round-trip text, or a multiple of pi as "pi/4".
  static std::string number_text(double value);

 private:
  void add(const FieldInfo& f, std::string default_value, std::string rule) {
    rows_.push_back({prefix_ + f.key, std::move(default_value), f.unit, std::move(rule), f.doc});
  }

  std::string prefix_;
  std::vector<FieldRow>& rows_;
};

/// The fields of a default-constructed T, keys prefixed with `prefix` ("vehicle." gives
/// "vehicle.mass").
template <class T>
std::vector<FieldRow> field_rows(const std::string& prefix, const T& value = T{}) {
  std::vector<FieldRow> rows;
  FieldTableWriter writer(prefix, rows);
  T::visit_fields(value, writer);
  return rows;
}

/// The rows as a Markdown table: | key | default | unit | valid | meaning |.
std::string field_table_markdown(const std::vector<FieldRow>& rows);

}  // namespace wayguide::config
