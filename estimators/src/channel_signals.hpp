#pragma once
// One channel of a flight record, raw and smoothed, as the fits read it (estimators/src only).

#include <ceres/jet.h>

#include <Eigen/Core>
#include <limits>

#include "wayguide/estimators/flight_record.hpp"
#include "wayguide/estimators/model.hpp"

namespace wayguide::estimators::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr const char* kChannelNames[4] = {"x", "y", "z", "heading"};

inline double scalar(double x) { return x; }
template <typename T, int N>
double scalar(const ceres::Jet<T, N>& x) {
  return x.a;
}

/// Whether `x` carries a derivative (a Jet's infinitesimal part is not zero).
inline bool has_derivative(double /*x*/) { return false; }
template <typename T, int N>
bool has_derivative(const ceres::Jet<T, N>& x) {
  return !x.v.isZero();
}

/// One channel's signals on a uniform grid, raw and smoothed.
struct ChannelData {
  double dt = 0.0;
  Eigen::Index n = 0;
  double hold_shift = 0.5;  ///< samples; 0.5 for a zero-order-hold setpoint, 0 for a sampled one
  Eigen::VectorXd t, q, u, u_dot, u_ddot;    // measured position and setpoint (+ derivatives)
  Eigen::VectorXd q_f, qd_f, qdd_f, qddd_f;  // smoothed position and derivatives
};

/// The setpoint at fractional sample index `s` (clamped to the record). A logged setpoint is
/// what a digital controller held from its sample to the next (zero-order hold); it is read as
/// the linear interpolation centred on the hold's jumps (half a sample later), which is unbiased
/// for steps and still differentiable in the delay.
template <typename T>
ChannelInput<T> input_at(const ChannelData& d, const T& s_sample) {
  const T s = s_sample - d.hold_shift;
  const double sv = scalar(s);
  if (sv <= 0.0) return {T(d.u(0)), T(d.u_dot(0)), T(d.u_ddot(0))};
  const auto last = d.n - 1;
  if (sv >= static_cast<double>(last)) return {T(d.u(last)), T(d.u_dot(last)), T(d.u_ddot(last))};
  const auto i = static_cast<Eigen::Index>(std::floor(sv));
  const T w = s - static_cast<double>(i);
  auto lerp = [&](const Eigen::VectorXd& v) { return T(v(i)) + w * (v(i + 1) - v(i)); };
  return {lerp(d.u), lerp(d.u_dot), lerp(d.u_ddot)};
}

/// `y`'s derivative (central differences), smoothed at `cutoff` Hz.
Eigen::VectorXd smooth_derivative(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double dt,
                                  double cutoff);
/// Channel `c` of `r`, its signals smoothed at `cutoff_hz`.
ChannelData channel_data(const FlightRecord& r, int c, double cutoff_hz);
/// `v` delayed by `delay_steps` samples (linear interpolation, clamped at the start).
Eigen::VectorXd delayed(const Eigen::VectorXd& v, double delay_steps);
/// The trapezoidal running integral of `y`, from 0.
Eigen::VectorXd cumulative_integral(const Eigen::VectorXd& y, double dt);
/// The ends of a record where the smoothing and differences are one-sided.
Eigen::Index one_sided_ends(const ChannelData& d);
double rms(const Eigen::VectorXd& v);

}  // namespace wayguide::estimators::detail
