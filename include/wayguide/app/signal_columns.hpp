#pragma once
/// @file
/// Where a guidance law's declared signals (Guidance::signals()) go in a CSV file. A file has
/// fixed columns for the signals its documentation names (timeseries.csv: the sliding variables,
/// κ and α, docs/files.md), filled by name and empty where the law does not log them, so that
/// every law's file reads the same; a signal beyond those gets a column of its own after the
/// file's fixed ones, with the unit its law declares.

#include <cstddef>
#include <string>
#include <vector>

#include "wayguide/guidance/guidance.hpp"

namespace wayguide::app {

class SignalColumns {
 public:
  /// No law signals: every known column is empty, no extra ones.
  SignalColumns() = default;
  /// `known`: the file's fixed signal columns; `taken`: every other column name of the file.
  /// Throws std::logic_error for a law signal named twice, one named like a column of `taken`,
  /// or one named like a known column in another unit than column_unit() gives it.
  SignalColumns(const std::vector<SignalInfo>& signals, const std::vector<std::string>& known,
                const std::vector<std::string>& taken);

  /// The value of known column `j` (NaN when the law does not log it).
  double known(const SignalValues& values, std::size_t j) const;
  /// The law's signals beyond the known columns: their names, units and values, in the law's
  /// order.
  const std::vector<std::string>& extra_names() const { return extra_names_; }
  const std::vector<std::string>& extra_units() const { return extra_units_; }
  double extra(const SignalValues& values, std::size_t j) const;
  /// The units sidecar of a file with these `columns`, which end with extra_names(): the units of
  /// column_unit() for the others, the declared ones for the law's own.
  std::string units_json(const std::vector<std::string>& columns) const;

 private:
  std::vector<int> known_index_;  ///< per known column, the law's signal index or -1
  std::vector<std::size_t> extra_index_;
  std::vector<std::string> extra_names_;
  std::vector<std::string> extra_units_;
};

/// Checks a law's declaration against the files it is logged in (the checks SignalColumns makes,
/// for timeseries.csv and the campaign trajectories): throws std::logic_error naming the law and
/// the signal. Every signal needs a name, a unit and a doc line; an adaptive gain a cap > 0.
void check_signals(const std::string& law, const std::vector<SignalInfo>& signals);

}  // namespace wayguide::app
