#include "wayguide/estimators/identify.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include "disturbance_bound.hpp"
#include "wayguide/math/rk4.hpp"

namespace wayguide::estimators {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* kChannelNames[4] = {"x", "y", "z", "heading"};

inline double scalar(double x) { return x; }
template <typename T, int N>
double scalar(const ceres::Jet<T, N>& x) {
  return x.a;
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

/// The disturbance model `[a, a_1, b_1, ω_1, …]` at `tau` s after the record's start:
/// `a + Σ a_j sin(ω_j τ) + b_j cos(ω_j τ)`.
template <typename T>
T disturbance_at(const T* w, int sinusoids, const T& tau) {
  using std::cos;
  using std::sin;
  T out = w[0];
  for (int j = 0; j < sinusoids; ++j) {
    const T* line = w + 1 + 3 * j;
    out += line[0] * sin(line[2] * tau) + line[1] * cos(line[2] * tau);
  }
  return out;
}

/// RK4 (the core's rk4_step) over samples [b, e) from `x0`; writes q at each sample into `q_out`
/// (e − b values). With `disturbance` (IdentifyOptions::disturbance_sinusoids lines), `k d(t)`
/// acts on the acceleration (through the lag, when there is one).
template <typename T>
void simulate_segment(const T* p, const T* x0, const ChannelData& d, Eigen::Index b, Eigen::Index e,
                      bool lag, T* q_out, const T* disturbance = nullptr, int sinusoids = 0) {
  using State = std::array<T, kStateCount>;
  State x;
  for (int i = 0; i < kStateCount; ++i) x[i] = x0[i];
  const T delay_steps = p[kDelay] / d.dt;
  const T h = T(d.dt);
  const auto advance = [](const State& s, const State& k, const T& a) {
    State out;
    for (int i = 0; i < kStateCount; ++i) out[i] = s[i] + a * k[i];
    return out;
  };
  const auto weighted_sum = [](const State& k1, const State& k2, const State& k3, const State& k4) {
    State out;
    for (int i = 0; i < kStateCount; ++i) out[i] = k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i];
    return out;
  };
  q_out[0] = x[kQ];
  for (Eigen::Index k = b; k + 1 < e; ++k) {
    const T s0 = T(static_cast<double>(k)) - delay_steps;
    // The setpoint at the stages' nodes 0, ½, ½, 1 of the step.
    const ChannelInput<T> in[3] = {input_at(d, s0), input_at(d, T(s0 + 0.5)),
                                   input_at(d, T(s0 + 1.0))};
    const auto f = [&](int stage, const State& xs) {
      State dx;
      channel_derivative(p, xs.data(), in[(stage + 1) / 2], lag, dx.data());
      if (disturbance != nullptr) {
        const double tau = d.t(k) - d.t(0) + 0.5 * static_cast<double>((stage + 1) / 2) * d.dt;
        const T kd = p[kStiffness] * disturbance_at(disturbance, sinusoids, T(tau));
        if (lag) dx[kA] += kd / p[kLag];
        else dx[kQDot] += kd;
      }
      return dx;
    };
    x = rk4_step(x, h, f, advance, weighted_sum);
    q_out[k + 1 - b] = x[kQ];
  }
}

/// Output error of one shooting segment: simulated minus measured position.
struct SegmentCost {
  const ChannelData* data;
  Eigen::Index begin;
  Eigen::Index end;
  bool lag;
  int sinusoids = -1;  ///< the disturbance model's lines (parameter block 2); -1: no model

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    simulate_segment(parameters[0], parameters[1], *data, begin, end, lag, residuals,
                     sinusoids < 0 ? nullptr : parameters[2], std::max(sinusoids, 0));
    for (Eigen::Index k = begin; k < end; ++k) residuals[k - begin] -= data->q(k);
    return true;
  }
};

/// The same with fixed parameters: only the initial state is free (validation).
struct InitialStateCost {
  const ChannelData* data;
  ParameterVector parameters;
  bool lag;

  template <typename T>
  bool operator()(T const* const* x0, T* residuals) const {
    T p[kParameterCount];
    for (int i = 0; i < kParameterCount; ++i) p[i] = T(parameters[static_cast<std::size_t>(i)]);
    simulate_segment(p, x0[0], *data, 0, data->n, lag, residuals);
    for (Eigen::Index k = 0; k < data->n; ++k) residuals[k] -= data->q(k);
    return true;
  }
};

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

/// `v` delayed by `delay_steps` samples (linear interpolation, clamped at the start).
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

struct EquationErrorFit {
  ParameterVector p{};
  double integral_bias = 0.0;  ///< k_i z(0), when the structure has integral action
  double cost = std::numeric_limits<double>::infinity();
};

/// The equation error's regressors of the structure at delay `tau_d`, rows [trim, n − trim):
/// columns k, c, (k_i, bias), (f_v, f_a).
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

/// The ends of a record where the smoothing and differences are one-sided.
Eigen::Index one_sided_ends(const ChannelData& d) {
  return std::min<Eigen::Index>(d.n / 10, static_cast<Eigen::Index>(0.5 / d.dt));
}

/// Least squares of q̈ (+ τ_l q⃛) on the structure's regressors, grid over delay and lag.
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

struct Bounds {
  double lower;
  double upper;
};
Bounds parameter_bounds(int i, const IdentifyOptions& o) {
  switch (i) {
    case kStiffness:
      return {1e-3, 1e4};
    case kDamping:
      return {1e-3, 1e4};
    case kIntegral:
      return {0.0, 1e4};
    case kVelocityFeedforward:
      return {0.0, 1e4};
    case kAccelerationFeedforward:
      return {0.0, 10.0};
    case kDelay:
      return {0.0, o.max_delay_s};
    case kLag:
      return {0.005, 1.0};
    default:
      return {-1e9, 1e9};
  }
}

std::vector<std::pair<Eigen::Index, Eigen::Index>> shooting_segments(Eigen::Index n, double dt,
                                                                     double length_s) {
  const auto len = std::max<Eigen::Index>(10, static_cast<Eigen::Index>(std::round(length_s / dt)));
  std::vector<std::pair<Eigen::Index, Eigen::Index>> out;
  for (Eigen::Index b = 0; b < n; b += len) out.emplace_back(b, std::min(n, b + len));
  // A short tail joins the segment before it.
  if (out.size() > 1 && out.back().second - out.back().first < len / 2) {
    const auto end = out.back().second;
    out.pop_back();
    out.back().second = end;
  }
  return out;
}

/// Estimates the initial state of a free run over the whole record, parameters fixed.
std::array<double, kStateCount> estimate_initial_state(const ChannelData& d,
                                                       const ParameterVector& p,
                                                       const ModelOptions& m, double z0_guess) {
  std::array<double, kStateCount> x0{d.q(0), d.qd_f(0), z0_guess, d.qdd_f(0)};
  ceres::Problem problem;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<InitialStateCost, 4>(
      new InitialStateCost{&d, p, m.lag});
  cost->AddParameterBlock(kStateCount);
  cost->SetNumResiduals(static_cast<int>(d.n));
  problem.AddResidualBlock(cost, nullptr, x0.data());
  const auto used = used_states(m);
  std::vector<int> constant;
  for (int i = 0; i < kStateCount; ++i) {
    if (!used[static_cast<std::size_t>(i)]) constant.push_back(i);
  }
  if (!constant.empty()) {
    problem.SetManifold(x0.data(), new ceres::SubsetManifold(kStateCount, constant));
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 30;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return x0;
}

double rms(const Eigen::VectorXd& v) {
  return v.size() ? std::sqrt(v.squaredNorm() / static_cast<double>(v.size())) : 0.0;
}

void check_uniform(const FlightRecord& r) {
  if (r.size() < 20) {
    throw LogError(r.source + ": " + std::to_string(r.size()) +
                   " samples are too few to identify from (at least 20)");
  }
  const double dt = (r.t(r.size() - 1) - r.t(0)) / static_cast<double>(r.size() - 1);
  for (Eigen::Index k = 1; k < r.size(); ++k) {
    if (std::abs(r.t(k) - r.t(k - 1) - dt) > 1e-6 * std::max(dt, 1.0) + 1e-9) {
      throw LogError(r.source + ": not uniformly sampled at t = " + std::to_string(r.t(k)) +
                     " s (resample it first)");
    }
  }
  if (!r.position.allFinite() || !r.velocity.allFinite() || !r.setpoint.allFinite()) {
    throw LogError(r.source + ": non-finite values in the record");
  }
}

std::string format_bound(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// Autocorrelation of the output error at lags 1..25 (within segments: each starts afresh),
/// against the 99 % band of white noise, 2.576/√N.
template <typename Eval, typename Get>
ResidualWhiteness residual_whiteness(const std::vector<Eval>& evals, Get residuals) {
  ResidualWhiteness w;
  w.level = 0.99;
  double r0 = 0.0;
  Eigen::Index n = 0, shortest = std::numeric_limits<Eigen::Index>::max();
  for (const auto& ev : evals) {
    const Eigen::VectorXd& r = *residuals(ev);
    r0 += r.squaredNorm();
    n += r.size();
    shortest = std::min(shortest, r.size());
  }
  w.lags = static_cast<int>(std::min<Eigen::Index>(25, shortest / 4));
  if (n == 0 || !(r0 > 0.0) || w.lags < 1) return w;
  w.band = 2.576 / std::sqrt(static_cast<double>(n));
  for (int l = 1; l <= w.lags; ++l) {
    double acc = 0.0;
    for (const auto& ev : evals) {
      const Eigen::VectorXd& r = *residuals(ev);
      for (Eigen::Index k = l; k < r.size(); ++k) acc += r(k) * r(k - l);
    }
    const double rho = acc / r0;
    if (l == 1) w.lag1 = rho;
    w.max_abs = std::max(w.max_abs, std::abs(rho));
    if (std::abs(rho) > w.band) ++w.outside;
  }
  return w;
}

/// Bandwidth of the Newey–West estimator, Andrews' AR(1) plug-in for the Bartlett kernel from
/// the residuals' lag-1 autocorrelation, at most one shooting segment.
int newey_west_bandwidth(double lag1, Eigen::Index n, Eigen::Index segment_samples) {
  const double rho = std::clamp(lag1, -0.999, 0.999);
  const double alpha = 4.0 * rho * rho / (std::pow(1.0 - rho, 2) * std::pow(1.0 + rho, 2));
  const double l = std::ceil(1.1447 * std::cbrt(alpha * static_cast<double>(n)));
  return static_cast<int>(std::clamp<double>(l, 0.0, static_cast<double>(segment_samples)));
}

/// Σ_{|l| ≤ L} (1 − |l|/(L + 1)) Σ_t w_t w_{t−l}ᵀ.
Eigen::Matrix<double, kParameterCount, kParameterCount> newey_west(
    const std::vector<Eigen::Matrix<double, kParameterCount, 1>>& w, int bandwidth) {
  Eigen::Matrix<double, kParameterCount, kParameterCount> s =
      Eigen::Matrix<double, kParameterCount, kParameterCount>::Zero();
  const auto n = w.size();
  for (std::size_t t = 0; t < n; ++t) s += w[t] * w[t].transpose();
  for (int l = 1; l <= bandwidth; ++l) {
    const double weight = 1.0 - static_cast<double>(l) / (bandwidth + 1.0);
    Eigen::Matrix<double, kParameterCount, kParameterCount> g =
        Eigen::Matrix<double, kParameterCount, kParameterCount>::Zero();
    for (std::size_t t = static_cast<std::size_t>(l); t < n; ++t)
      g += w[t] * w[t - static_cast<std::size_t>(l)].transpose();
    s += weight * (g + g.transpose());
  }
  return s;
}

/// The output-error fit of one channel. With `disturbance` (`[a, a_1, b_1, ω_1, …]`, the start
/// of the disturbance model), the model's parameters are fitted with the gains, each ω_j within
/// half the record's resolution, π/T, of its start (so that two lines never merge).
ChannelFit fit_channel(const ChannelData& d, int c, const IdentifyOptions& o,
                       std::vector<std::string>& warnings, double& z0_out,
                       std::vector<double> disturbance = {}) {
  ChannelFit fit;
  fit.name = kChannelNames[c];
  const ModelOptions& m = o.model;
  const auto free = free_parameters(m);
  fit.estimated = free;
  const EquationErrorFit ee = equation_error(d, m, o);
  ParameterVector theta = ee.p;
  fit.initial_guess = ee.p;
  if (!(theta[kStiffness] > 0.05) || !(theta[kDamping] > 0.05)) {
    warnings.push_back(std::string("channel ") + fit.name +
                       ": the equation-error fit gave non-positive gains (k = " +
                       std::to_string(theta[kStiffness]) + ", c = " +
                       std::to_string(theta[kDamping]) + "); starting from k = 1, c = 2");
    theta[kStiffness] = 1.0;
    theta[kDamping] = 2.0;
  }
  for (int i = 0; i < kParameterCount; ++i) {
    const Bounds b = parameter_bounds(i, o);
    theta[i] = std::clamp(theta[i], b.lower, b.upper);
  }
  if (!m.lag) theta[kLag] = 0.05;
  if (!m.delay) theta[kDelay] = 0.0;

  const auto segments = shooting_segments(d.n, d.dt, o.shooting_segment_s);
  const Eigen::VectorXd z_path = cumulative_integral(d.u - d.q_f, d.dt);
  const double z0 =
      (free[kIntegral] && theta[kIntegral] > 1e-6) ? ee.integral_bias / theta[kIntegral] : 0.0;
  std::vector<std::array<double, kStateCount>> x0(segments.size());
  ceres::Problem problem;
  problem.AddParameterBlock(theta.data(), kParameterCount);
  std::vector<int> constant_p;
  for (int i = 0; i < kParameterCount; ++i) {
    if (!free[static_cast<std::size_t>(i)]) constant_p.push_back(i);
  }
  if (!constant_p.empty()) {
    problem.SetManifold(theta.data(), new ceres::SubsetManifold(kParameterCount, constant_p));
  }
  for (int i = 0; i < kParameterCount; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const Bounds b = parameter_bounds(i, o);
    problem.SetParameterLowerBound(theta.data(), i, b.lower);
    problem.SetParameterUpperBound(theta.data(), i, b.upper);
  }
  const int sinusoids = disturbance.empty() ? -1 : static_cast<int>((disturbance.size() - 1) / 3);
  if (sinusoids >= 0) {
    problem.AddParameterBlock(disturbance.data(), static_cast<int>(disturbance.size()));
    const double half_resolution = M_PI / std::max(d.t(d.n - 1) - d.t(0), d.dt);
    for (int j = 0; j < sinusoids; ++j) {
      const int at = 3 + 3 * j;
      const double w = disturbance[static_cast<std::size_t>(at)];
      problem.SetParameterLowerBound(disturbance.data(), at,
                                     std::max(0.5 * w, w - half_resolution));
      problem.SetParameterUpperBound(disturbance.data(), at, w + half_resolution);
    }
  }
  const auto used = used_states(m);
  std::vector<int> constant_x;
  for (int i = 0; i < kStateCount; ++i) {
    if (!used[static_cast<std::size_t>(i)]) constant_x.push_back(i);
  }
  std::vector<ceres::CostFunction*> costs;  // owned by `problem`
  for (std::size_t j = 0; j < segments.size(); ++j) {
    const auto [b, e] = segments[j];
    x0[j] = {d.q(b), d.qd_f(b), z0 + z_path(b), d.qdd_f(b)};
    if (!used[kZ]) x0[j][kZ] = 0.0;
    if (!used[kA]) x0[j][kA] = 0.0;
    auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentCost, 4>(
        new SegmentCost{&d, b, e, m.lag, sinusoids});
    cost->AddParameterBlock(kParameterCount);
    cost->AddParameterBlock(kStateCount);
    std::vector<double*> blocks{theta.data(), x0[j].data()};
    if (sinusoids >= 0) {
      cost->AddParameterBlock(static_cast<int>(disturbance.size()));
      blocks.push_back(disturbance.data());
    }
    cost->SetNumResiduals(static_cast<int>(e - b));
    const double a = o.robust_loss_scale * std::sqrt(static_cast<double>(e - b));
    problem.AddResidualBlock(cost, new ceres::HuberLoss(a), blocks);
    costs.push_back(cost);
    if (!constant_x.empty()) {
      problem.SetManifold(x0[j].data(), new ceres::SubsetManifold(kStateCount, constant_x));
    }
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.solver_report = o.verbose ? summary.FullReport() : summary.BriefReport();
  fit.value = theta;
  bool finite = true;
  for (double v : theta) finite = finite && std::isfinite(v);
  if (!summary.IsSolutionUsable() || !finite) {
    throw IdentificationError("the output-error fit failed: " + summary.BriefReport());
  }
  // Every free parameter at (or within 1 % of) a bound is flagged. A stiffness at either bound
  // means the log did not determine the channel's input gain (d̂ = (...)/k would be meaningless),
  // a damping at its upper bound that the fit ran away: no model for this channel.
  for (int i = 0; i < kParameterCount; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const Bounds b = parameter_bounds(i, o);
    // Within 1 % of a non-zero bound, or 1e-6 of a zero one. A delay of zero is no delay, not
    // a bound the fit pressed against.
    const auto near = [](double v, double bound) {
      return std::abs(v - bound) <= std::max(0.01 * std::abs(bound), 1e-6);
    };
    if (i != kDelay && near(theta[i], b.lower)) fit.at_bound.push_back({i, false, b.lower});
    else if (near(theta[i], b.upper)) fit.at_bound.push_back({i, true, b.upper});
  }
  for (const BoundHit& h : fit.at_bound) {
    const std::string what =
        std::string(parameter_name(h.parameter)) + " ran to its " + (h.upper ? "upper" : "lower") +
        " bound (" + std::to_string(theta[h.parameter]) + ", bound " + format_bound(h.bound) + ")";
    if (h.parameter == kStiffness || (h.parameter == kDamping && h.upper)) {
      throw IdentificationError(what +
                                ": the log does not determine this channel; choose a time window "
                                "where its setpoint moves, or another model structure");
    }
    warnings.push_back(std::string("channel ") + fit.name + ": " + what);
  }

  // Residuals and their Jacobians per segment, at the solution.
  struct SegmentEval {
    Eigen::VectorXd r;
    Eigen::Matrix<double, Eigen::Dynamic, kParameterCount, Eigen::RowMajor> j_theta;
    Eigen::Matrix<double, Eigen::Dynamic, kStateCount, Eigen::RowMajor> j_x;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j_d;
  };
  const auto n_disturbance = static_cast<Eigen::Index>(disturbance.size());
  std::vector<SegmentEval> evals(segments.size());
  double ssr = 0.0;
  Eigen::Index count = 0;
  for (std::size_t j = 0; j < segments.size(); ++j) {
    const auto [b, e] = segments[j];
    SegmentEval& ev = evals[j];
    ev.r.resize(e - b);
    ev.j_theta.resize(e - b, kParameterCount);
    ev.j_x.resize(e - b, kStateCount);
    ev.j_d.resize(e - b, n_disturbance);
    const double* params[3] = {theta.data(), x0[j].data(), disturbance.data()};
    double* jac[3] = {ev.j_theta.data(), ev.j_x.data(), ev.j_d.data()};
    costs[j]->Evaluate(params, ev.r.data(), jac);
    ssr += ev.r.squaredNorm();
    count += e - b;
  }
  fit.rms_residual = std::sqrt(ssr / static_cast<double>(count));
  fit.whiteness = residual_whiteness(evals, [](const SegmentEval& ev) { return &ev.r; });
  if (!fit.whiteness.white()) {
    warnings.push_back(std::string("channel ") + fit.name +
                       ": the output error is not white (autocorrelation at lag 1 " +
                       std::to_string(fit.whiteness.lag1) + ", " +
                       std::to_string(fit.whiteness.outside) + " of " +
                       std::to_string(fit.whiteness.lags) +
                       " lags outside the 99 % band): the standard errors allow for it "
                       "(Newey-West), the white-noise ones (*_std_white) are optimistic");
  }
  const auto n_free = static_cast<Eigen::Index>(std::count(free.begin(), free.end(), true) +
                                                static_cast<long>(segments.size()) *
                                                    std::count(used.begin(), used.end(), true) +
                                                static_cast<long>(disturbance.size()));
  const double sigma2 = ssr / static_cast<double>(std::max<Eigen::Index>(count - n_free, 1));
  fit.standard_error.fill(kNaN);
  fit.standard_error_white.fill(kNaN);
  if (o.compute_covariance) {
    ceres::Covariance::Options co;
    // Sparse QR: the Jacobian is block-sparse (one initial state per segment), so its cost
    // grows linearly with the log, where a dense SVD grows with its cube.
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
    for (const auto& x : x0) blocks.emplace_back(theta.data(), x.data());
    if (sinusoids >= 0) blocks.emplace_back(theta.data(), disturbance.data());
    if (covariance.Compute(blocks, &problem)) {
      Eigen::Matrix<double, kParameterCount, kParameterCount, Eigen::RowMajor> c_tt;
      covariance.GetCovarianceBlock(theta.data(), theta.data(), c_tt.data());
      // The influence of each sample on θ̂ (unit-variance covariance C of Ceres):
      // w_t = C_θθ J_θ,tᵀ r_t + C_θx J_x,tᵀ r_t. Newey–West with a Bartlett kernel over w_t
      // gives a covariance that holds for correlated residuals; for white ones it is σ² C_θθ.
      // With a disturbance model, + C_θd J_d,tᵀ r_t.
      Eigen::Matrix<double, kParameterCount, Eigen::Dynamic, Eigen::RowMajor> c_td(kParameterCount,
                                                                                   n_disturbance);
      if (sinusoids >= 0) {
        covariance.GetCovarianceBlock(theta.data(), disturbance.data(), c_td.data());
      }
      std::vector<Eigen::Matrix<double, kParameterCount, 1>> w;
      w.reserve(static_cast<std::size_t>(count));
      for (std::size_t j = 0; j < segments.size(); ++j) {
        Eigen::Matrix<double, kParameterCount, kStateCount, Eigen::RowMajor> c_tx;
        covariance.GetCovarianceBlock(theta.data(), x0[j].data(), c_tx.data());
        const SegmentEval& ev = evals[j];
        for (Eigen::Index k = 0; k < ev.r.size(); ++k) {
          Eigen::Matrix<double, kParameterCount, 1> g =
              c_tt * ev.j_theta.row(k).transpose() + c_tx * ev.j_x.row(k).transpose();
          if (sinusoids >= 0) g += c_td * ev.j_d.row(k).transpose();
          w.emplace_back(ev.r(k) * g);
        }
      }
      const auto segment_samples = segments.front().second - segments.front().first;
      fit.hac_bandwidth = newey_west_bandwidth(fit.whiteness.lag1, count, segment_samples);
      const Eigen::Matrix<double, kParameterCount, kParameterCount> hac =
          newey_west(w, fit.hac_bandwidth);
      for (int i = 0; i < kParameterCount; ++i) {
        if (!free[static_cast<std::size_t>(i)]) continue;
        fit.standard_error_white[i] = std::sqrt(std::max(0.0, c_tt(i, i)) * sigma2);
        fit.standard_error[i] = std::sqrt(std::max(0.0, hac(i, i)));
      }
    }
    // A model whose uncertainty is unknown or infinite is not a result: fail, naming why.
    for (int i = 0; i < kParameterCount; ++i) {
      if (!free[static_cast<std::size_t>(i)] || std::isfinite(fit.standard_error[i])) continue;
      throw IdentificationError(
          std::string("the standard error of ") + parameter_name(i) + " is not finite (" +
          (std::isnan(fit.standard_error[i])
               ? "the covariance could not be computed: the fit is rank-deficient"
               : "the residuals are not finite") +
          "): the log does not determine this channel; choose a time window where its setpoint "
          "moves, or another model structure");
    }
  }
  z0_out = x0.front()[kZ];
  if (sinusoids >= 0) {
    DisturbanceModel model;
    model.offset = disturbance[0];
    for (int j = 0; j < sinusoids; ++j) {
      const double* line = disturbance.data() + 1 + 3 * j;
      Sinusoid s;
      s.amplitude = std::hypot(line[0], line[1]);
      s.angular_frequency = line[2];
      s.phase = std::atan2(line[1], line[0]);
      model.sinusoids.push_back(s);
    }
    fit.disturbance_model = model;
  }
  // A stiffness the log leaves this uncertain (its 95 % interval reaches zero) is no input gain
  // to design on, nor to divide d̂ by.
  if (std::isfinite(fit.standard_error[kStiffness]) &&
      fit.standard_error[kStiffness] > 0.5 * fit.value[kStiffness]) {
    throw IdentificationError("the stiffness is not determined by the log (" +
                              std::to_string(fit.value[kStiffness]) + " ± " +
                              std::to_string(fit.standard_error[kStiffness]) +
                              "); choose a time window where its setpoint moves");
  }
  for (int i = 1; i < 2; ++i) {
    if (std::isfinite(fit.standard_error[i]) && fit.standard_error[i] > 0.5 * fit.value[i]) {
      warnings.push_back(std::string("channel ") + fit.name + ": " + parameter_name(i) +
                         " is poorly determined (standard error " +
                         std::to_string(fit.standard_error[i]) + " for a value of " +
                         std::to_string(fit.value[i]) + "); is this channel excited?");
    }
  }
  return fit;
}

/// d̂ of one channel: (τ_l q⃛ + q̈ − a_c)/k from the smoothed signals.
Eigen::VectorXd disturbance_channel(const ChannelData& d, const ParameterVector& p,
                                    const ModelOptions& m, double z0, double cutoff_hz) {
  const double steps = p[kDelay] / d.dt + d.hold_shift;
  // The setpoint is smoothed like the measured signals, so that both sides see the same filter.
  const Eigen::VectorXd u = zero_phase_lowpass(delayed(d.u, steps), d.dt, cutoff_hz);
  const Eigen::VectorXd ud = delayed(d.u_dot, steps);
  const Eigen::VectorXd udd = delayed(d.u_ddot, steps);
  const Eigen::VectorXd z = cumulative_integral(u - d.q_f, d.dt).array() + z0;
  const bool integral = free_parameters(m)[kIntegral];
  Eigen::VectorXd out(d.n);
  for (Eigen::Index k = 0; k < d.n; ++k) {
    const double commanded = p[kStiffness] * (u(k) - d.q_f(k)) - p[kDamping] * d.qd_f(k) +
                             p[kVelocityFeedforward] * ud(k) +
                             p[kAccelerationFeedforward] * udd(k) +
                             (integral ? p[kIntegral] * z(k) : 0.0);
    const double actual = d.qdd_f(k) + (m.lag ? p[kLag] * d.qddd_f(k) : 0.0);
    out(k) = (actual - commanded) / p[kStiffness];
  }
  return out;
}

/// The fit of a channel with a disturbance model. The model's lines are found by the equation
/// error (q̈ on the structure's regressors at the delay and lag of a first fit of the gains alone,
/// plus an offset and the lines, between one cycle over the record and the disturbance cutoff):
/// there the lines are fitted beside the gains, so that the disturbance cancelled in the setpoint
/// does not hide them. Then the output error fits the gains, the initial states and the lines
/// together.
ChannelFit fit_with_disturbance_model(const FlightRecord& record, const ChannelData& d, int c,
                                      const IdentifyOptions& o, std::vector<std::string>& warnings,
                                      double& z0) {
  // The gains alone, for comparison and for the delay and lag the lines are searched at; a
  // channel they cannot identify may still be identified with the disturbance.
  ChannelFit first;
  std::string first_failed;
  {
    std::vector<std::string> ignored;
    try {
      first = fit_channel(d, c, o, ignored, z0);
    } catch (const IdentificationError& e) {
      first_failed = e.what();
      first.value = equation_error(d, o.model, o).p;
      first.value[kStiffness] = first.value[kDamping] = kNaN;
    }
  }
  // Every signal smoothed at the disturbance cutoff, which the lines lie below: the same filter
  // on every term keeps the equation, and keeps the differentiated noise out of the search.
  IdentifyOptions low = o;
  low.smoothing_cutoff_hz = o.disturbance_cutoff_hz;
  const ChannelData dd = channel_data(record, c, o.disturbance_cutoff_hz);
  const Eigen::Index trim = one_sided_ends(dd);
  const Eigen::Index rows = dd.n - 2 * trim;
  const Eigen::MatrixXd x = equation_error_regressors(dd, o.model, low, first.value[kDelay], trim);
  Eigen::VectorXd y = dd.qdd_f.segment(trim, rows);
  if (o.model.lag) y += first.value[kLag] * dd.qddd_f.segment(trim, rows);
  const Eigen::VectorXd tau = d.t.segment(trim, rows).array() - d.t(0);
  const double span = d.t(d.n - 1) - d.t(0);
  const double w_min = 2.0 * M_PI / span;
  const double w_max = 2.0 * M_PI * o.disturbance_cutoff_hz;
  const std::vector<double> lines =
      detail::disturbance_lines(tau, y, x, o.disturbance_sinusoids, w_min, w_max);
  const auto fixed = static_cast<std::size_t>(x.cols());
  if (lines.size() < fixed + 4) {
    throw IdentificationError("no disturbance line between one cycle over the record (" +
                              std::to_string(w_min) + " rad/s) and the disturbance cutoff (" +
                              std::to_string(w_max) +
                              " rad/s): the record is too short for the disturbance model");
  }
  // The lines are k d in the equation error; the output error's model is input-referred.
  const double k = lines[0] > 0.05 ? lines[0] : 1.0;
  std::vector<double> start(lines.begin() + static_cast<std::ptrdiff_t>(fixed), lines.end());
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (i == 0 || i % 3 != 0) start[i] /= k;  // the offset and the a_j, b_j, not the ω_j
  }
  ChannelFit fit = fit_channel(d, c, o, warnings, z0, start);
  fit.disturbance_model->stiffness_without = first.value[kStiffness];
  fit.disturbance_model->damping_without = first.value[kDamping];
  fit.disturbance_model->without_failed = first_failed;
  return fit;
}

ChannelFit unidentified_channel(int c, const std::string& reason) {
  ChannelFit fit;
  fit.name = kChannelNames[c];
  fit.identified = false;
  fit.reason = reason;
  fit.value.fill(kNaN);
  fit.standard_error.fill(kNaN);
  fit.standard_error_white.fill(kNaN);
  fit.initial_guess.fill(kNaN);
  fit.rms_residual = kNaN;
  fit.disturbance_max = fit.disturbance_quantile = fit.disturbance_noise = kNaN;
  fit.disturbance_bound = kNaN;
  return fit;
}

}  // namespace

std::pair<double, double> parameter_range(int parameter, double max_delay_s) {
  IdentifyOptions o;
  o.max_delay_s = max_delay_s;
  const Bounds b = parameter_bounds(parameter, o);
  return {b.lower, b.upper};
}

void set_solver_logging(bool verbose) {
  // glog, which Ceres logs through, writes to stderr until InitGoogleLogging; its level decides.
  FLAGS_minloglevel = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  FLAGS_stderrthreshold = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  if (verbose) FLAGS_v = 1;
}

void IdentifyOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("identify: ") + name + " must be > 0, got " +
                                  std::to_string(v));
    }
  };
  positive(shooting_segment_s, "shooting_segment_s");
  positive(robust_loss_scale, "robust_loss_scale");
  positive(smoothing_cutoff_hz, "smoothing_cutoff_hz");
  positive(max_delay_s, "max_delay_s");
  if (max_iterations < 1) {
    throw std::invalid_argument("identify: max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
  if (!(rho_quantile_level > 0.0 && rho_quantile_level < 1.0)) {
    throw std::invalid_argument("identify: rho_quantile_level must be in (0, 1), got " +
                                std::to_string(rho_quantile_level));
  }
  if (!(rho_confidence > 0.0 && rho_confidence < 1.0)) {
    throw std::invalid_argument("identify: rho_confidence must be in (0, 1), got " +
                                std::to_string(rho_confidence));
  }
  positive(disturbance_cutoff_hz, "disturbance_cutoff_hz");
  if (disturbance_sinusoids < 0 || disturbance_sinusoids > kMaxDisturbanceSinusoids) {
    throw std::invalid_argument("identify: disturbance_sinusoids must be in [0, " +
                                std::to_string(kMaxDisturbanceSinusoids) + "], got " +
                                std::to_string(disturbance_sinusoids));
  }
}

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

Eigen::VectorXd simulate_channel(const ParameterVector& parameters, const ModelOptions& model,
                                 const std::array<double, kStateCount>& x0,
                                 const Eigen::VectorXd& t, const Eigen::VectorXd& u,
                                 const Eigen::VectorXd& u_dot, const Eigen::VectorXd& u_ddot) {
  ChannelData d;
  d.n = t.size();
  d.dt = (t(d.n - 1) - t(0)) / static_cast<double>(d.n - 1);
  d.t = t;
  d.u = u;
  d.u_dot = u_dot;
  d.u_ddot = u_ddot;
  Eigen::VectorXd q(d.n);
  simulate_segment(parameters.data(), x0.data(), d, 0, d.n, model.lag, q.data());
  return q;
}

std::array<FitQuality, 4> fit_quality(const Prediction& p) {
  std::array<FitQuality, 4> out;
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXd q = p.measured.col(c);
    const Eigen::VectorXd err = p.predicted.col(c) - q;
    const Eigen::VectorXd centred = q.array() - q.mean();
    const Eigen::VectorXd tracking = q - p.setpoint.col(c);
    out[c].nrmse_position = rms(err) / std::max(rms(centred), 1e-12);
    out[c].nrmse_tracking_error = rms(err) / std::max(rms(tracking), 1e-12);
  }
  return out;
}

Prediction predict(const Identification& fit, const FlightRecord& record) {
  const double cutoff_hz = fit.smoothing_cutoff_hz;
  check_uniform(record);
  Prediction p;
  p.t = record.t;
  p.measured = record.position;
  p.setpoint = record.setpoint;
  p.predicted = ChannelMatrix::Zero(record.size(), 4);
  for (int c = 0; c < 4; ++c) {
    if (!fit.channels[c].identified) {
      p.predicted.col(c).setConstant(kNaN);
      continue;
    }
    const ChannelData d = channel_data(record, c, cutoff_hz);
    const ParameterVector& theta = fit.channels[c].value;
    const auto x0 = estimate_initial_state(d, theta, fit.model, 0.0);
    Eigen::VectorXd q(d.n);
    simulate_segment(theta.data(), x0.data(), d, 0, d.n, fit.model.lag, q.data());
    p.predicted.col(c) = q;
  }
  return p;
}

void evaluate_other_flight(Identification& fit, const FlightRecord& other) {
  fit.other_flight_prediction = predict(fit, other);
  const auto q = fit_quality(*fit.other_flight_prediction);
  for (int c = 0; c < 4; ++c) {
    if (fit.channels[c].identified) fit.channels[c].other_flight = q[c];
  }
}

void estimate_disturbance(Identification& fit, const FlightRecord& record, double quantile_level,
                          bool sinusoid) {
  check_uniform(record);
  fit.disturbance.t = record.t;
  fit.disturbance.d_hat = ChannelMatrix::Zero(record.size(), 4);
  for (int c = 0; c < 4; ++c) {
    if (!fit.channels[c].identified) continue;
    const ChannelData d = channel_data(record, c, fit.smoothing_cutoff_hz);
    // The integral state is not known on another record: start it from the one that explains
    // the first second of the record best, i.e. the free run's.
    const auto x0 = estimate_initial_state(d, fit.channels[c].value, fit.model, 0.0);
    const ChannelData dd = channel_data(record, c, fit.disturbance_cutoff_hz);
    fit.disturbance.d_hat.col(c) = disturbance_channel(dd, fit.channels[c].value, fit.model, x0[kZ],
                                                       fit.disturbance_cutoff_hz);
  }
  detail::summarise_disturbance(fit, record, quantile_level, sinusoid, fit.rho_confidence,
                                fit.disturbance_cutoff_hz);
}

Identification identify(const FlightRecord& identification, const FlightRecord& validation,
                        const IdentifyOptions& options) {
  options.validate();
  check_uniform(identification);
  check_uniform(validation);
  Identification out;
  out.model = options.model;
  out.has_standard_errors = options.compute_covariance;
  out.smoothing_cutoff_hz = options.smoothing_cutoff_hz;
  out.disturbance_cutoff_hz = options.disturbance_cutoff_hz;
  out.rho_confidence = options.rho_confidence;
  out.warnings = identification.warnings;
  out.step = (identification.t(identification.size() - 1) - identification.t(0)) /
             static_cast<double>(identification.size() - 1);
  out.identification_duration_s = identification.duration();
  out.validation_duration_s = validation.duration();
  if (identification.duration() < options.shooting_segment_s) {
    throw LogError(identification.source + ": the identification part lasts " +
                   std::to_string(identification.duration()) +
                   " s, shorter than one shooting segment (" +
                   std::to_string(options.shooting_segment_s) + " s)");
  }
  out.disturbance.t = identification.t;
  out.disturbance.d_hat = ChannelMatrix::Zero(identification.size(), 4);
  out.disturbance.quantile_level = options.rho_quantile_level;
  for (int c = 0; c < 4; ++c) {
    const ChannelData d = channel_data(identification, c, options.smoothing_cutoff_hz);
    const double excitation = rms(Eigen::VectorXd(d.u.array() - d.u.mean()));
    double z0 = 0.0;
    const std::size_t warnings_before = out.warnings.size();
    try {
      // A setpoint that does not move leaves the input gain to the regulation response alone,
      // which cannot tell it from the disturbance.
      if (excitation < 1e-3) {
        throw IdentificationError("its setpoint does not move (RMS " + std::to_string(excitation) +
                                  "): nothing in the log determines its gains");
      }
      if (options.disturbance_sinusoids > 0) {
        out.channels[c] =
            fit_with_disturbance_model(identification, d, c, options, out.warnings, z0);
      } else {
        out.channels[c] = fit_channel(d, c, options, out.warnings, z0);
      }
    } catch (const IdentificationError& e) {
      // This channel only: its warnings give way to the reason, the others stand.
      out.warnings.resize(warnings_before);
      out.channels[c] = unidentified_channel(c, e.what());
      out.warnings.push_back(std::string("channel ") + kChannelNames[c] +
                             " not identified: " + e.what() +
                             "; a guidance designed on this model uses its nominal gains there");
      continue;
    }
    const ChannelData dd = channel_data(identification, c, options.disturbance_cutoff_hz);
    out.disturbance.d_hat.col(c) = disturbance_channel(dd, out.channels[c].value, options.model, z0,
                                                       options.disturbance_cutoff_hz);
  }
  std::string failures;
  for (const ChannelFit& ch : out.channels) {
    if (ch.identified) {
      failures.clear();
      break;
    }
    failures += std::string(failures.empty() ? "" : "; ") + "channel " + ch.name + ": " + ch.reason;
  }
  if (!failures.empty()) throw IdentificationError("no channel could be identified: " + failures);
  detail::summarise_disturbance(out, identification, options.rho_quantile_level,
                                options.fit_disturbance_sinusoid, options.rho_confidence,
                                options.disturbance_cutoff_hz);
  out.validation_prediction = predict(out, validation);
  const auto q = fit_quality(out.validation_prediction);
  for (int c = 0; c < 4; ++c) {
    if (out.channels[c].identified) out.channels[c].validation = q[c];
  }
  return out;
}

}  // namespace wayguide::estimators
