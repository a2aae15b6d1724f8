#pragma once
/// @file
/// One list of fields per parameter struct. A struct names each field once, in
///
///     template <class Self, class Visitor>
///     static void visit_fields(Self& self, Visitor& v) {
///       v.field({"mass", "kg", "m, the vehicle's mass", FieldRule::Positive}, self.mass);
///       v.choice({"thrust", "", "T = ‖f̄‖ or T = f̄·z_b"}, self.thrust_mode, kThrustModes);
///       v.nested("rotor", self.rotor);
///     }
///
/// (`Self` is the struct or the const struct), and everything else follows from that one list:
/// validate() (validate_fields() below), reading from a file with file:line:key errors
/// (config::read_fields), and the key tables of docs/scenarios.md (config::field_rows). A
/// field's default is the struct's own member initialiser, nowhere else. Rules that tie two
/// fields together stay in the struct's validate(), after validate_fields().

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace wayguide {

/// What every value of a field (every entry of a vector field) must be.
enum class FieldRule {
  Any,          ///< any finite number
  Positive,     ///< > 0 (an integer: >= 1)
  NonNegative,  ///< >= 0
  Fraction,     ///< in [0, 1]
};

/// The rule as the documentation and the messages write it: "> 0", ">= 0", "in [0, 1]", "".
inline const char* rule_text(FieldRule rule) {
  switch (rule) {
    case FieldRule::Positive:
      return "> 0";
    case FieldRule::NonNegative:
      return ">= 0";
    case FieldRule::Fraction:
      return "in [0, 1]";
    case FieldRule::Any:
      break;
  }
  return "";
}

/// Whether `value` obeys `rule` (NaN obeys none).
inline bool obeys(FieldRule rule, double value) {
  switch (rule) {
    case FieldRule::Positive:
      return std::isfinite(value) && value > 0.0;
    case FieldRule::NonNegative:
      return std::isfinite(value) && value >= 0.0;
    case FieldRule::Fraction:
      return value >= 0.0 && value <= 1.0;
    case FieldRule::Any:
      break;
  }
  return std::isfinite(value);
}

/// A field: its key in files, its unit ("" for none), one line of meaning, and its rule.
struct FieldInfo {
  const char* key;
  const char* unit;
  const char* doc;
  FieldRule rule = FieldRule::Any;
  /// A vector field that is a diagonal matrix: messages name entry i as "(i+1,i+1)", not "[i]".
  bool diagonal = false;
};

/// The names of an enum field's values, in the order the documentation lists them.
template <class E>
using FieldChoices = std::vector<std::pair<const char*, E>>;

/// The name of `value` among `choices` ("" when it has none).
template <class E>
const char* choice_name(const FieldChoices<E>& choices, E value) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return "";
}

/// Checks every field of a struct against its rule; throws std::invalid_argument
/// "PREFIX.key must be > 0, got -2" (a vector's entry: "PREFIX.key[1] must be ...").
class FieldValidator {
 public:
  explicit FieldValidator(std::string prefix) : prefix_(std::move(prefix)) {}

  void field(const FieldInfo& f, double value) const { check(name(f.key), f.rule, value); }
  template <int N>
  void field(const FieldInfo& f, const Eigen::Matrix<double, N, 1>& value) const {
    for (int i = 0; i < N; ++i) {
      const std::string k = std::to_string(i + (f.diagonal ? 1 : 0));
      check(name(f.key) + (f.diagonal ? "(" + k + "," + k + ")" : "[" + k + "]"), f.rule, value[i]);
    }
  }
  void field(const FieldInfo& f, std::uint64_t value) const {
    if (f.rule == FieldRule::Positive && value == 0)
      throw std::invalid_argument(name(f.key) + " must be >= 1, got 0");
  }
  void field(const FieldInfo& f, std::uint32_t value) const {
    field(f, static_cast<std::uint64_t>(value));
  }
  void field(const FieldInfo& /*f*/, bool /*value*/) const {}
  template <class E>
  void choice(const FieldInfo& /*f*/, E /*value*/, const FieldChoices<E>& /*choices*/) const {}
  template <class T>
  void nested(const char* key, const T& value) const {
    const FieldValidator inner(name(key) + ".");
    T::visit_fields(value, inner);
  }

 private:
  std::string name(const char* key) const { return prefix_ + key; }
  static void check(const std::string& name, FieldRule rule, double value) {
    if (obeys(rule, value)) return;
    std::ostringstream msg;
    msg << name << " must be " << (rule == FieldRule::Any ? "finite" : rule_text(rule)) << ", got "
        << value;
    throw std::invalid_argument(msg.str());
  }

  std::string prefix_;
};

/// Checks every field of `value` against its rule (FieldValidator); `prefix` names the struct
/// in the message ("vehicle" gives "vehicle.mass must be > 0, got -1").
template <class T>
void validate_fields(const T& value, const std::string& prefix) {
  const FieldValidator validator(prefix.empty() ? prefix : prefix + ".");
  T::visit_fields(value, validator);
}

}  // namespace wayguide
