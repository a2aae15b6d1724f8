#pragma once
/// @file
/// What a run writes: DIR/<guidance>/timeseries.csv and metrics.json, DIR/summary.md and
/// DIR/summary.csv, DIR/figures/ (by tools/plot_run.py). Numbers are written in the shortest form
/// that reads back to the same double, so files are identical bit for bit across runs.
///
/// Column names follow one scheme (docs/files.md): snake_case, a metric's column is its
/// metrics.json key (a list's entries get `_x`, `_y`, `_z`, `_psi` or `_1`, `_2`, `_3`), and no
/// unit in a CSV header: the units of NAME.csv are in NAME.units.json beside it, so that
/// pandas.read_csv and numpy.genfromtxt(names=True) read every file as it is.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wayguide/app/signal_columns.hpp"
#include "wayguide/sim/simulator.hpp"

namespace wayguide::config {
class StreamedFile;
}  // namespace wayguide::config

namespace wayguide::app {

/// The columns of one flight's timeseries.csv, fixed by its first step: timeseries_columns()
/// (the law's sliding variables, κ and α among them, by name), then measured_timeseries_columns()
/// when the flight had a measurement model, then the law's other declared signals.
class TimeseriesLayout {
 public:
  TimeseriesLayout() = default;  ///< no measurement, no law signals
  explicit TimeseriesLayout(const StepRecord& first);
  std::vector<std::string> columns() const;
  std::string header() const;  ///< newline included
  std::string units_json() const;
  /// Appends the row of `record`, newline included.
  void append_row(std::string& out, const StepRecord& record) const;

 private:
  bool measured_ = false;
  SignalColumns signals_;
};

/// Collects the time series of one run in memory, as CSV text (about 1 kB a step), for callers
/// that want it whole (the Python bindings, tests). `wayguide run` streams it to disk instead
/// (TimeseriesFileWriter), in memory bounded whatever the duration.
class TimeseriesRecorder final : public StepObserver {
 public:
  void on_step(const StepRecord& record) override;
  /// Header and one row per step (the columns of TimeseriesLayout).
  std::string csv() const;
  /// The column names of csv(), and its units sidecar (units_json of them).
  std::vector<std::string> columns() const;
  std::string units_json() const;
  std::size_t rows() const { return rows_; }

 private:
  std::string body_;
  std::size_t rows_ = 0;
  TimeseriesLayout layout_;
};

/// Streams the time series of one run to `path` as it is flown, the same CSV as
/// TimeseriesRecorder: every `log_every`-th step (0, N, 2N, ...) and the last one, so memory does
/// not grow with the flight. The file appears whole at finish() (written to a temporary beside
/// it until then); without finish() nothing is left behind.
class TimeseriesFileWriter final : public StepObserver {
 public:
  /// Throws std::invalid_argument for log_every = 0 and std::runtime_error when the file cannot
  /// be created.
  TimeseriesFileWriter(const std::filesystem::path& path, std::size_t log_every = 1);
  ~TimeseriesFileWriter() override;
  void on_step(const StepRecord& record) override;
  /// Writes the last step (when decimation skipped it) and puts the file in place.
  void finish();
  std::size_t rows() const { return rows_; }
  /// The column names of the file, and its units sidecar (units_json of them).
  std::vector<std::string> columns() const;
  std::string units_json() const;

 private:
  void write_row(const StepRecord& record);
  std::unique_ptr<config::StreamedFile> file_;
  std::size_t log_every_;
  std::size_t step_ = 0;
  std::size_t rows_ = 0;
  TimeseriesLayout layout_;
  std::optional<StepRecord> skipped_;  ///< the latest step not written
  std::string line_;
};

/// The unit of a column name of any CSV that io writes ("" for text, "1" for counts, flags and
/// indices). Throws std::logic_error for a name that has none: every column is documented.
const std::string& column_unit(const std::string& name);
/// NAME.units.json for a CSV with these columns: {"column": "unit", ...} in column order.
std::string units_json(const std::vector<std::string>& columns);
/// The sidecar of a CSV file: DIR/NAME.csv → DIR/NAME.units.json.
std::filesystem::path units_path(const std::filesystem::path& csv);
/// The header line (with its newline) of a CSV with these columns.
std::string csv_header(const std::vector<std::string>& columns);

/// The fixed column names of timeseries.csv (units: column_unit()).
const std::vector<std::string>& timeseries_columns();

/// Those of timeseries_columns() that hold a law's declared signals, by name: s1_x, s1_y, s2,
/// s3 (the sliding variables), kappa1..3 (from index kFirstGainColumn) and alpha_xy, alpha_z,
/// alpha_psi (from kFirstAlphaColumn).
const std::vector<std::string>& timeseries_signal_columns();
inline constexpr std::size_t kFirstGainColumn = 4;
inline constexpr std::size_t kFirstAlphaColumn = 7;

/// The columns of timeseries.csv, measured ones included, that no law signal may take: every
/// name of timeseries_columns() and measured_timeseries_columns() but the signal columns.
const std::vector<std::string>& timeseries_fixed_columns();

/// The columns added after timeseries_columns() when the flight had a measurement model
/// (scenario key `measurement`): the position, velocity, heading and heading rate the guidance
/// saw, noise and delay included.
const std::vector<std::string>& measured_timeseries_columns();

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
/// The columns of summary.csv, in order.
const std::vector<std::string>& summary_columns();
/// The waypoints a scenario flies, as waypoints.csv (x, y, z, psi).
const std::vector<std::string>& waypoint_columns();

}  // namespace wayguide::app
