#include "wayguide/guidance/sliding_surface.hpp"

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
}

SlidingSurfaceSample GlobalSlidingSurface::evaluate(const TrackingErrors& e, double t) const {
  Eigen::Vector3d decay = Eigen::Vector3d::Zero();
  if (global_) {
    if (decay_ == DecayEvaluation::Vectorised) {
      decay = Eigen::Vector3d((-lambda_.array() * t).exp());
    } else {
      for (int g = 0; g < 3; ++g) decay[g] = std::exp(-lambda_[g] * t);
    }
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
