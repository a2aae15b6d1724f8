#include "wayguide/app/signal_columns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "wayguide/app/results.hpp"

namespace wayguide::app {

SignalColumns::SignalColumns(const std::vector<SignalInfo>& signals,
                             const std::vector<std::string>& known,
                             const std::vector<std::string>& taken)
    : known_index_(known.size(), -1) {
  const auto has = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const SignalInfo& s = signals[i];
    for (std::size_t j = 0; j < i; ++j)
      if (signals[j].name == s.name)
        throw std::logic_error("signal '" + s.name + "' is declared twice");
    if (has(taken, s.name))
      throw std::logic_error("signal '" + s.name + "' has the name of a fixed column");
    const auto k = std::find(known.begin(), known.end(), s.name);
    if (k == known.end()) {
      extra_index_.push_back(i);
      extra_names_.push_back(s.name);
      extra_units_.push_back(s.unit);
      continue;
    }
    if (s.unit != column_unit(s.name))
      throw std::logic_error("signal '" + s.name + "' is in '" + s.unit + "', but the column '" +
                             s.name + "' of the result files is in '" + column_unit(s.name) +
                             "' (docs/files.md)");
    known_index_[static_cast<std::size_t>(k - known.begin())] = static_cast<int>(i);
  }
}

double SignalColumns::known(const SignalValues& values, std::size_t j) const {
  const int i = j < known_index_.size() ? known_index_[j] : -1;
  if (i < 0 || static_cast<std::size_t>(i) >= values.size)
    return std::numeric_limits<double>::quiet_NaN();
  return values.value[static_cast<std::size_t>(i)];
}

double SignalColumns::extra(const SignalValues& values, std::size_t j) const {
  const std::size_t i = extra_index_.at(j);
  return i < values.size ? values.value[i] : std::numeric_limits<double>::quiet_NaN();
}

std::string SignalColumns::units_json(const std::vector<std::string>& columns) const {
  if (columns.size() < extra_names_.size())
    throw std::logic_error("a file's columns lack the law's own signals");
  const std::size_t fixed = columns.size() - extra_names_.size();
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < columns.size(); ++i)
    j[columns[i]] = i < fixed ? column_unit(columns[i]) : extra_units_[i - fixed];
  return j.dump(2) + "\n";
}

void check_signals(const std::string& law, const std::vector<SignalInfo>& signals) {
  try {
    for (const SignalInfo& s : signals) {
      if (s.name.empty() || s.unit.empty() || s.doc.empty())
        throw std::logic_error("signal '" + s.name + "' needs a name, a unit and a doc line");
      if (!s.gain_family.empty() && !(s.cap > 0.0))
        throw std::logic_error("adaptive gain '" + s.name + "' needs a cap > 0");
    }
    if (signals.size() > SignalValues::kCapacity)
      throw std::logic_error("more than " + std::to_string(SignalValues::kCapacity) + " signals");
    (void)SignalColumns(signals, timeseries_signal_columns(), timeseries_fixed_columns());
  } catch (const std::logic_error& e) {
    throw std::logic_error("guidance law '" + law + "': " + e.what());
  }
}

}  // namespace wayguide::app
