#include "channel_signals.hpp"

#include <algorithm>
#include <cmath>

#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"

namespace wayguide::estimators {

namespace detail {

Eigen::VectorXd smooth_derivative(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double dt,
                                  double cutoff) {
  return zero_phase_lowpass(differentiate(t, y), dt, cutoff);
}

ChannelData channel_data(const FlightRecord& r, int c, double cutoff_hz) {
  ChannelData d;
  d.n = r.size();
  d.dt = (r.t(d.n - 1) - r.t(0)) / static_cast<double>(d.n - 1);
  d.t = r.t;
  d.q = r.position.col(c);
  d.u = r.setpoint.col(c);
  // Setpoint derivatives: logged where the log has them, else differentiated and smoothed.
  d.u_dot = r.has_setpoint_velocity ? Eigen::VectorXd(r.setpoint_velocity.col(c))
                                    : smooth_derivative(d.t, d.u, d.dt, cutoff_hz);
  d.u_ddot = r.has_setpoint_acceleration ? Eigen::VectorXd(r.setpoint_acceleration.col(c))
                                         : smooth_derivative(d.t, d.u_dot, d.dt, cutoff_hz);
  d.q_f = zero_phase_lowpass(d.q, d.dt, cutoff_hz);
  d.qd_f = zero_phase_lowpass(r.velocity.col(c), d.dt, cutoff_hz);
  // Differences of the smoothed rate, not smoothed again: every term of the equation error and
  // of d̂ must have passed through the same filter once, or steps leave a spurious residual.
  d.qdd_f = differentiate(d.t, d.qd_f);
  d.qddd_f = differentiate(d.t, d.qdd_f);
  return d;
}

Eigen::VectorXd delayed(const Eigen::VectorXd& v, double delay_steps) {
  Eigen::VectorXd out(v.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    const double s = static_cast<double>(k) - delay_steps;
    if (s <= 0.0) {
      out(k) = v(0);
      continue;
    }
    const auto i = static_cast<Eigen::Index>(std::floor(s));
    const double w = s - static_cast<double>(i);
    out(k) = i + 1 < v.size() ? (1 - w) * v(i) + w * v(i + 1) : v(v.size() - 1);
  }
  return out;
}

Eigen::VectorXd cumulative_integral(const Eigen::VectorXd& y, double dt) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(y.size());
  for (Eigen::Index k = 1; k < y.size(); ++k) z(k) = z(k - 1) + 0.5 * dt * (y(k) + y(k - 1));
  return z;
}

Eigen::Index one_sided_ends(const ChannelData& d) {
  return std::min<Eigen::Index>(d.n / 10, static_cast<Eigen::Index>(0.5 / d.dt));
}

double rms(const Eigen::VectorXd& v) {
  return v.size() ? std::sqrt(v.squaredNorm() / static_cast<double>(v.size())) : 0.0;
}

}  // namespace detail

Eigen::VectorXd zero_phase_lowpass(const Eigen::VectorXd& y, double step, double cutoff_hz) {
  const Eigen::Index n = y.size();
  if (n < 3 || cutoff_hz >= 0.45 / step) return y;  // at or above Nyquist: nothing to remove
  // Bilinear-transform Butterworth biquad, prewarped.
  const double wc = std::tan(M_PI * cutoff_hz * step);
  const double k1 = std::sqrt(2.0) * wc, k2 = wc * wc;
  const double a0 = 1.0 + k1 + k2;
  const double b0 = k2 / a0, b1 = 2.0 * k2 / a0, b2 = k2 / a0;
  const double a1 = 2.0 * (k2 - 1.0) / a0, a2 = (1.0 - k1 + k2) / a0;
  auto pass = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd out(n);
    // Start in steady state at the first value, so the ends do not ring.
    double x1 = x(0), x2 = x(0), y1 = x(0), y2 = x(0);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double v = b0 * x(k) + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x(k);
      y2 = y1;
      y1 = v;
      out(k) = v;
    }
    return out;
  };
  const Eigen::VectorXd forward = pass(y);
  const Eigen::VectorXd backward = pass(forward.reverse());
  return backward.reverse();
}

}  // namespace wayguide::estimators
