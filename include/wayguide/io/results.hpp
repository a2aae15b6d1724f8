#pragma once
/// @file
/// What a run writes: DIR/<guidance>/timeseries.csv and metrics.json, DIR/summary.md and
/// DIR/summary.csv, DIR/figures/ (by tools/plot_run.py). Numbers are written in the shortest form
/// that reads back to the same double, so files are identical bit for bit across runs.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wayguide/sim/simulator.hpp"

namespace wayguide::io {

/// Collects the time series of one run in memory and renders it as CSV.
class TimeseriesRecorder final : public StepObserver {
 public:
  void on_step(const StepRecord& record) override;
  /// Header (with units) and one row per step. When the flight had a measurement model, the
  /// columns of measured_timeseries_columns() follow: what the guidance saw.
  std::string csv() const;
  std::size_t rows() const { return rows_.size(); }

 private:
  std::vector<StepRecord> rows_;
};

/// The column names of timeseries.csv, with units in brackets.
const std::vector<std::string>& timeseries_columns();

/// The columns added after timeseries_columns() when the flight had a measurement model
/// (scenario key `measurement`): the position, velocity, heading and heading rate the guidance
/// saw, noise and delay included.
const std::vector<std::string>& measured_timeseries_columns();

/// Shortest round-trip text of a double; non-finite values become "" (CSV) by the callers.
std::string format_number(double value);

/// metrics.json of one run. `reproducible` leaves out wall-clock fields (they are null) so that
/// two runs can be compared byte for byte.
nlohmann::json metrics_json(const std::string& scenario, const std::string& guidance,
                            std::uint64_t seed, const RunResult& result, bool reproducible);

/// One row per guidance law.
struct SummaryRow {
  std::string guidance;
  RunResult result;
};
std::string summary_markdown(const std::string& scenario, const std::vector<SummaryRow>& rows);
std::string summary_csv(const std::vector<SummaryRow>& rows);

}  // namespace wayguide::io
