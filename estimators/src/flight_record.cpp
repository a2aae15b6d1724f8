#include "wayguide/estimators/flight_record.hpp"

#include <cmath>

namespace wayguide::estimators {

void FlightRecord::resize(Eigen::Index n) {
  t = Eigen::VectorXd::Zero(n);
  position = ChannelMatrix::Zero(n, 4);
  velocity = ChannelMatrix::Zero(n, 4);
  setpoint = ChannelMatrix::Zero(n, 4);
  setpoint_velocity = ChannelMatrix::Zero(n, 4);
  setpoint_acceleration = ChannelMatrix::Zero(n, 4);
}

FlightRecord FlightRecord::slice(Eigen::Index begin, Eigen::Index end) const {
  FlightRecord out;
  out.source = source;
  out.warnings = warnings;
  out.has_setpoint_velocity = has_setpoint_velocity;
  out.has_setpoint_acceleration = has_setpoint_acceleration;
  const Eigen::Index n = end - begin;
  out.t = t.segment(begin, n);
  out.position = position.middleRows(begin, n);
  out.velocity = velocity.middleRows(begin, n);
  out.setpoint = setpoint.middleRows(begin, n);
  out.setpoint_velocity = setpoint_velocity.middleRows(begin, n);
  out.setpoint_acceleration = setpoint_acceleration.middleRows(begin, n);
  return out;
}

void unwrap_angle(Eigen::Ref<Eigen::VectorXd> angle) {
  double offset = 0.0;
  for (Eigen::Index i = 1; i < angle.size(); ++i) {
    const double raw_step = angle(i) + offset - angle(i - 1);
    // Shift by whole turns so that the step is the shortest one.
    offset -= 2.0 * M_PI * std::round(raw_step / (2.0 * M_PI));
    angle(i) += offset;
  }
}

Eigen::VectorXd differentiate(const Eigen::VectorXd& t, const Eigen::VectorXd& y) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  if (n < 2) return d;
  d(0) = (y(1) - y(0)) / (t(1) - t(0));
  d(n - 1) = (y(n - 1) - y(n - 2)) / (t(n - 1) - t(n - 2));
  for (Eigen::Index i = 1; i + 1 < n; ++i) d(i) = (y(i + 1) - y(i - 1)) / (t(i + 1) - t(i - 1));
  return d;
}

}  // namespace wayguide::estimators
