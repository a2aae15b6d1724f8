#pragma once
/// @file
/// A reader of PX4's ULog file format (the documented binary format: a 16-byte header, a flag-bits
/// message, definitions — formats 'F', info 'I'/'M', parameters 'P'/'Q' — and data — subscriptions
/// 'A'/'R', data 'D', logged strings 'L'/'C', sync 'S', dropouts 'O'). No packaged library exists
/// for C++, so this is written from the format's documentation. Nested types are flattened into
/// dotted field names ("current.x", "accel[1]"), as PX4's tools name them.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "wayguide/estimators/flight_record.hpp"

namespace wayguide::estimators {

/// One text message the vehicle logged ('L' or 'C' message).
struct UlogLoggedMessage {
  std::uint64_t timestamp_us = 0;
  int level = 6;  ///< syslog level 0 (emergency) .. 7 (debug)
  std::string message;
  /// "EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG".
  std::string level_name() const;
};

/// The samples of one subscription (topic name and multi-instance id), as doubles per field.
struct UlogTopic {
  std::string name;
  int multi_id = 0;
  std::vector<std::string> fields;           ///< flattened names, "timestamp" first
  std::vector<std::vector<double>> samples;  ///< [sample][field]
  /// Index of `field` or -1.
  int field_index(const std::string& field) const;
  /// The column of `field`; throws LogError naming the topic when absent.
  std::vector<double> column(const std::string& field) const;
};

struct UlogFile {
  std::uint8_t version = 0;
  std::uint64_t start_timestamp_us = 0;
  std::map<std::string, std::string> info;   ///< 'I' messages, values as text
  std::map<std::string, double> parameters;  ///< 'P' messages
  std::vector<UlogTopic> topics;             ///< in subscription order
  std::vector<UlogLoggedMessage> messages;
  std::size_t dropouts = 0;           ///< 'O' messages
  std::vector<std::string> warnings;  ///< e.g. a truncated last message
  /// The topic `name` (multi id `multi_id`), or nullptr.
  const UlogTopic* topic(const std::string& name, int multi_id = 0) const;
  /// The logged messages as PX4's tools print them, one a line: "H:MM:SS LEVEL: message",
  /// the time since boot.
  std::string messages_text() const;
};

/// Reads a ULog file. Throws LogError for a bad magic, an unknown type, a field past the end of
/// its message, or a data message of an unsubscribed id; a truncated last message is a warning.
UlogFile read_ulog(const std::string& file);
UlogFile parse_ulog(const std::string& bytes, const std::string& name);

/// The flight record from `vehicle_local_position` (x, y, z, vx, vy, vz, heading or yaw; NED,
/// converted to z-up) and the position setpoint topic (`vehicle_local_position_setpoint`,
/// `trajectory_setpoint` or `position_setpoint_triplet` current.*, the first present), held
/// between its samples. Throws LogError naming the missing topic or field.
FlightRecord flight_record_from_ulog(const UlogFile& ulog, const std::string& name);

}  // namespace wayguide::estimators
