#pragma once
/// @file
/// One flight as the identification sees it, whatever log it came from: time, the measured
/// position and heading with their rates, and the setpoint (position and heading command) with
/// its velocity and acceleration where the log has them. Channels are ordered (x, y, z, heading)
/// as everywhere in wayguide (reduced_model.hpp); frames are z-up after reading (readers convert
/// z-down logs) and headings are unwrapped (continuous), in rad.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace wayguide::estimators {

/// A log that cannot be read or identified from: the message names the file, the row or column
/// and why.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A log file larger than the reader's limit (its `max_bytes`), refused before it is read.
class LogTooLargeError : public LogError {
 public:
  using LogError::LogError;
};

using ChannelMatrix = Eigen::Matrix<double, Eigen::Dynamic, 4>;

struct FlightRecord {
  std::string source;      ///< file (and preset) it was read from, for messages
  Eigen::VectorXd t;       ///< s, strictly increasing
  ChannelMatrix position;  ///< (x, y, z, ψ): m, m, m, rad
  ChannelMatrix velocity;  ///< (ẋ, ẏ, ż, ψ̇): m/s, rad/s
  ChannelMatrix setpoint;  ///< (r̄, ψ̄): the command of the closed loop, m and rad
  bool has_setpoint_velocity = false;
  ChannelMatrix setpoint_velocity;  ///< d/dt of the setpoint, when logged (else zero)
  bool has_setpoint_acceleration = false;
  ChannelMatrix setpoint_acceleration;  ///< d²/dt² of the setpoint, when logged (else zero)
  std::vector<std::string> warnings;    ///< what readers and preprocessing dropped or derived

  Eigen::Index size() const { return t.size(); }
  double duration() const { return t.size() > 1 ? t(t.size() - 1) - t(0) : 0.0; }
  /// Allocates every matrix for `n` rows (zeros).
  void resize(Eigen::Index n);
  /// The rows [begin, end) as a new record (warnings kept).
  FlightRecord slice(Eigen::Index begin, Eigen::Index end) const;
};

/// Unwraps an angle series in place (no jump larger than π between samples).
void unwrap_angle(Eigen::Ref<Eigen::VectorXd> angle);

/// Central-difference derivative of `y` sampled at `t` (one-sided at the ends).
Eigen::VectorXd differentiate(const Eigen::VectorXd& t, const Eigen::VectorXd& y);

}  // namespace wayguide::estimators
