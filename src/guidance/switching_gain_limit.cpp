#include "wayguide/guidance/switching_gain_limit.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace wayguide {
namespace {

// Coefficients, highest power first.
using Poly = std::vector<double>;

Poly multiply(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly add(Poly a, Poly b) {
  if (a.size() < b.size()) std::swap(a, b);
  const std::size_t shift = a.size() - b.size();
  for (std::size_t i = 0; i < b.size(); ++i) a[shift + i] += b[i];
  return a;
}

// All roots strictly in the left half-plane: the first column of the Routh array is positive
// (a zero there, a root on or across the imaginary axis, counts as unstable).
bool hurwitz(Poly p) {
  while (!p.empty() && p.front() == 0.0) p.erase(p.begin());
  if (p.size() < 2) return true;
  if (p.front() < 0.0)
    for (double& c : p) c = -c;
  Poly upper, lower;
  for (std::size_t i = 0; i < p.size(); ++i) (i % 2 == 0 ? upper : lower).push_back(p[i]);
  lower.resize(upper.size(), 0.0);
  for (std::size_t row = 1; row < p.size(); ++row) {
    if (!(lower[0] > 0.0)) return false;
    Poly next(upper.size(), 0.0);
    for (std::size_t j = 0; j + 1 < upper.size(); ++j)
      next[j] = (lower[0] * upper[j + 1] - upper[0] * lower[j + 1]) / lower[0];
    upper = std::move(lower);
    lower = std::move(next);
  }
  return true;
}

void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("switching-gain limit: ") + what +
                                " must be a finite number > 0, got " + std::to_string(v));
}

}  // namespace

LateralLoop LateralLoop::of(const InnerLoopGains& inner, const Eigen::Vector2d& C1,
                            double rotor_time_constant, double step) {
  LateralLoop loop;
  loop.attitude_stiffness = inner.K1.head<2>();
  loop.attitude_damping = inner.K2.head<2>();
  loop.C1 = C1;
  loop.rotor_time_constant = rotor_time_constant;
  loop.delay = 0.5 * step;
  return loop;
}

bool lateral_loop_stable(const LateralLoop& loop, int axis, double g) {
  const double K1 = loop.attitude_stiffness[axis];
  const double K2 = loop.attitude_damping[axis];
  const double C1 = loop.C1[axis];
  const double tau = loop.rotor_time_constant;
  const double d = loop.delay;
  const Poly attitude = {tau, 1.0, K2, K1};  // (τ s + 1) s² + K2 s + K1
  const Poly lhs = multiply(multiply({1.0, 0.0, 0.0}, attitude), {0.5 * d, 1.0});
  const Poly rhs = multiply({K1 * (C1 + g), K1 * C1 * g}, {-0.5 * d, 1.0});
  return hurwitz(add(lhs, rhs));
}

double lateral_switching_gain_limit(const LateralLoop& loop) {
  for (int i = 0; i < 2; ++i) {
    require_positive(loop.attitude_stiffness[i], "the attitude stiffness K1");
    require_positive(loop.attitude_damping[i], "the attitude damping K2");
    require_positive(loop.C1[i], "the surface slope C1");
  }
  if (!(loop.rotor_time_constant >= 0.0) || !std::isfinite(loop.rotor_time_constant) ||
      !(loop.delay >= 0.0) || !std::isfinite(loop.delay))
    throw std::invalid_argument(
        "switching-gain limit: the rotor time constant and the delay must be finite and >= 0");
  double limit = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    // The loop is stable for small g (the reduced model's design); find where it stops.
    double lo = 1e-9, hi = 1.0;
    if (!lateral_loop_stable(loop, axis, lo)) return 0.0;
    while (lateral_loop_stable(loop, axis, hi)) {
      lo = hi;
      hi *= 2.0;
      if (hi > 1e9) break;
    }
    if (hi > 1e9) continue;
    while (hi - lo > 1e-10 * hi) {
      const double mid = 0.5 * (lo + hi);
      (lateral_loop_stable(loop, axis, mid) ? lo : hi) = mid;
    }
    limit = std::min(limit, lo);
  }
  return limit;
}

}  // namespace wayguide
