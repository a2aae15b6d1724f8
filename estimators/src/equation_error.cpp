#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "channel_fit.hpp"

namespace wayguide::estimators::detail {

Eigen::MatrixXd equation_error_regressors(const ChannelData& d, const ModelOptions& m,
                                          const IdentifyOptions& o, double tau_d,
                                          Eigen::Index trim) {
  const auto free = free_parameters(m);
  const bool integral = free[kIntegral];
  const bool ff = free[kVelocityFeedforward];
  const int cols = 2 + (integral ? 2 : 0) + (ff ? 2 : 0);
  const Eigen::Index rows = d.n - 2 * trim;
  const double steps = tau_d / d.dt + d.hold_shift;
  const Eigen::VectorXd u = zero_phase_lowpass(delayed(d.u, steps), d.dt, o.smoothing_cutoff_hz);
  const Eigen::VectorXd ud = delayed(d.u_dot, steps);
  const Eigen::VectorXd udd = delayed(d.u_ddot, steps);
  Eigen::MatrixXd A(rows, cols);
  const Eigen::VectorXd err = u - d.q_f;
  const Eigen::VectorXd z = cumulative_integral(err, d.dt);
  int c = 0;
  A.col(c++) = err.segment(trim, rows);
  A.col(c++) = -d.qd_f.segment(trim, rows);
  if (integral) {
    A.col(c++) = z.segment(trim, rows);
    A.col(c++) = Eigen::VectorXd::Ones(rows);
  }
  if (ff) {
    A.col(c++) = ud.segment(trim, rows);
    A.col(c++) = udd.segment(trim, rows);
  }
  return A;
}

EquationErrorFit equation_error(const ChannelData& d, const ModelOptions& m,
                                const IdentifyOptions& o) {
  const auto free = free_parameters(m);
  std::vector<double> delays{0.0};
  if (m.delay) {
    const double step = std::max(d.dt, 0.01);
    for (double tau = step; tau <= o.max_delay_s + 1e-12; tau += step) delays.push_back(tau);
  }
  std::vector<double> lags{0.05};
  if (m.lag) {
    lags.clear();
    for (double tau = 0.02; tau <= 0.4 + 1e-12; tau += 0.02) lags.push_back(tau);
  }
  const bool integral = free[kIntegral];
  const bool ff = free[kVelocityFeedforward];
  EquationErrorFit best;
  const Eigen::Index trim = one_sided_ends(d);
  const Eigen::Index rows = d.n - 2 * trim;
  for (double tau_d : delays) {
    const Eigen::MatrixXd A = equation_error_regressors(d, m, o, tau_d, trim);
    for (double tau_l : lags) {
      Eigen::VectorXd y = d.qdd_f.segment(trim, rows);
      if (m.lag) y += tau_l * d.qddd_f.segment(trim, rows);
      const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(y);
      const double cost = (A * theta - y).squaredNorm();
      if (cost < best.cost && theta.allFinite()) {
        best.cost = cost;
        best.p = ParameterVector{};
        best.p[kLag] = tau_l;
        best.p[kDelay] = tau_d;
        int j = 0;
        best.p[kStiffness] = theta(j++);
        best.p[kDamping] = theta(j++);
        if (integral) {
          best.p[kIntegral] = theta(j++);
          best.integral_bias = theta(j++);
        }
        if (ff) {
          best.p[kVelocityFeedforward] = theta(j++);
          best.p[kAccelerationFeedforward] = theta(j++);
        }
      }
    }
  }
  return best;
}

}  // namespace wayguide::estimators::detail
