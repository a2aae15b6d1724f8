#include "disturbance_bound.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace wayguide::estimators {
namespace {

double quantile(std::vector<double> v, double level) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = level * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double w = pos - static_cast<double>(i);
  return i + 1 < v.size() ? (1 - w) * v[i] + w * v[i + 1] : v[i];
}

/// The middle of the bracket that golden-section search narrows [a, b] to in `iterations`
/// steps, for a `cost` unimodal there.
template <class Cost>
double golden_section_minimum(Cost cost, double a, double b, int iterations) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < iterations; ++it) {
    const double c1 = b - g * (b - a), c2 = a + g * (b - a);
    if (cost(c1) < cost(c2)) b = c2;
    else a = c1;
  }
  return 0.5 * (a + b);
}

Sinusoid fit_sinusoid(const Eigen::VectorXd& t, const Eigen::VectorXd& y) {
  auto solve = [&](double w, Eigen::Vector3d& theta) {
    Eigen::MatrixXd A(t.size(), 3);
    A.col(0).setOnes();
    A.col(1) = (w * t.array()).sin().matrix();
    A.col(2) = (w * t.array()).cos().matrix();
    theta = A.colPivHouseholderQr().solve(y);
    return (A * theta - y).squaredNorm();
  };
  const double span = std::max(t(t.size() - 1) - t(0), 1e-3);
  const double w_min = 2.0 * M_PI / span;
  const double w_max = 2.0 * M_PI * 5.0;
  double best_w = w_min, best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d theta;
  const int grid = 400;
  for (int i = 0; i < grid; ++i) {
    const double w = w_min * std::pow(w_max / w_min, static_cast<double>(i) / (grid - 1));
    const double c = solve(w, theta);
    if (c < best_cost) {
      best_cost = c;
      best_w = w;
    }
  }
  // Golden-section refinement between the grid neighbours.
  const double ratio = std::pow(w_max / w_min, 1.0 / (grid - 1));
  const double w = golden_section_minimum([&](double f) { return solve(f, theta); }, best_w / ratio,
                                          best_w * ratio, 40);
  solve(w, theta);
  Sinusoid s;
  s.offset = theta(0);
  s.amplitude = std::hypot(theta(1), theta(2));
  s.angular_frequency = w;
  s.phase = std::atan2(theta(2), theta(1));
  return s;
}

/// σ of white noise on `y` from its second difference: Δ²n has variance 6σ², and the second
/// difference of a flight's smooth motion at a log's rate is far below the noise (median absolute
/// deviation, so that steps and spikes do not count).
double white_noise_sigma(const Eigen::VectorXd& y) {
  if (y.size() < 5) return 0.0;
  std::vector<double> d2;
  d2.reserve(static_cast<std::size_t>(y.size() - 2));
  for (Eigen::Index k = 1; k + 1 < y.size(); ++k) d2.push_back(y(k + 1) - 2.0 * y(k) + y(k - 1));
  std::vector<double> a = d2;
  const double centre = quantile(a, 0.5);
  for (double& v : a) v = std::abs(v - centre);
  return 1.4826 * quantile(a, 0.5) / std::sqrt(6.0);
}

/// Σh² of the impulse responses that take white position and velocity noise into d̂
/// (disturbance_channel's chain: d̂ = (q̈_f + τ_l q⃛_f + k q_f + c q̇_f − ...)/k, every signal
/// through the same low-pass, q̈_f and q⃛_f by central differences of q̇_f).
std::pair<double, double> noise_gains(const ParameterVector& p, bool lag, double dt,
                                      double cutoff_hz) {
  const auto half = static_cast<Eigen::Index>(std::ceil(8.0 / (cutoff_hz * dt))) + 8;
  const Eigen::Index n = 2 * half + 1;
  Eigen::VectorXd impulse = Eigen::VectorXd::Zero(n);
  impulse(half) = 1.0;
  Eigen::VectorXd t(n);
  for (Eigen::Index k = 0; k < n; ++k) t(k) = static_cast<double>(k) * dt;
  const Eigen::VectorXd lp = zero_phase_lowpass(impulse, dt, cutoff_hz);
  const Eigen::VectorXd d1 = differentiate(t, lp);
  const Eigen::VectorXd d2 = differentiate(t, d1);
  const double k = p[kStiffness];
  const Eigen::VectorXd h_v = (d1 + (lag ? p[kLag] : 0.0) * d2 + p[kDamping] * lp) / k;
  return {lp.squaredNorm(), h_v.squaredNorm()};
}

double binomial_cdf(int r, int n, double p) {
  // P(X <= r) for X ~ B(n, p), summed in logs (n is a few hundred to a few thousand).
  if (r < 0) return 0.0;
  if (r >= n) return 1.0;
  double sum = 0.0;
  for (int i = 0; i <= r; ++i) {
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                            i * std::log(p) + (n - i) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return std::min(sum, 1.0);
}

/// z with P(|N(0,1)| <= z) = level (bisection on erf).
double two_sided_normal_quantile(double level) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<double> detail::disturbance_lines(const Eigen::VectorXd& t, const Eigen::VectorXd& y,
                                              const Eigen::MatrixXd& x, int count, double w_min,
                                              double w_max) {
  const Eigen::Index n = t.size();
  const Eigen::Index fixed = x.cols();
  std::vector<double> found;  // angular frequencies
  // The least-squares fit of y on x, an offset and a sine and cosine at each of `w`.
  const auto fit = [&](const std::vector<double>& w, Eigen::VectorXd& theta) {
    Eigen::MatrixXd a(n, fixed + 1 + 2 * static_cast<Eigen::Index>(w.size()));
    a.leftCols(fixed) = x;
    a.col(fixed).setOnes();
    for (std::size_t j = 0; j < w.size(); ++j) {
      const auto col = fixed + 1 + 2 * static_cast<Eigen::Index>(j);
      a.col(col) = (w[j] * t.array()).sin().matrix();
      a.col(col + 1) = (w[j] * t.array()).cos().matrix();
    }
    theta = a.colPivHouseholderQr().solve(y);
    return (a * theta - y).squaredNorm();
  };
  const double span = std::max(t(n - 1) - t(0), 1e-3);
  // Two lines closer than 2π/T (one cycle apart over the record) are one line whose amplitude
  // drifts (Rayleigh's criterion).
  const double resolution = 2.0 * M_PI / span;
  const double grid_step = resolution / 8.0;
  Eigen::VectorXd theta;
  for (int line = 0; line < count && w_min < w_max; ++line) {
    std::vector<double> trial = found;
    trial.push_back(w_min);
    const auto cost = [&](double w) {
      trial.back() = w;
      return fit(trial, theta);
    };
    double best_w = std::numeric_limits<double>::quiet_NaN();
    double best_cost = std::numeric_limits<double>::infinity();
    for (double w = w_min; w <= w_max; w += grid_step) {
      // A line closer than the resolution to one already found is that line.
      const bool taken = std::any_of(found.begin(), found.end(),
                                     [&](double f) { return std::abs(f - w) < resolution; });
      if (taken) continue;
      const double c = cost(w);
      if (c < best_cost) {
        best_cost = c;
        best_w = w;
      }
    }
    if (!std::isfinite(best_w)) break;
    found.push_back(golden_section_minimum(cost, std::max(w_min, best_w - grid_step),
                                           std::min(w_max, best_w + grid_step), 30));
  }
  fit(found, theta);
  std::vector<double> out(theta.data(), theta.data() + fixed + 1);
  for (std::size_t j = 0; j < found.size(); ++j) {
    const auto col = fixed + 1 + 2 * static_cast<Eigen::Index>(j);
    out.insert(out.end(), {theta(col), theta(col + 1), found[j]});
  }
  return out;
}

void detail::summarise_disturbance(Identification& out, const FlightRecord& record, double level,
                                   bool sinusoid, double confidence, double cutoff_hz) {
  const Eigen::VectorXd& t = record.t;
  const auto n = t.size();
  const double step = (t(n - 1) - t(0)) / static_cast<double>(n - 1);
  const Eigen::Index trim = std::min<Eigen::Index>(n / 10, static_cast<Eigen::Index>(0.5 / step));
  std::vector<double> norms;
  // d̂ of an unidentified channel is unknown (zero in d_hat): ρ̂ is the bound of the others.
  for (Eigen::Index k = trim; k < n - trim; ++k)
    norms.push_back(out.disturbance.d_hat.row(k).norm());
  DisturbanceEstimate& est = out.disturbance;
  est.rho_max = norms.empty() ? 0.0 : *std::max_element(norms.begin(), norms.end());
  est.rho_quantile = quantile(norms, level);
  est.quantile_level = level;
  est.confidence = confidence;

  // The order statistic that bounds the p-quantile with the given confidence: of N independent
  // samples, the r-th smallest exceeds the p-quantile with probability P(B(N, p) <= r − 1). d̂ is
  // band-limited to the cutoff, so N = span × 2 × cutoff samples are (nearly) independent.
  const double span = step * static_cast<double>(norms.size());
  const int n_eff = std::max(1, static_cast<int>(std::floor(span * 2.0 * cutoff_hz)));
  est.effective_samples = n_eff;
  int rank = n_eff + 1;
  for (int r = 1; r <= n_eff; ++r) {
    if (binomial_cdf(r - 1, n_eff, level) >= confidence) {
      rank = r;
      break;
    }
  }
  // The r-th of N is read on all samples at its expected level r/(N + 1); a log too short for
  // the confidence asked gives the maximum (and a warning).
  const bool too_short = rank > n_eff;
  est.bound_level = static_cast<double>(std::min(rank, n_eff)) / (n_eff + 1.0);
  if (too_short) {
    out.warnings.push_back("the log holds about " + std::to_string(n_eff) +
                           " independent samples of d^: too few "
                           "to bound its " +
                           std::to_string(level) + "-quantile with confidence " +
                           std::to_string(confidence) + "; each channel's bound is its maximum");
  }
  const double z = two_sided_normal_quantile(est.bound_level);

  Eigen::Vector4d bound = Eigen::Vector4d::Zero();
  for (int c = 0; c < 4; ++c) {
    ChannelFit& ch = out.channels[c];
    if (!ch.identified) continue;
    std::vector<double> a;
    for (Eigen::Index k = trim; k < n - trim; ++k) a.push_back(std::abs(est.d_hat(k, c)));
    ch.disturbance_max = a.empty() ? 0.0 : *std::max_element(a.begin(), a.end());
    ch.disturbance_quantile = quantile(a, level);
    // The sensor noise's share: white noise estimated on the logged position and rate, carried
    // through d̂'s chain; its quantile at the same level is removed in quadrature (exact for
    // noise alone, conservative — an over-estimate — when a disturbance is present).
    const double sq = white_noise_sigma(record.position.col(c));
    const double sv = white_noise_sigma(record.velocity.col(c));
    const auto [gq, gv] = noise_gains(ch.value, out.model.lag, step, cutoff_hz);
    ch.disturbance_noise = std::sqrt(sq * sq * gq + sv * sv * gv);
    const double q = too_short ? ch.disturbance_max : quantile(a, est.bound_level);
    const double noise = z * ch.disturbance_noise;
    ch.disturbance_bound = std::sqrt(std::max(q * q - noise * noise, 0.0));
    bound[c] = ch.disturbance_bound;
    if (sinusoid && n - 2 * trim > 10) {
      ch.disturbance_sinusoid = fit_sinusoid(t.segment(trim, n - 2 * trim).array() - t(0),
                                             est.d_hat.col(c).segment(trim, n - 2 * trim));
    }
  }
  est.rho = bound.norm();
}

}  // namespace wayguide::estimators
