#include "wayguide/sim/wind.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wayguide/sim/random.hpp"

namespace wayguide {
namespace {

constexpr double kFeet = 0.3048;    // m per ft
constexpr double kKnot = 0.514444;  // m/s per kt
constexpr double kPi = 3.14159265358979323846;

// The transverse filter (1 + √3 T s)/(1 + T s)², realised as ẍ + 2a ẋ + a² x = n with a = 1/T
// and y = K (a² x + √3 a ẋ); with unit-intensity n the stationary covariance is
// P = diag(1/(4a³), 1/(4a)) and var(y) = K² a, hence K = σ/√a.
struct TransverseFilter {
  Eigen::Matrix2d Phi;      // e^{A Δt}
  Eigen::Matrix2d L_noise;  // Cholesky factor of Q_d = P − Φ P Φᵀ
  Eigen::Matrix2d L_stat;   // Cholesky factor of P
  Eigen::RowVector2d C;

  TransverseFilter(double sigma, double time_scale, double dt) {
    const double a = 1.0 / time_scale;
    const double e = std::exp(-a * dt);
    Phi << e * (1.0 + a * dt), e * dt, -a * a * dt * e, e * (1.0 - a * dt);
    Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
    P(0, 0) = 1.0 / (4.0 * a * a * a);
    P(1, 1) = 1.0 / (4.0 * a);
    Eigen::Matrix2d Q = P - Phi * P * Phi.transpose();
    Q = 0.5 * (Q + Q.transpose());
    L_noise = cholesky(Q);
    L_stat = cholesky(P);
    const double K = sigma / std::sqrt(a);
    C << K * a * a, K * std::sqrt(3.0) * a;
  }

  static Eigen::Matrix2d cholesky(const Eigen::Matrix2d& M) {
    Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
    L(0, 0) = std::sqrt(std::max(M(0, 0), 0.0));
    L(1, 0) = L(0, 0) > 0.0 ? M(1, 0) / L(0, 0) : 0.0;
    L(1, 1) = std::sqrt(std::max(M(1, 1) - L(1, 0) * L(1, 0), 0.0));
    return L;
  }
};

}  // namespace

double wind_speed_at_20ft(TurbulenceLevel level) {
  switch (level) {
    case TurbulenceLevel::Light:
      return 15.0 * kKnot;
    case TurbulenceLevel::Moderate:
      return 30.0 * kKnot;
    case TurbulenceLevel::Severe:
      return 45.0 * kKnot;
  }
  return 0.0;
}

TurbulenceLevel parse_turbulence_level(const std::string& text) {
  if (text == "light") return TurbulenceLevel::Light;
  if (text == "moderate") return TurbulenceLevel::Moderate;
  if (text == "severe") return TurbulenceLevel::Severe;
  throw std::invalid_argument("turbulence level must be light, moderate or severe, got '" + text +
                              "'");
}

void DrydenParams::validate() const { validate_fields(*this, DrydenWind::kName); }

Vector3 DrydenParams::length_scales() const {
  // MIL-F-8785C low-altitude form, in feet: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
  const double h = std::clamp(altitude / kFeet, 10.0, 1000.0);
  const double Luv = h / std::pow(0.177 + 0.000823 * h, 1.2);
  return Vector3(Luv, Luv, h) * kFeet;
}

Vector3 DrydenParams::intensities() const {
  // σ_w = 0.1 W20, σ_u/σ_w = σ_v/σ_w = 1 / (0.177 + 0.000823 h)^0.4.
  const double h = std::clamp(altitude / kFeet, 10.0, 1000.0);
  const double sw = 0.1 * w20;
  const double suv = sw / std::pow(0.177 + 0.000823 * h, 0.4);
  return {suv, suv, sw};
}

double DrydenParams::effective_airspeed() const {
  const double v = airspeed > 0.0 ? airspeed : mean_wind_g.norm();
  return std::max(v, min_airspeed);
}

void DragParams::validate() const { validate_fields(*this, "drag"); }

Vector3 DragParams::force(const Vector3& v_rel) const {
  return 0.5 * air_density * drag_area * v_rel.norm() * v_rel + linear_coefficient * v_rel;
}

double dryden_longitudinal_psd(double omega, double sigma, double length, double airspeed) {
  const double x = length * omega / airspeed;
  return sigma * sigma * 2.0 * length / (kPi * airspeed) / (1.0 + x * x);
}

double dryden_transverse_psd(double omega, double sigma, double length, double airspeed) {
  const double x = length * omega / airspeed;
  return sigma * sigma * length / (kPi * airspeed) * (1.0 + 3.0 * x * x) /
         ((1.0 + x * x) * (1.0 + x * x));
}

double dryden_longitudinal_autocorrelation(double tau, double sigma, double length,
                                           double airspeed) {
  return sigma * sigma * std::exp(-airspeed * std::abs(tau) / length);
}

double dryden_transverse_autocorrelation(double tau, double sigma, double length, double airspeed) {
  const double x = airspeed * std::abs(tau) / length;
  return sigma * sigma * (1.0 - 0.5 * x) * std::exp(-x);
}

DrydenWind::DrydenWind(const DrydenParams& dryden, const DragParams& drag)
    : dryden_((dryden.validate(), dryden)), drag_((drag.validate(), drag)) {
  // u along the horizontal mean wind (x when there is none), v to its left, w up.
  Vector3 u(dryden_.mean_wind_g.x(), dryden_.mean_wind_g.y(), 0.0);
  if (u.norm() < 1e-9) u = Vector3::UnitX();
  u.normalize();
  axes_.col(0) = u;
  axes_.col(1) = Vector3::UnitZ().cross(u);
  axes_.col(2) = Vector3::UnitZ();
}

std::size_t DrydenWind::sample_count(double duration) const {
  const double dt = dryden_.sample_time;
  // One sample past the end so that every RK4 stage of the last step can interpolate. Counted
  // as a double and bounded before the conversion: a sample_time of 1e-300 s made the count
  // overflow (a bad_alloc, or silently a series too short to cover the flight).
  const double count = std::ceil(std::max(duration, 0.0) / dt) + 2.0;
  if (!(count <= 1e7)) {
    std::ostringstream e;
    e << "dryden: a flight of " << duration << " s at sample_time " << dt
      << " s needs more than 10^7 gust samples; raise sample_time (the simulation step is a "
         "natural choice)";
    throw std::invalid_argument(e.str());
  }
  return static_cast<std::size_t>(count);
}

void DrydenWind::check_horizon(double duration) const { (void)sample_count(duration); }

void DrydenWind::reset(std::uint64_t seed, double duration) {
  const double dt = dryden_.sample_time;
  const double V = dryden_.effective_airspeed();
  const Vector3 L = dryden_.length_scales();
  const Vector3 sigma = dryden_.intensities();
  const std::size_t n = sample_count(duration);
  gusts_.assign(n, Vector3::Zero());

  SeededRandom rng(derive_seed(seed, 0x647279ULL));
  // u: first-order Gauss–Markov with R(τ) = σ² e^{−Vτ/L}; exact recursion.
  const double phi_u = std::exp(-V * dt / L[0]);
  const double q_u = sigma[0] * std::sqrt(1.0 - phi_u * phi_u);
  const TransverseFilter fv(sigma[1], L[1] / V, dt);
  const TransverseFilter fw(sigma[2], L[2] / V, dt);

  double xu = sigma[0] * rng.normal();
  Eigen::Vector2d xv = fv.L_stat * Eigen::Vector2d(rng.normal(), rng.normal());
  Eigen::Vector2d xw = fw.L_stat * Eigen::Vector2d(rng.normal(), rng.normal());
  for (std::size_t k = 0; k < n; ++k) {
    gusts_[k] = Vector3(xu, fv.C * xv, fw.C * xw);
    xu = phi_u * xu + q_u * rng.normal();
    xv = fv.Phi * xv + fv.L_noise * Eigen::Vector2d(rng.normal(), rng.normal());
    xw = fw.Phi * xw + fw.L_noise * Eigen::Vector2d(rng.normal(), rng.normal());
  }
}

Vector3 DrydenWind::wind_g(double t) const {
  if (gusts_.empty()) return dryden_.mean_wind_g;  // before reset: mean only
  const double x = std::max(t, 0.0) / dryden_.sample_time;
  const auto i = std::min(static_cast<std::size_t>(x), gusts_.size() - 2);
  const double w = std::min(x - static_cast<double>(i), 1.0);
  const Vector3 gust = (1.0 - w) * gusts_[i] + w * gusts_[i + 1];
  return dryden_.mean_wind_g + axes_ * gust;
}

Wrench DrydenWind::wrench(double t, const PlantState& state) const {
  Wrench w;
  w.force_g = drag_.force(wind_g(t) - state.v_g);
  return w;
}

SumOfSines::SumOfSines(std::vector<SineComponent> force_g, std::vector<SineComponent> torque_b,
                       bool random_phases)
    : force_(std::move(force_g)), torque_(std::move(torque_b)), random_phases_(random_phases) {
  for (const auto* list : {&force_, &torque_}) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      const SineComponent& c = (*list)[i];
      if (!c.amplitude.allFinite() || !c.phase.allFinite() || !std::isfinite(c.angular_frequency)) {
        std::ostringstream msg;
        msg << "sum_of_sines: component " << i << " of the "
            << (list == &force_ ? "force" : "torque")
            << " has a non-finite amplitude, frequency or phase";
        throw std::invalid_argument(msg.str());
      }
    }
  }
}

void SumOfSines::reset(std::uint64_t seed, double /*duration*/) {
  if (!random_phases_) return;
  SeededRandom rng(derive_seed(seed, 0x73696e6573ULL));
  for (auto* list : {&force_, &torque_})
    for (SineComponent& c : *list)
      for (int a = 0; a < 3; ++a) c.phase[a] = 2.0 * kPi * rng.uniform();
}

Wrench SumOfSines::wrench(double t, const PlantState& /*state*/) const {
  Wrench w;
  for (const SineComponent& c : force_)
    for (int a = 0; a < 3; ++a)
      w.force_g[a] += c.amplitude[a] * std::sin(c.angular_frequency * t + c.phase[a]);
  for (const SineComponent& c : torque_)
    for (int a = 0; a < 3; ++a)
      w.torque_b[a] += c.amplitude[a] * std::sin(c.angular_frequency * t + c.phase[a]);
  return w;
}

}  // namespace wayguide
