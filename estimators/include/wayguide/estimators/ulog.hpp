#pragma once
/// @file
/// A reader of PX4's ULog file format (the documented binary format: a 16-byte header, a flag-bits
/// message, definitions — formats 'F', info 'I'/'M', parameters 'P'/'Q' — and data — subscriptions
/// 'A'/'R', data 'D', logged strings 'L'/'C', sync 'S', dropouts 'O'). No packaged library exists
/// for C++, so this is written from the format's documentation. Nested types are addressed by
/// dotted field names ("current.x", "accel[1]"), as PX4's tools name them.
///
/// Safe by construction against a hostile file: every size and offset is computed in 64-bit
/// arithmetic and bounded by the largest message a ULog can hold (65535 bytes) before it is used,
/// so nothing is allocated that the file's size does not bound (the reader keeps the file's bytes
/// and an 8-byte index entry per data message); a type's size is computed once per format; field
/// names are never built for all fields of all topics, only looked up in the format when a
/// column is asked for. Every error is a LogError naming the file.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wayguide/estimators/flight_record.hpp"

namespace wayguide::estimators {

namespace detail {
struct UlogData;    // the file's bytes and its formats, shared by the topics
struct UlogFormat;  // one resolved format: fields, offsets, size
}  // namespace detail

/// One text message the vehicle logged ('L' or 'C' message).
struct UlogLoggedMessage {
  std::uint64_t timestamp_us = 0;
  int level = 6;  ///< syslog level 0 (emergency) .. 7 (debug)
  std::string message;
  /// "EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG".
  std::string level_name() const;
};

/// One subscription (topic name and multi-instance id) and its data messages. Samples are decoded
/// when a column is asked for, from the file's bytes.
class UlogTopic {
 public:
  std::string name;
  int multi_id = 0;

  /// Number of samples (data messages).
  std::size_t size() const { return messages_.size(); }
  bool empty() const { return messages_.empty(); }
  /// Whether `field` ("x", "current.x", "accel[1]") names a numeric field of the topic's format.
  bool has_field(const std::string& field) const;
  /// The column of `field`, one value a sample; throws LogError naming the file and the topic
  /// when absent.
  std::vector<double> column(const std::string& field) const;
  /// Every numeric field's flattened name, "timestamp" first, built on each call; throws LogError
  /// when the names would take more than 16 MiB (a hostile format: 65535 fields of long names).
  std::vector<std::string> field_names() const;

 private:
  friend class UlogParser;
  std::shared_ptr<const detail::UlogData> data_;
  const detail::UlogFormat* format_ = nullptr;
  std::vector<std::size_t> messages_;  ///< byte offset of each data message's payload
};

struct UlogFile {
  std::string file;  ///< the name given to the reader, for messages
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

/// Reads a ULog file. Throws LogError naming the file for a bad magic, an unknown message type,
/// a malformed format (an array length that is not 1..65535, a type that is unknown, nests itself
/// or nests deeper than 32, a format larger than 65535 bytes), a data message shorter than its
/// format's fields or of an unsubscribed id; a truncated last message is a warning.
UlogFile read_ulog(const std::string& file);
UlogFile parse_ulog(std::string bytes, const std::string& name);

/// The flight record from `vehicle_local_position` (x, y, z, vx, vy, vz, heading or yaw; NED,
/// converted to z-up) and the position setpoint topic (`vehicle_local_position_setpoint`,
/// `trajectory_setpoint` or `position_setpoint_triplet` current.*, the first present), held
/// between its samples. Timestamps are checked: a sample stamped far (more than
/// ulog_max_gap_s) ahead of both neighbours is dropped, and a sample not later than the one
/// before is dropped, each with a warning naming the time; a gap of more than ulog_max_gap_s
/// between position samples, or more than half the samples going back in time, is a LogError
/// naming the times. Throws LogError naming the file and the missing topic or field.
FlightRecord flight_record_from_ulog(const UlogFile& ulog, const std::string& name);

/// The largest gap between two position samples that flight_record_from_ulog accepts, s.
inline constexpr double ulog_max_gap_s = 60.0;

}  // namespace wayguide::estimators
