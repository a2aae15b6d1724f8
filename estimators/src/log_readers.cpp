#include "wayguide/estimators/log_readers.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "delimited_text.hpp"
#include "wayguide/estimators/log_formats.hpp"
#include "wayguide/estimators/ulog.hpp"

namespace wayguide::estimators {
namespace {

using detail::kAxis;
using detail::parse_field;
using detail::trim;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string drop_unit(const std::string& name) {
  const auto open = name.rfind('[');
  if (open == std::string::npos || name.back() != ']') return name;
  return trim(name.substr(0, open));
}

std::string strip_brackets(const std::string& line, int fields, std::size_t row,
                           const std::string& name) {
  std::size_t pos = 0;
  for (int i = 0; i < fields; ++i) {
    const auto open = line.find('[', pos);
    const auto close = line.find(']', open == std::string::npos ? pos : open);
    if (open == std::string::npos || close == std::string::npos) {
      throw LogError(name + ": line " + std::to_string(row) + ": expected " +
                     std::to_string(fields) + " bracketed logger fields before the values");
    }
    pos = close + 1;
  }
  return line.substr(pos);
}

// One line into its fields, quoted as RFC 4180 quotes them: a field in double quotes may hold
// the delimiter, and "" inside it is one quote. An unquoted field is trimmed; blanks around a
// quoted one are dropped. (A line break inside quotes is not supported: logs have none.)
std::vector<std::string> split(const std::string& s, char delimiter) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::string field;
  bool in_quotes = false;
  bool quoted = false;  // this field was quoted: what follows its closing quote is blank
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_quotes) {
      if (c != '"') {
        field += c;
      } else if (i + 1 < s.size() && s[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        in_quotes = false;
      }
    } else if (c == delimiter) {
      out.push_back(quoted ? field : trim(field));
      field.clear();
      quoted = false;
    } else if (c == '"' && !quoted && trim(field).empty()) {
      field.clear();
      in_quotes = quoted = true;
    } else if (!quoted) {
      field += c;
    }
  }
  out.push_back(quoted ? field : trim(field));
  return out;
}

/// Resolves a mapped name ("a|b|c": the first alternative the header has) to a column index.
class Header {
 public:
  Header(std::vector<std::string> names, bool ignore_units, std::string file)
      : names_(std::move(names)), ignore_units_(ignore_units), file_(std::move(file)) {
    for (auto& n : names_) n = ignore_units_ ? drop_unit(n) : n;
  }

  /// -1 when `mapped` is empty; throws LogError when required and absent.
  int find(const std::string& mapped, const std::string& what, bool required) const {
    if (mapped.empty()) {
      if (required) throw LogError(file_ + ": no column is mapped to " + what);
      return -1;
    }
    std::istringstream alternatives(mapped);
    std::string alt;
    while (std::getline(alternatives, alt, '|')) {
      const std::string key = ignore_units_ ? drop_unit(trim(alt)) : trim(alt);
      const auto it = std::find(names_.begin(), names_.end(), key);
      if (it != names_.end()) return static_cast<int>(it - names_.begin());
    }
    if (!required) return -1;
    std::string listing;
    for (std::size_t i = 0; i < names_.size() && i < 12; ++i) {
      listing += (i ? ", " : "") + names_[i];
    }
    if (names_.size() > 12) listing += ", ...";
    throw LogError(file_ + ": missing column '" + mapped + "' (" + what +
                   "); the header has: " + listing);
  }

 private:
  std::vector<std::string> names_;
  bool ignore_units_;
  std::string file_;
};

// The size of a log file, checked against the limit before a byte of it is read.
std::uintmax_t log_file_size(const std::string& file, std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) throw LogError(file + ": cannot open the log (" + ec.message() + ")");
  if (size > max_bytes) {
    throw LogTooLargeError(file + ": " + std::to_string(size) + " bytes, more than the limit of " +
                           std::to_string(max_bytes) + " bytes for a log");
  }
  return size;
}

}  // namespace

FlightRecord parse_delimited_log(const std::string& text, const std::string& name,
                                 const ColumnMapping& mapping) {
  mapping.validate();
  // Lines are taken from `text` itself, one at a time, not from a stream holding a copy of it.
  std::size_t next = 0;
  const auto getline = [&text, &next](std::string& line) {
    if (next >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', next), text.size());
    line.assign(text, next, end - next);
    next = end + 1;
    return true;
  };
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first column's name.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) next = 3;
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header_names;
  while (getline(line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    header_names = split(strip_brackets(line, mapping.bracket_prefix_fields, line_no, name),
                         mapping.delimiter);
    break;
  }
  if (header_names.empty()) throw LogError(name + ": empty log (no header line)");
  const Header header(header_names, mapping.ignore_units_in_names, name);

  // Column indices of every quantity; -1 = not in the log.
  struct Quantity {
    int column[4] = {-1, -1, -1, -1};
  };
  const int time_col = header.find(mapping.time, "time", true);
  Quantity pos, vel, sp, spv, spa;
  for (int i = 0; i < 3; ++i) {
    const std::string a = kAxis[i];
    pos.column[i] = header.find(mapping.position[i], "position " + a, true);
    vel.column[i] = header.find(mapping.velocity[i], "velocity " + a, !mapping.velocity[i].empty());
    sp.column[i] = header.find(mapping.setpoint[i], "setpoint " + a, true);
    spv.column[i] = header.find(mapping.setpoint_velocity[i], "setpoint velocity " + a,
                                !mapping.setpoint_velocity[i].empty());
    spa.column[i] = header.find(mapping.setpoint_acceleration[i], "setpoint acceleration " + a,
                                !mapping.setpoint_acceleration[i].empty());
  }
  pos.column[3] = header.find(mapping.heading, "heading", !mapping.heading.empty());
  vel.column[3] = header.find(mapping.heading_rate, "heading rate", !mapping.heading_rate.empty());
  sp.column[3] =
      header.find(mapping.setpoint_heading, "setpoint heading", !mapping.setpoint_heading.empty());
  spv.column[3] = header.find(mapping.setpoint_heading_rate, "setpoint heading rate",
                              !mapping.setpoint_heading_rate.empty());
  spa.column[3] =
      header.find(mapping.setpoint_heading_acceleration, "setpoint heading acceleration",
                  !mapping.setpoint_heading_acceleration.empty());

  std::vector<std::array<double, 21>> rows;
  std::size_t dropped_nan = 0, dropped_repeat = 0;
  double first_nan_time = kNaN;
  while (getline(line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto fields = split(strip_brackets(line, mapping.bracket_prefix_fields, line_no, name),
                              mapping.delimiter);
    auto get = [&](int col) {
      if (col < 0) return 0.0;
      if (static_cast<std::size_t>(col) >= fields.size()) return kNaN;
      return parse_field(fields[col]);
    };
    std::array<double, 21> row{};
    row[0] = get(time_col) * mapping.time_scale;
    const Quantity* qs[5] = {&pos, &vel, &sp, &spv, &spa};
    bool finite = std::isfinite(row[0]);
    for (int q = 0; q < 5; ++q) {
      for (int c = 0; c < 4; ++c) {
        row[1 + q * 4 + c] = get(qs[q]->column[c]);
        finite = finite && std::isfinite(row[1 + q * 4 + c]);
      }
    }
    if (!finite) {
      if (dropped_nan == 0) first_nan_time = row[0];
      ++dropped_nan;
      continue;
    }
    if (!rows.empty()) {
      const double previous = rows.back()[0];
      if (row[0] < previous) {
        throw LogError(name + ": line " + std::to_string(line_no) + ": time goes backwards, from " +
                       std::to_string(previous) + " s to " + std::to_string(row[0]) +
                       " s (logs must have increasing time)");
      }
      if (row[0] == previous) {
        ++dropped_repeat;
        continue;
      }
    }
    rows.push_back(row);
  }

  FlightRecord rec;
  rec.source = name;
  if (dropped_nan > 0) {
    rec.warnings.push_back(std::to_string(dropped_nan) +
                           " rows dropped for a missing or non-numeric value (first at t = " +
                           std::to_string(first_nan_time) + " s)");
  }
  if (dropped_repeat > 0) {
    rec.warnings.push_back(std::to_string(dropped_repeat) +
                           " rows dropped for a repeated time stamp");
  }
  if (rows.size() < 10) {
    throw LogError(name + ": only " + std::to_string(rows.size()) +
                   " valid rows; at least 10 are needed to read a flight");
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.resize(n);
  const double ang = mapping.angles_in_degrees ? M_PI / 180.0 : 1.0;
  const double hs = mapping.heading_clockwise ? -1.0 : 1.0;
  const double zs = mapping.z_down ? -1.0 : 1.0;
  const Eigen::Vector4d scale(mapping.length_scale, mapping.length_scale, zs * mapping.length_scale,
                              hs * ang);
  ChannelMatrix* dst[5] = {&rec.position, &rec.velocity, &rec.setpoint, &rec.setpoint_velocity,
                           &rec.setpoint_acceleration};
  for (Eigen::Index k = 0; k < n; ++k) {
    rec.t(k) = rows[k][0];
    for (int q = 0; q < 5; ++q) {
      for (int c = 0; c < 4; ++c) (*dst[q])(k, c) = rows[k][1 + q * 4 + c] * scale(c);
    }
  }
  rec.has_setpoint_velocity = spv.column[0] >= 0;
  rec.has_setpoint_acceleration = spa.column[0] >= 0;
  // The heading: continuous, and the setpoint brought to within π of it so that ψ − ψ̄ is the
  // wrapped tracking error.
  unwrap_angle(rec.position.col(3));
  for (Eigen::Index k = 0; k < n; ++k) {
    const double e = rec.setpoint(k, 3) - rec.position(k, 3);
    rec.setpoint(k, 3) = rec.position(k, 3) + std::remainder(e, 2.0 * M_PI);
  }
  if (pos.column[3] < 0) rec.warnings.emplace_back("no heading column: heading taken as 0");
  for (int c = 0; c < 4; ++c) {
    if (vel.column[c] < 0) {
      rec.velocity.col(c) = differentiate(rec.t, rec.position.col(c));
      rec.warnings.push_back(std::string("channel ") + (c < 3 ? kAxis[c] : "heading") +
                             ": rate not logged, derived by central differences");
    }
  }
  // Gaps: steps far above the median.
  std::vector<double> steps(static_cast<std::size_t>(n - 1));
  for (Eigen::Index k = 1; k < n; ++k) steps[k - 1] = rec.t(k) - rec.t(k - 1);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::size_t gaps = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] > 5.0 * median) {
      if (gaps == 0) {
        rec.warnings.push_back("gap of " + std::to_string(steps[k]) +
                               " s at t = " + std::to_string(rec.t(static_cast<Eigen::Index>(k))) +
                               " s (median step " + std::to_string(median) +
                               " s); resampling interpolates across gaps");
      }
      ++gaps;
    }
  }
  if (gaps > 1) rec.warnings.push_back(std::to_string(gaps) + " gaps in all");
  return rec;
}

FlightRecord read_delimited_log(const std::string& file, const ColumnMapping& mapping,
                                std::uintmax_t max_bytes) {
  const std::uintmax_t size = log_file_size(file, max_bytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LogError(file + ": cannot open the log");
  // Read once into a string of the file's size: no stream buffer copies beside it.
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_delimited_log(text, file, mapping);
}

bool log_has_measured_columns(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header;
  if (!in || !std::getline(in, header)) return false;
  return header.find("measured_r_x") != std::string::npos ||
         header.find("meas_r_x") != std::string::npos;
}

ColumnMapping preset_for_log(const std::string& format, const std::string& file) {
  if (format == kDefaultLogFormat && log_has_measured_columns(file))
    return mapping_preset(kWayguideMeasuredPreset);
  return mapping_preset(format);
}

FlightRecord read_flight_log(const std::string& file, const std::string& format,
                             const std::optional<ColumnMapping>& mapping,
                             std::uintmax_t max_bytes) {
  return log_formats().read(file, format, mapping, max_bytes);
}

namespace {

// A delimited log read through its format's preset (preset_for_log), or the user's mapping;
// `measured`: the preset has a variant for the measured columns, which it says it read.
LogFormat preset_format(const std::string& name, const std::string& description, bool measured) {
  LogFormat f{name, description, {}, {}, {}};
  f.base_mapping = [name](const std::string& file) { return preset_for_log(name, file); };
  f.read = [name, measured](const std::string& file, const std::optional<ColumnMapping>& mapping,
                            std::uintmax_t max_bytes) {
    FlightRecord rec =
        read_delimited_log(file, mapping ? *mapping : preset_for_log(name, file), max_bytes);
    if (!mapping && measured && log_has_measured_columns(file))
      rec.warnings.emplace_back(
          "fitted on the measured signals (meas_* columns: what the guidance saw), not the "
          "true state");
    return rec;
  };
  return f;
}

FlightRecord read_csv(const std::string& file, const std::optional<ColumnMapping>& mapping,
                      std::uintmax_t max_bytes) {
  if (!mapping)
    throw std::invalid_argument(
        "the csv format needs a column mapping (a mapping file or key=value overrides)");
  return read_delimited_log(file, *mapping, max_bytes);
}

FlightRecord read_ulog_log(const std::string& file, const std::optional<ColumnMapping>& /*mapping*/,
                           std::uintmax_t max_bytes) {
  (void)log_file_size(file, max_bytes);
  return flight_record_from_ulog(read_ulog(file), file);
}

}  // namespace
}  // namespace wayguide::estimators

// ---- the formats, one registration line each -------------------------------------------------

namespace west = wayguide::estimators;

WAYGUIDE_LOG_FORMAT(wayguide, west::preset_format(west::kDefaultLogFormat,
                                                  "timeseries.csv of `wayguide run`", true));
WAYGUIDE_LOG_FORMAT(
    csv, {"csv", "any delimited text log, with a column mapping", {}, west::read_csv, {}});
WAYGUIDE_LOG_FORMAT(acsl, west::preset_format(west::kAcslPreset, "ACSL flight stack log", false));
WAYGUIDE_LOG_FORMAT(nanobench, west::preset_format(west::kNanobenchPreset,
                                                   "NanoBench pid_aligned.csv", false));
WAYGUIDE_LOG_FORMAT(ulog, {"ulog", "PX4 ULog", {".ulg"}, west::read_ulog_log, {}});
