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

/// Output error of one shooting segment: simulated minus measured position. Its parameter blocks
/// are the kParameterCount parameters as scalars, the segment's initial state (the structure's
/// used states, in `states`' order) and the disturbance model's lines, so that the derivatives
/// are taken only where something varies: the parameters a structure leaves out are constant
/// blocks, which autodiff skips, and its unused states are not parameters at all (one block
/// per segment keeps the Schur complement's elimination of the initial states).
struct SegmentCost {
  const ChannelData* data;
  Eigen::Index begin;
  Eigen::Index end;
  bool lag;
  int sinusoids = -1;  ///< the disturbance model's lines (the last block); -1: no model
  std::array<int, kStateCount> states{};  ///< the state each entry of the state block is
  int used = 0;                           ///< the entries of the state block

  static constexpr int kStateBlock = kParameterCount;
  static constexpr int kLinesBlock = kParameterCount + 1;

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    T p[kParameterCount];
    T x0[kStateCount] = {T(0.0), T(0.0), T(0.0), T(0.0)};
    for (int i = 0; i < kParameterCount; ++i) p[i] = parameters[i][0];
    for (int k = 0; k < used; ++k) x0[states[k]] = parameters[kStateBlock][k];
    simulate_segment(p, x0, *data, begin, end, lag, residuals,
                     sinusoids < 0 ? nullptr : parameters[kLinesBlock], std::max(sinusoids, 0));
    for (Eigen::Index k = begin; k < end; ++k) residuals[k - begin] -= data->q(k);
    return true;
  }
};

/// The same with fixed parameters: only the initial state is free (validation).
struct InitialStateCost {
  const ChannelData* data;
  ParameterVector parameters;
  bool lag;
  DisturbanceLines disturbance;  ///< none when `disturbance.lines` is empty

  template <typename T>
  bool operator()(T const* const* x0, T* residuals) const {
    T p[kParameterCount];
    for (int i = 0; i < kParameterCount; ++i) p[i] = T(parameters[static_cast<std::size_t>(i)]);
    // The lines as T, on the stack: this runs at every evaluation of the solve.
    std::array<T, 1 + 3 * kMaxDisturbanceSinusoids> lines;
    for (std::size_t i = 0; i < disturbance.lines.size(); ++i) lines[i] = T(disturbance.lines[i]);
    simulate_segment(p, x0[0], *data, 0, data->n, lag, residuals,
                     disturbance.lines.empty() ? nullptr : lines.data(), disturbance.sinusoids,
                     disturbance.tau0);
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

/// Levenberg–Marquardt within the parameters' bounds, the bounds' active set found first.
/// Ceres keeps a bounded parameter inside its box by projecting each step onto it, which takes
/// tens of iterations to settle a parameter whose optimum is on the bound (a delay or a
/// feedforward of zero, a lag at its floor: most of `--model auto`'s candidates on most logs),
/// where an optimum inside the box is reached in a few. So each round solves until a parameter
/// has sat on a bound for two successful steps, and holds it there (a constant block) for the
/// next; a round that pins nothing has converged with the pinned ones held, and those the cost's
/// gradient pulls back into the box are released, not to be pinned again, for another round. A
/// fit that never reaches a bound is the plain solve, step for step. Returns the iterations of
/// all rounds; `summary` is the last round's.
class BoundedSolve final : public ceres::IterationCallback {
 public:
  BoundedSolve(ceres::Problem& problem, double* theta,
               const std::array<bool, kParameterCount>& free, const IdentifyOptions& o)
      : problem_(problem), theta_(theta), options_(o), watched_(free) {}

  int run(ceres::Solver::Options so, ceres::Solver::Summary& summary) {
    so.callbacks = {this};
    so.update_state_every_iteration = true;  // for the bounds' watch
    int iterations = 0;
    for (;;) {
      so.max_num_iterations = std::max(1, options_.max_iterations - iterations);
      streak_ = 0;
      ceres::Solve(so, &problem_, &summary);
      iterations += static_cast<int>(summary.iterations.size());
      if (!summary.IsSolutionUsable()) break;
      if (summary.termination_type == ceres::USER_SUCCESS) {
        for (int i : on_bound()) {
          watched_[static_cast<std::size_t>(i)] = false;
          pinned_[static_cast<std::size_t>(i)] = true;
          problem_.SetParameterBlockConstant(&theta_[i]);
        }
        continue;
      }
      if (!release_those_pulled_inward(so.gradient_tolerance)) break;
    }
    for (int i = 0; i < kParameterCount; ++i) {
      if (pinned_[static_cast<std::size_t>(i)]) problem_.SetParameterBlockVariable(&theta_[i]);
    }
    return iterations;
  }

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (!s.step_is_successful) return ceres::SOLVER_CONTINUE;
    streak_ = on_bound().empty() ? 0 : streak_ + 1;
    return streak_ >= 2 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  /// The watched parameters exactly on a bound (where Ceres' projection puts them).
  std::vector<int> on_bound() const {
    std::vector<int> out;
    for (int i = 0; i < kParameterCount; ++i) {
      if (!watched_[static_cast<std::size_t>(i)]) continue;
      const Bounds b = parameter_bounds(i, options_);
      if (theta_[i] == b.lower || theta_[i] == b.upper) out.push_back(i);
    }
    return out;
  }

  bool release_those_pulled_inward(double tolerance) {
    std::vector<int> held;
    ceres::Problem::EvaluateOptions eo;
    for (int i = 0; i < kParameterCount; ++i) {
      if (!pinned_[static_cast<std::size_t>(i)]) continue;
      held.push_back(i);
      problem_.SetParameterBlockVariable(&theta_[i]);
      eo.parameter_blocks.push_back(&theta_[i]);
    }
    if (held.empty()) return false;
    std::vector<double> gradient;  // of the robust cost, in `held`'s order
    double cost = 0.0;
    problem_.Evaluate(eo, &cost, nullptr, &gradient, nullptr);
    bool released = false;
    for (std::size_t h = 0; h < held.size(); ++h) {
      const int i = held[h];
      // Into the box is up from a lower bound, down from an upper one.
      const double inward =
          theta_[i] == parameter_bounds(i, options_).lower ? -gradient[h] : gradient[h];
      if (inward > tolerance) {
        pinned_[static_cast<std::size_t>(i)] = false;
        released = true;
      } else {
        problem_.SetParameterBlockConstant(&theta_[i]);
      }
    }
    return released;
  }

  ceres::Problem& problem_;
  double* theta_;  ///< kParameterCount scalar blocks
  const IdentifyOptions& options_;
  std::array<bool, kParameterCount> watched_;  ///< free, and never released
  std::array<bool, kParameterCount> pinned_{};
  int streak_ = 0;
};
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

DisturbanceLines disturbance_lines_of(const DisturbanceModel& model, double t0) {
  if (model.sinusoids.size() > static_cast<std::size_t>(kMaxDisturbanceSinusoids)) {
    throw std::invalid_argument("disturbance_lines_of: more than kMaxDisturbanceSinusoids lines");
  }
  // A sin(ω τ + φ) = A cos φ sin ω τ + A sin φ cos ω τ.
  DisturbanceLines out;
  out.lines.push_back(model.offset);
  for (const Sinusoid& s : model.sinusoids) {
    out.lines.insert(out.lines.end(), {s.amplitude * std::cos(s.phase),
                                       s.amplitude * std::sin(s.phase), s.angular_frequency});
  }
  out.sinusoids = static_cast<int>(model.sinusoids.size());
  out.tau0 = t0 - model.time_origin;
  return out;
}

std::array<double, kStateCount> estimate_initial_state(const ChannelData& d,
                                                       const ParameterVector& p,
                                                       const ModelOptions& m, double z0_guess,
                                                       const DisturbanceLines* disturbance) {
  std::array<double, kStateCount> x0{d.q(0), d.qd_f(0), z0_guess, d.qdd_f(0)};
  ceres::Problem problem;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<InitialStateCost, 4>(new InitialStateCost{
      &d, p, m.lag, disturbance != nullptr ? *disturbance : DisturbanceLines{}});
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

namespace {

/// θ's start: the equation error's fit, inside the bounds; gains it gives non-positive replaced
/// by k = 1, c = 2, with a warning.
ParameterVector starting_point(const EquationErrorFit& ee, const ModelOptions& m,
                               const IdentifyOptions& o, const std::string& name,
                               std::vector<std::string>& warnings) {
  ParameterVector theta = ee.p;
  if (!(theta[kStiffness] > 0.05) || !(theta[kDamping] > 0.05)) {
    warnings.push_back(
        "channel " + name + ": the equation-error fit gave non-positive gains (k = " +
        std::to_string(theta[kStiffness]) + ", c = " + std::to_string(theta[kDamping]) +
        "); starting from k = 1, c = 2");
    theta[kStiffness] = 1.0;
    theta[kDamping] = 2.0;
  }
  for (int i = 0; i < kParameterCount; ++i) {
    const Bounds b = parameter_bounds(i, o);
    theta[i] = std::clamp(theta[i], b.lower, b.upper);
  }
  if (!m.lag) theta[kLag] = 0.05;
  if (!m.delay) theta[kDelay] = 0.0;
  return theta;
}

/// The multiple-shooting output-error problem of one channel: θ (one scalar block per
/// parameter), each segment's initial state (one scalar block per state) and the disturbance
/// model's lines (one block), with a cost per segment.
class ShootingProblem {
 public:
  /// Residuals and their Jacobians of one segment (column-major: a column per scalar block).
  struct SegmentEval {
    Eigen::VectorXd r;
    Eigen::Matrix<double, Eigen::Dynamic, kParameterCount> j_theta;
    Eigen::Matrix<double, Eigen::Dynamic, kStateCount> j_x;
    Eigen::MatrixXd j_d;
  };

  ShootingProblem(const ChannelData& d, const IdentifyOptions& o, const ParameterVector& theta,
                  double z0, const std::vector<double>& disturbance)
      : free_(free_parameters(o.model)),
        used_(used_states(o.model)),
        n_used_(static_cast<int>(std::count(used_.begin(), used_.end(), true))),
        segments_(shooting_segments(d.n, d.dt, o.shooting_segment_s)),
        lines_(static_cast<int>(disturbance.size())),
        values_(static_cast<std::size_t>(kParameterCount + lines_) +
                static_cast<std::size_t>(used_count()) * segments_.size()) {
    if (disturbance.size() > 1 + 3 * kMaxDisturbanceSinusoids) {
      throw std::invalid_argument("fit_channel: more than kMaxDisturbanceSinusoids lines");
    }
    for (int i = 0, k = 0; i < kStateCount; ++i) {
      if (used_[static_cast<std::size_t>(i)]) states_[k++] = i;
    }
    std::copy(theta.begin(), theta.end(), this->theta());
    std::copy(disturbance.begin(), disturbance.end(), lines());
    for (int i = 0; i < kParameterCount; ++i) {
      double* v = this->theta() + i;
      problem_.AddParameterBlock(v, 1);
      if (!free_[static_cast<std::size_t>(i)]) {
        problem_.SetParameterBlockConstant(v);
        continue;
      }
      const Bounds b = parameter_bounds(i, o);
      problem_.SetParameterLowerBound(v, 0, b.lower);
      problem_.SetParameterUpperBound(v, 0, b.upper);
    }
    if (lines_ > 0) add_lines(d);
    const Eigen::VectorXd z_path = cumulative_integral(d.u - d.q_f, d.dt);
    for (std::size_t j = 0; j < segments_.size(); ++j) {
      const auto [b, e] = segments_[j];
      const double start[kStateCount] = {d.q(b), d.qd_f(b), z0 + z_path(b), d.qdd_f(b)};
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentCost, 4>(new SegmentCost{
          &d, b, e, o.model.lag, lines_ > 0 ? (lines_ - 1) / 3 : -1, states_, used_count()});
      std::vector<double*> parameters;
      parameters.reserve(kParameterCount + 2);
      for (int i = 0; i < kParameterCount; ++i) {
        parameters.push_back(this->theta() + i);
        cost->AddParameterBlock(1);
      }
      for (int k = 0; k < used_count(); ++k) x0(j)[k] = start[states_[k]];
      parameters.push_back(x0(j));
      cost->AddParameterBlock(used_count());
      if (lines_ > 0) {
        cost->AddParameterBlock(lines_);
        parameters.push_back(lines());
      }
      cost->SetNumResiduals(static_cast<int>(e - b));
      const double a = o.robust_loss_scale * std::sqrt(static_cast<double>(e - b));
      problem_.AddResidualBlock(cost, new ceres::HuberLoss(a), parameters);
      costs_.push_back(cost);
    }
  }

  int used_count() const { return n_used_; }
  ceres::Problem& problem() { return problem_; }
  /// θ, the lines and the initial states, in that order in one array: Ceres orders the
  /// covariance's blocks by address, and an order that followed the allocator's or the thread's
  /// stack would change the standard errors' last bits from one run to another.
  double* theta() { return values_.data(); }
  const double* theta() const { return values_.data(); }
  double* lines() { return values_.data() + kParameterCount; }
  const double* lines() const { return values_.data() + kParameterCount; }
  /// Segment `segment`'s initial state: the used states, in states_' order.
  double* x0(std::size_t segment) {
    return values_.data() + kParameterCount + lines_ + used_count() * segment;
  }
  const double* x0(std::size_t segment) const {
    return values_.data() + kParameterCount + lines_ + used_count() * segment;
  }
  double z0() const {
    for (int k = 0; k < used_count(); ++k) {
      if (states_[k] == kZ) return x0(0)[k];
    }
    return 0.0;
  }
  /// The free parameters: θ's free ones, the used states of every segment, the lines.
  Eigen::Index free_count() const {
    return std::count(free_.begin(), free_.end(), true) +
           static_cast<Eigen::Index>(segments_.size()) *
               std::count(used_.begin(), used_.end(), true) +
           lines_;
  }
  Eigen::Index segment_samples() const {
    return segments_.front().second - segments_.front().first;
  }

  /// Each segment's residuals and Jacobians at the current values (zero in constant blocks).
  std::vector<SegmentEval> evaluate() const {
    std::vector<SegmentEval> evals(segments_.size());
    for (std::size_t j = 0; j < segments_.size(); ++j) {
      const Eigen::Index n = segments_[j].second - segments_[j].first;
      SegmentEval& ev = evals[j];
      ev.r.resize(n);
      ev.j_theta.setZero(n, kParameterCount);
      ev.j_x.setZero(n, kStateCount);
      ev.j_d.setZero(n, lines_);
      std::vector<const double*> values;
      std::vector<double*> jacobians;
      for (int i = 0; i < kParameterCount; ++i) {
        values.push_back(theta() + i);
        jacobians.push_back(free_[static_cast<std::size_t>(i)] ? ev.j_theta.col(i).data()
                                                               : nullptr);
      }
      values.push_back(x0(j));
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j_x(n, used_count());
      jacobians.push_back(j_x.data());
      values.push_back(lines());
      // A block of lines_ columns, row-major as Ceres writes it, transposed into j_d.
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j_d(n, lines_);
      jacobians.push_back(lines_ > 0 ? j_d.data() : nullptr);
      costs_[j]->Evaluate(values.data(), ev.r.data(), jacobians.data());
      for (int k = 0; k < used_count(); ++k) ev.j_x.col(states_[k]) = j_x.col(k);
      ev.j_d = j_d;
    }
    return evals;
  }

  /// The unit-variance covariance of θ with itself, with each segment's initial state, and with
  /// the lines, from Ceres (sparse QR: the Jacobian is block-sparse, one initial state per
  /// segment, so its cost grows linearly with the log); false when it cannot be computed.
  bool covariance(Eigen::Matrix<double, kParameterCount, kParameterCount>& c_tt,
                  std::vector<Eigen::Matrix<double, kParameterCount, kStateCount>>& c_tx,
                  Eigen::Matrix<double, kParameterCount, Eigen::Dynamic>& c_td) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    // θ's free parameters with each other (each pair once), and with the other free blocks.
    std::vector<const double*> partners;
    for (std::size_t j = 0; j < segments_.size(); ++j) partners.push_back(x0(j));
    if (lines_ > 0) partners.push_back(lines());
    std::vector<std::pair<const double*, const double*>> pairs;
    for (int i = 0; i < kParameterCount; ++i) {
      if (!free_[static_cast<std::size_t>(i)]) continue;
      for (int k = i; k < kParameterCount; ++k) {
        if (free_[static_cast<std::size_t>(k)]) pairs.emplace_back(theta() + i, theta() + k);
      }
      for (const double* b : partners) pairs.emplace_back(theta() + i, b);
    }
    if (!covariance.Compute(pairs, &problem_)) return false;
    c_tt.setZero();
    c_tx.assign(segments_.size(), Eigen::Matrix<double, kParameterCount, kStateCount>::Zero());
    c_td.setZero(kParameterCount, lines_);
    for (int i = 0; i < kParameterCount; ++i) {
      if (!free_[static_cast<std::size_t>(i)]) continue;
      const double* ti = theta() + i;
      for (int k = i; k < kParameterCount; ++k) {
        if (!free_[static_cast<std::size_t>(k)]) continue;
        covariance.GetCovarianceBlock(ti, theta() + k, &c_tt(i, k));
        c_tt(k, i) = c_tt(i, k);
      }
      for (std::size_t j = 0; j < segments_.size(); ++j) {
        Eigen::Matrix<double, 1, Eigen::Dynamic> row(used_count());
        covariance.GetCovarianceBlock(ti, x0(j), row.data());
        for (int k = 0; k < used_count(); ++k) c_tx[j](i, states_[k]) = row(k);
      }
      if (lines_ > 0) {
        Eigen::Matrix<double, 1, Eigen::Dynamic> row(lines_);
        covariance.GetCovarianceBlock(ti, lines(), row.data());
        c_td.row(i) = row;
      }
    }
    return true;
  }

 private:
  void add_lines(const ChannelData& d) {
    problem_.AddParameterBlock(lines(), lines_);
    // Each ω_j within half the record's resolution, π/T, of its start, so that two lines never
    // merge.
    const double half_resolution = M_PI / std::max(d.t(d.n - 1) - d.t(0), d.dt);
    for (int at = 3; at < lines_; at += 3) {
      const double start = lines()[at];
      problem_.SetParameterLowerBound(lines(), at, std::max(0.5 * start, start - half_resolution));
      problem_.SetParameterUpperBound(lines(), at, start + half_resolution);
    }
  }

  std::array<bool, kParameterCount> free_;
  std::array<bool, kStateCount> used_;
  int n_used_;                             ///< the used states
  std::array<int, kStateCount> states_{};  ///< the used states' indices, in block order
  std::vector<std::pair<Eigen::Index, Eigen::Index>> segments_;
  int lines_;
  std::vector<double> values_;  ///< see theta()
  ceres::Problem problem_;
  std::vector<ceres::DynamicCostFunction*> costs_;  // owned by problem_
};

/// Flags every free parameter at (or within 1 % of) a bound; a stiffness at either bound, or a
/// damping at its upper one, is no model of the channel (d̂ = (...)/k would be meaningless, or
/// the fit ran away) and throws.
void check_bounds(ChannelFit& fit, const IdentifyOptions& o, std::vector<std::string>& warnings) {
  for (int i = 0; i < kParameterCount; ++i) {
    if (!fit.estimated[static_cast<std::size_t>(i)]) continue;
    const Bounds b = parameter_bounds(i, o);
    // Within 1 % of a non-zero bound, or 1e-6 of a zero one. A delay of zero is no delay, not
    // a bound the fit pressed against.
    const auto near = [](double v, double bound) {
      return std::abs(v - bound) <= std::max(0.01 * std::abs(bound), 1e-6);
    };
    if (i != kDelay && near(fit.value[i], b.lower)) fit.at_bound.push_back({i, false, b.lower});
    else if (near(fit.value[i], b.upper)) fit.at_bound.push_back({i, true, b.upper});
  }
  for (const BoundHit& h : fit.at_bound) {
    const std::string what = std::string(parameter_name(h.parameter)) + " ran to its " +
                             (h.upper ? "upper" : "lower") + " bound (" +
                             std::to_string(fit.value[h.parameter]) + ", bound " +
                             format_bound(h.bound) + ")";
    if (h.parameter == kStiffness || (h.parameter == kDamping && h.upper)) {
      throw IdentificationError(what +
                                ": the log does not determine this channel; choose a time window "
                                "where its setpoint moves, or another model structure");
    }
    warnings.push_back("channel " + fit.name + ": " + what);
  }
}

/// The standard errors of the free parameters, Newey–West over each sample's influence on θ̂
/// and, for comparison, assuming white residuals; throws when one is not finite.
void standard_errors(ChannelFit& fit, ShootingProblem& sp,
                     const std::vector<ShootingProblem::SegmentEval>& evals, Eigen::Index count,
                     double sigma2) {
  fit.standard_error.fill(kNaN);
  fit.standard_error_white.fill(kNaN);
  Eigen::Matrix<double, kParameterCount, kParameterCount> c_tt;
  std::vector<Eigen::Matrix<double, kParameterCount, kStateCount>> c_tx;
  Eigen::Matrix<double, kParameterCount, Eigen::Dynamic> c_td;
  if (sp.covariance(c_tt, c_tx, c_td)) {
    // The influence of each sample on θ̂ (unit-variance covariance C of Ceres):
    // w_t = C_θθ J_θ,tᵀ r_t + C_θx J_x,tᵀ r_t (+ C_θd J_d,tᵀ r_t with a disturbance model).
    // Newey–West with a Bartlett kernel over w_t gives a covariance that holds for correlated
    // residuals; for white ones it is σ² C_θθ.
    std::vector<Eigen::Matrix<double, kParameterCount, 1>> w;
    w.reserve(static_cast<std::size_t>(count));
    for (std::size_t j = 0; j < evals.size(); ++j) {
      const ShootingProblem::SegmentEval& ev = evals[j];
      for (Eigen::Index k = 0; k < ev.r.size(); ++k) {
        Eigen::Matrix<double, kParameterCount, 1> g =
            c_tt * ev.j_theta.row(k).transpose() + c_tx[j] * ev.j_x.row(k).transpose();
        if (c_td.cols() > 0) g += c_td * ev.j_d.row(k).transpose();
        w.emplace_back(ev.r(k) * g);
      }
    }
    fit.hac_bandwidth = newey_west_bandwidth(fit.whiteness.lag1, count, sp.segment_samples());
    const Eigen::Matrix<double, kParameterCount, kParameterCount> hac =
        newey_west(w, fit.hac_bandwidth);
    for (int i = 0; i < kParameterCount; ++i) {
      if (!fit.estimated[static_cast<std::size_t>(i)]) continue;
      fit.standard_error_white[i] = std::sqrt(std::max(0.0, c_tt(i, i)) * sigma2);
      fit.standard_error[i] = std::sqrt(std::max(0.0, hac(i, i)));
    }
  }
  // A model whose uncertainty is unknown or infinite is not a result: fail, naming why.
  for (int i = 0; i < kParameterCount; ++i) {
    if (!fit.estimated[static_cast<std::size_t>(i)] || std::isfinite(fit.standard_error[i])) {
      continue;
    }
    throw IdentificationError(
        std::string("the standard error of ") + parameter_name(i) + " is not finite (" +
        (std::isnan(fit.standard_error[i])
             ? "the covariance could not be computed: the fit is rank-deficient"
             : "the residuals are not finite") +
        "): the log does not determine this channel; choose a time window where its setpoint "
        "moves, or another model structure");
  }
}

}  // namespace

ChannelFit fit_channel(const ChannelData& d, int c, const IdentifyOptions& o,
                       std::vector<std::string>& warnings, double& z0_out,
                       const std::vector<double>& disturbance) {
  ChannelFit fit;
  fit.name = kChannelNames[c];
  const ModelOptions& m = o.model;
  fit.estimated = free_parameters(m);
  const EquationErrorFit ee = equation_error(d, m, o);
  fit.initial_guess = ee.p;
  const ParameterVector start = starting_point(ee, m, o, fit.name, warnings);
  const double z0 = (fit.estimated[kIntegral] && start[kIntegral] > 1e-6)
                        ? ee.integral_bias / start[kIntegral]
                        : 0.0;
  ShootingProblem sp(d, o, start, z0, disturbance);
  double* theta = sp.theta();

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  fit.iterations = BoundedSolve(sp.problem(), theta, fit.estimated, o).run(so, summary);
  fit.solver_report = o.verbose ? summary.FullReport() : summary.BriefReport();
  std::copy(theta, theta + kParameterCount, fit.value.begin());
  bool finite = true;
  for (double v : fit.value) finite = finite && std::isfinite(v);
  if (!summary.IsSolutionUsable() || !finite) {
    throw IdentificationError("the output-error fit failed: " + summary.BriefReport());
  }
  check_bounds(fit, o, warnings);

  const std::vector<ShootingProblem::SegmentEval> evals = sp.evaluate();
  double ssr = 0.0;
  Eigen::Index count = 0;
  for (const auto& ev : evals) {
    ssr += ev.r.squaredNorm();
    count += ev.r.size();
  }
  fit.rms_residual = std::sqrt(ssr / static_cast<double>(count));
  fit.whiteness =
      residual_whiteness(evals, [](const ShootingProblem::SegmentEval& ev) { return &ev.r; });
  if (!fit.whiteness.white()) {
    warnings.push_back(
        "channel " + fit.name + ": the output error is not white (autocorrelation at lag 1 " +
        std::to_string(fit.whiteness.lag1) + ", " + std::to_string(fit.whiteness.outside) + " of " +
        std::to_string(fit.whiteness.lags) +
        " lags outside the 99 % band): the standard errors allow for it "
        "(Newey-West), the white-noise ones (*_std_white) are optimistic");
  }
  const double sigma2 =
      ssr / static_cast<double>(std::max<Eigen::Index>(count - sp.free_count(), 1));
  if (o.compute_covariance) {
    standard_errors(fit, sp, evals, count, sigma2);
  } else {
    fit.standard_error.fill(kNaN);
    fit.standard_error_white.fill(kNaN);
  }
  z0_out = sp.z0();
  if (!disturbance.empty()) {
    DisturbanceModel model;
    model.time_origin = d.t(0);
    model.offset = sp.lines()[0];
    for (std::size_t at = 1; at + 2 < disturbance.size(); at += 3) {
      const double* line = sp.lines() + at;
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
