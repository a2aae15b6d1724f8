#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "channel_fit.hpp"
#include "disturbance_bound.hpp"

namespace wayguide::estimators {
namespace detail {
namespace {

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

}  // namespace

// The Bartlett kernel is a box convolved with itself, so the sum is (1/(L + 1)) Σ_j u_j u_jᵀ
// over the window sums u_j = Σ_{t=j}^{j+L} w_t, j = −L … n − 1 (windows cut at both ends): a
// pair (t, s) lies in L + 1 − |t − s| of the windows, the kernel's weight times L + 1.
Eigen::Matrix<double, kParameterCount, kParameterCount> newey_west(
    const std::vector<Eigen::Matrix<double, kParameterCount, 1>>& w, int bandwidth) {
  using Vector = Eigen::Matrix<double, kParameterCount, 1>;
  Eigen::Matrix<double, kParameterCount, kParameterCount> s =
      Eigen::Matrix<double, kParameterCount, kParameterCount>::Zero();
  const auto n = static_cast<std::ptrdiff_t>(w.size());
  const std::ptrdiff_t L = bandwidth;
  // u holds the window sum from max(0, j) to min(n − 1, j + L): the sample j + L enters, j − 1
  // leaves. Recomputed from scratch every L + 1 windows so that rounding does not accumulate.
  Vector u = Vector::Zero();
  for (std::ptrdiff_t j = -L; j < n; ++j) {
    if ((j + L) % (L + 1) == 0) {
      u.setZero();
      for (std::ptrdiff_t t = std::max<std::ptrdiff_t>(0, j); t <= std::min(n - 1, j + L); ++t)
        u += w[static_cast<std::size_t>(t)];
    } else {
      if (j + L < n) u += w[static_cast<std::size_t>(j + L)];
      if (j - 1 >= 0) u -= w[static_cast<std::size_t>(j - 1)];
    }
    s.noalias() += u * u.transpose();
  }
  return s / static_cast<double>(L + 1);
}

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

ChannelFit fit_channel(const ChannelData& d, int c, const IdentifyOptions& o,
                       std::vector<std::string>& warnings, double& z0_out,
                       const std::vector<double>& disturbance) {
  ChannelFit fit;
  fit.name = kChannelNames[c];
  const ModelOptions& m = o.model;
  const auto free = free_parameters(m);
  fit.estimated = free;
  const EquationErrorFit ee = equation_error(d, m, o);
  // θ and the disturbance model's parameters in one object, in that order, on this frame (the
  // segments' initial states are on the heap, below it): Ceres orders the covariance's blocks by
  // address, and an order that followed the allocator's or the linker's choices would change the
  // standard errors' last bits from one program to another.
  struct Blocks {
    ParameterVector theta;
    std::array<double, 1 + 3 * kMaxDisturbanceSinusoids> lines;
  } parameter_blocks{ee.p, {}};
  ParameterVector& theta = parameter_blocks.theta;
  std::array<double, 1 + 3 * kMaxDisturbanceSinusoids>& lines = parameter_blocks.lines;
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
  if (disturbance.size() > lines.size()) {
    throw std::invalid_argument("fit_channel: more than kMaxDisturbanceSinusoids lines");
  }
  std::copy(disturbance.begin(), disturbance.end(), lines.begin());
  if (sinusoids >= 0) {
    problem.AddParameterBlock(lines.data(), static_cast<int>(disturbance.size()));
    const double half_resolution = M_PI / std::max(d.t(d.n - 1) - d.t(0), d.dt);
    for (int j = 0; j < sinusoids; ++j) {
      const int at = 3 + 3 * j;
      const double start = lines[static_cast<std::size_t>(at)];
      problem.SetParameterLowerBound(lines.data(), at,
                                     std::max(0.5 * start, start - half_resolution));
      problem.SetParameterUpperBound(lines.data(), at, start + half_resolution);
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
      blocks.push_back(lines.data());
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
    const double* params[3] = {theta.data(), x0[j].data(), lines.data()};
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
    if (sinusoids >= 0) blocks.emplace_back(theta.data(), lines.data());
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
        covariance.GetCovarianceBlock(theta.data(), lines.data(), c_td.data());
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
    model.offset = lines[0];
    for (int j = 0; j < sinusoids; ++j) {
      const double* line = lines.data() + 1 + 3 * j;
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

}  // namespace detail

std::pair<double, double> parameter_range(int parameter, double max_delay_s) {
  IdentifyOptions o;
  o.max_delay_s = max_delay_s;
  const detail::Bounds b = detail::parameter_bounds(parameter, o);
  return {b.lower, b.upper};
}

Eigen::VectorXd simulate_channel(const ParameterVector& parameters, const ModelOptions& model,
                                 const std::array<double, kStateCount>& x0,
                                 const Eigen::VectorXd& t, const Eigen::VectorXd& u,
                                 const Eigen::VectorXd& u_dot, const Eigen::VectorXd& u_ddot) {
  detail::ChannelData d;
  d.n = t.size();
  d.dt = (t(d.n - 1) - t(0)) / static_cast<double>(d.n - 1);
  d.t = t;
  d.u = u;
  d.u_dot = u_dot;
  d.u_ddot = u_ddot;
  Eigen::VectorXd q(d.n);
  detail::simulate_segment(parameters.data(), x0.data(), d, 0, d.n, model.lag, q.data());
  return q;
}

}  // namespace wayguide::estimators
