#pragma once
/// @file
/// Readers from flight logs into a FlightRecord: any delimited text log through a ColumnMapping
/// (with presets for wayguide's own timeseries.csv, the ACSL X8-copter log and the NanoBench
/// Crazyflie log), and PX4 ULog files (ulog.hpp).
///
/// What readers do with bad input: non-finite rows are dropped with a warning that counts them;
/// non-monotonic time is an error naming the row (a repeated time stamp is dropped with a
/// warning); a missing column is an error naming the column and listing the header; a gap
/// (a step > 5× the median step) is a warning with its time, and resampling interpolates it.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "wayguide/estimators/flight_record.hpp"

namespace wayguide::estimators {

/// Which column holds what. Empty names mean "not in the log": a missing velocity or heading
/// rate is derived by differentiation, a missing heading or heading setpoint is taken as zero
/// (the heading channel is then not identifiable and is reported so), setpoint velocity and
/// acceleration are optional.
// The implicit copy of the string arrays makes clang-tidy see a compiler-made `__i0`:
// NOLINTNEXTLINE(bugprone-reserved-identifier)
struct ColumnMapping {
  std::string time;                           ///< column of the time stamp
  double time_scale = 1.0;                    ///< s per unit of the time column (1e-6 for µs)
  std::string position[3];                    ///< measured x, y, z
  std::string velocity[3];                    ///< measured ẋ, ẏ, ż (optional)
  std::string heading;                        ///< measured ψ (optional)
  std::string heading_rate;                   ///< measured ψ̇ (optional)
  std::string setpoint[3];                    ///< commanded x, y, z
  std::string setpoint_heading;               ///< commanded ψ (optional)
  std::string setpoint_velocity[3];           ///< optional
  std::string setpoint_heading_rate;          ///< optional
  std::string setpoint_acceleration[3];       ///< optional
  std::string setpoint_heading_acceleration;  ///< optional
  double length_scale = 1.0;                  ///< m per unit of length columns (0.001 for mm)
  bool angles_in_degrees = false;             ///< heading (and its rates) in deg, deg/s, deg/s²
  bool z_down = false;                        ///< the log's z points down (NED): z is negated
  bool heading_clockwise = false;  ///< the heading grows clockwise seen from above: negated
  char delimiter = ',';
  /// Each line starts with this many bracketed fields "[...]" before the values (ACSL logger).
  int bracket_prefix_fields = 0;
  /// Column names are compared after dropping a trailing unit in brackets ("r_x[m]" = "r_x").
  bool ignore_units_in_names = false;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The presets' names besides kDefaultLogFormat (log_formats.hpp), spelled here once: the
/// formats that read with a preset register under the same name.
inline constexpr const char* kWayguideMeasuredPreset = "wayguide_measured";
inline constexpr const char* kAcslPreset = "acsl";
inline constexpr const char* kNanobenchPreset = "nanobench";

/// Presets: "wayguide" (timeseries.csv of `wayguide run`: the true state), "wayguide_measured"
/// (the same file of a flight with a measurement model: its measured_* columns, what the guidance
/// saw), "acsl" (ACSL flight stack log), "nanobench" (NanoBench pid_aligned.csv). Throws
/// std::invalid_argument for another name.
ColumnMapping mapping_preset(const std::string& name);

/// Whether a log's header has wayguide's measured columns (measured_r_x, ...).
bool log_has_measured_columns(const std::string& file);

/// The preset for a log of `format`: for "wayguide", "wayguide_measured" when the log has the
/// measured columns (a real log holds measurements, not the truth), else the format's preset.
ColumnMapping preset_for_log(const std::string& format, const std::string& file);

/// Reads a mapping from YAML text (keys as the struct's fields; `preset: NAME` starts from a
/// preset; lists for the 3-vectors: `position: [px, py, pz]`). Errors name `file` and the key.
ColumnMapping parse_column_mapping(const std::string& yaml_text, const std::string& file,
                                   const ColumnMapping& base = {});

/// Applies "key=value" overrides from the command line (same keys as the YAML, vectors as
/// `position=px:py:pz`). Throws std::invalid_argument naming the key.
void apply_mapping_override(ColumnMapping& mapping, const std::string& assignment);

/// The largest log file read unless the caller allows more (`wayguide identify --max-log-mb`):
/// 256 MiB, refused before a byte is read. Reading a delimited log holds its text once and 21
/// numbers per data row, twice (while reading, then in the record).
constexpr std::uintmax_t kDefaultMaxLogBytes = 256ull * 1024 * 1024;

/// Reads a delimited log. Throws LogError (file, row, column, reason), and for a file larger
/// than `max_bytes` before reading it.
FlightRecord read_delimited_log(const std::string& file, const ColumnMapping& mapping,
                                std::uintmax_t max_bytes = kDefaultMaxLogBytes);
/// Same, from text already in memory (`name` is used in messages).
FlightRecord parse_delimited_log(const std::string& text, const std::string& name,
                                 const ColumnMapping& mapping);

/// Reads a log by format name: wayguide, csv (needs `mapping`), acsl, nanobench, ulog. Without
/// a mapping, a wayguide log is read with preset_for_log() (its measured columns when it has them).
/// A file larger than `max_bytes` is a LogError before it is read, whatever its format.
FlightRecord read_flight_log(const std::string& file, const std::string& format,
                             const std::optional<ColumnMapping>& mapping = std::nullopt,
                             std::uintmax_t max_bytes = kDefaultMaxLogBytes);

}  // namespace wayguide::estimators
