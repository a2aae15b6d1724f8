#include "wayguide/guidance/sliding_surface.hpp"

#include <algorithm>
#include <cmath>

namespace wayguide {
namespace {

// Channel j (x, y, z, ψ) → group (x–y, z, ψ).
constexpr int kGroup[4] = {0, 0, 1, 2};

}  // namespace

GlobalSlidingSurface::GlobalSlidingSurface(const Eigen::Vector4d& slopes,
                                           const Eigen::Vector3d& lambda, bool global,
                                           DecayEvaluation decay)
    : slopes_(slopes), lambda_(lambda), global_(global), decay_(decay) {}

void GlobalSlidingSurface::reset(const TrackingErrors& initial) {
  sigma0_ = slopes_.cwiseProduct(initial.position) + initial.rate;
  // The next evaluation starts from exp(), and the factor is found again: a flight after a
  // reset gives the same numbers as the first.
  last_t_ = -1.0;
  last_step_ = 0.0;
  calls_since_anchor_ = 0;
  last_decay_ = step_factor_ = Eigen::Vector3d::Ones();
}

Eigen::Vector3d GlobalSlidingSurface::exact_decay(double t) const {
  if (decay_ == DecayEvaluation::Vectorised) return Eigen::Vector3d((-lambda_.array() * t).exp());
  Eigen::Vector3d decay;
  for (int g = 0; g < 3; ++g) decay[g] = std::exp(-lambda_[g] * t);
  return decay;
}

SlidingSurfaceSample GlobalSlidingSurface::evaluate(const TrackingErrors& e, double t) const {
  Eigen::Vector3d decay = Eigen::Vector3d::Zero();
  if (global_) {
    const double step = t - last_t_;
    const bool stepped = last_t_ >= 0.0 && step > 0.0;  // forward from an earlier call
    const bool same_step =
        stepped && std::abs(step - last_step_) <= 1e-9 * std::max(1.0, std::abs(t));
    if (same_step && ++calls_since_anchor_ < kAnchorCalls) {
      decay = last_decay_.cwiseProduct(step_factor_);
    } else {
      decay = exact_decay(t);
      calls_since_anchor_ = 0;
      if (stepped && !same_step) {
        last_step_ = step;
        step_factor_ = exact_decay(step);
      }
    }
    last_t_ = t;
    last_decay_ = decay;
  }
  SlidingSurfaceSample out;
  for (int j = 0; j < 4; ++j) {
    const int g = kGroup[j];
    out.sigma[j] = slopes_[j] * e.position[j] + e.rate[j];  // eqs (14)–(16)
    out.s[j] = out.sigma[j] - decay[g] * sigma0_[j];
    out.global_rate[j] = lambda_[g] * decay[g] * sigma0_[j];
  }
  return out;
}

std::vector<SignalInfo> sliding_variable_signals() {
  return {{"s1_x", "m/s", "sliding variable of x, eq (14)"},
          {"s1_y", "m/s", "sliding variable of y, eq (14)"},
          {"s2", "m/s", "sliding variable of z, eq (15)"},
          {"s3", "rad/s", "sliding variable of ψ, eq (16)"}};
}

}  // namespace wayguide
