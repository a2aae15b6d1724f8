#include "wayguide/config/field_reader.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace wayguide::config {

void FieldReader::field(const FieldInfo& f, double& value) {
  switch (f.rule) {
    case FieldRule::Positive:
      value = map_.positive(f.key, value);
      return;
    case FieldRule::NonNegative:
      value = map_.nonnegative(f.key, value);
      return;
    case FieldRule::Fraction:
      value = map_.nonnegative(f.key, value);
      if (value > 1.0) map_.fail(f.key, "must be in [0, 1]");
      return;
    case FieldRule::Any:
      break;
  }
  value = map_.number(f.key, value);
}

void FieldReader::field(const FieldInfo& f, std::uint64_t& value) {
  value = map_.unsigned_integer(f.key, value);
  if (f.rule == FieldRule::Positive && value == 0) map_.fail(f.key, "must be >= 1");
}

void FieldReader::field(const FieldInfo& f, std::uint32_t& value) {
  std::uint64_t wide = value;
  field(f, wide);
  if (wide > std::numeric_limits<std::uint32_t>::max())
    map_.fail(f.key, "must be below 2^32 = 4294967296, got " + std::to_string(wide));
  value = static_cast<std::uint32_t>(wide);
}

Eigen::VectorXd FieldReader::checked_vector(const FieldInfo& f, const Eigen::VectorXd& fallback,
                                            int n) {
  if (f.rule == FieldRule::Positive) return map_.positive_vector(f.key, fallback, n);
  Eigen::VectorXd v = map_.vector(f.key, fallback, n);
  for (int i = 0; i < n; ++i) {
    if (obeys(f.rule, v[i])) continue;
    std::ostringstream msg;
    msg << "entry " << i << " must be " << rule_text(f.rule) << ", got " << v[i];
    map_.fail(f.key, msg.str());
  }
  return v;
}

std::string FieldTableWriter::number_text(double value) {
  std::string plain = format_number(value);
  // A multiple of pi/12 reads better as one: 0.7853981633974483 is pi/4.
  const double twelfths = value / 3.14159265358979323846 * 12.0;
  const double whole = std::round(twelfths);
  if (plain.size() <= 8 || whole == 0.0 || std::abs(twelfths - whole) > 1e-9) return plain;
  const long n = static_cast<long>(whole);
  const long g = std::gcd(n < 0 ? -n : n, 12L);
  const long num = n / g, den = 12 / g;
  std::string text = num == 1 ? "" : num == -1 ? "-" : std::to_string(num) + "*";
  text += "pi";
  if (den != 1) text += "/" + std::to_string(den);
  return text;
}

std::string field_table_markdown(const std::vector<FieldRow>& rows) {
  std::string out = "| key | default | unit | valid | meaning |\n|---|---|---|---|---|\n";
  for (const FieldRow& r : rows)
    out += "| `" + r.key + "` | " + r.default_value + " | " + r.unit + " | " + r.rule + " | " +
           r.doc + " |\n";
  return out;
}

}  // namespace wayguide::config
