#pragma once
/// @file
/// Flight-log formats by name: what `wayguide identify --format` offers, how a format is guessed
/// from a file name, and how each is read. Each format registers itself with one
/// WAYGUIDE_LOG_FORMAT line in its reader's source file (log_readers.cpp, ulog.cpp); CMake lists
/// the lines (cmake/plugins.cmake), so nothing else names a format.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wayguide/estimators/flight_record.hpp"
#include "wayguide/estimators/log_readers.hpp"

namespace wayguide::estimators {

struct LogFormat {
  std::string name;         ///< as --format gives it
  std::string description;  ///< one line for --help
  /// File-name endings (".ulg") from which the format is guessed; empty: never guessed.
  std::vector<std::string> extensions;
  /// Reads `file`, with `mapping` when the user gave one; throws LogError or
  /// std::invalid_argument (a mapping it needs is missing).
  std::function<FlightRecord(const std::string& file, const std::optional<ColumnMapping>& mapping,
                             std::uintmax_t max_bytes)>
      read;
  /// The mapping the user's --mapping and --map start from; null: an empty mapping.
  std::function<ColumnMapping(const std::string& file)> base_mapping;
};

class LogFormatRegistry {
 public:
  void add(LogFormat format);
  /// In the order they were registered.
  std::vector<std::string> names() const;
  /// "a | b | c", for help texts.
  std::string names_text() const;
  /// Null when there is no such format.
  const LogFormat* find(const std::string& name) const;
  /// The format whose extension `file` ends with, else `fallback`.
  std::string guess(const std::string& file, const std::string& fallback) const;
  /// Reads `file` as `format`; throws std::invalid_argument naming the known formats for an
  /// unknown one.
  FlightRecord read(const std::string& file, const std::string& format,
                    const std::optional<ColumnMapping>& mapping, std::uintmax_t max_bytes) const;

 private:
  std::vector<LogFormat> formats_;
};

/// Every format of the estimators (their WAYGUIDE_LOG_FORMAT lines).
LogFormatRegistry log_formats();

/// The format a log without --format is read as.
constexpr const char* kDefaultLogFormat = "wayguide";

}  // namespace wayguide::estimators

/// Registers a log format: one line in its reader's source file, outside any namespace.
#define WAYGUIDE_LOG_FORMAT(id, ...)                                                   \
  void wayguide_log_format_##id(::wayguide::estimators::LogFormatRegistry& registry);  \
  void wayguide_log_format_##id(::wayguide::estimators::LogFormatRegistry& registry) { \
    registry.add(__VA_ARGS__);                                                         \
  }                                                                                    \
  static_assert(true, "WAYGUIDE_LOG_FORMAT ends with a semicolon")
