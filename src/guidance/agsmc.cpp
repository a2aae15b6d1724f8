#include "wayguide/guidance/agsmc.hpp"

#include <algorithm>
#include <cmath>

#include "wayguide/guidance/tracking_errors.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide {
namespace {

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

double sat(double s, double eps) { return std::abs(s) <= eps ? s / eps : sign(s); }

}  // namespace

void AgsmcParams::validate() const { validate_fields(*this, AgsmcGuidance::kName); }

AgsmcGuidance::AgsmcGuidance(const AgsmcParams& params, const ReducedModelGains& model,
                             std::string name)
    : params_((params.validate(), params)),
      model_((model.validate(), model)),
      name_(std::move(name)),
      surface_({params_.C1.x(), params_.C1.y(), params_.C2, params_.C3}, params_.lambda,
               params_.global, GlobalSlidingSurface::DecayEvaluation::Vectorised) {}

AgsmcGuidance::Errors AgsmcGuidance::errors(const TrackingErrors& t) {
  Errors e;
  e.x1 = t.position.head<2>();
  e.x2 = t.rate.head<2>();
  e.x3 = t.position[kChannelZ];
  e.x4 = t.rate[kChannelZ];
  e.x5 = t.position[kChannelHeading];
  e.x6 = t.rate[kChannelHeading];
  return e;
}

void AgsmcGuidance::reset(const GuidanceInput& initial) {
  surface_.reset(tracking_errors(initial));
  kappa_ = params_.kappa0;
  s_.setZero();
  last_t_ = initial.t;
}

GuidanceCommand AgsmcGuidance::update(const GuidanceInput& in) {
  const TrackingErrors tracking = tracking_errors(in);
  const Errors e = errors(tracking);
  const ReferenceSample& ref = in.reference;
  const double t = in.t;
  const double dt = t - last_t_;
  last_t_ = t;

  const Eigen::Vector4d& k = model_.stiffness;

  // eqs (14)–(16)
  const SlidingSurfaceSample surface = surface_.evaluate(tracking, t);
  s_ = surface.s;
  const Eigen::Vector2d s1 = surface.s.head<2>();
  const double s2 = surface.s[kChannelZ];
  const double s3 = surface.s[kChannelHeading];
  const Eigen::Vector4d& global_rate = surface.global_rate;

  // f2, f4, f6 of eqs (9), (11), (13)
  const Eigen::Vector4d f = reduced_drift(tracking, ref, model_);
  const Eigen::Vector2d f2 = f.head<2>();
  const double f4 = f[kChannelZ];
  const double f6 = f[kChannelHeading];

  Eigen::Vector2d sat1;
  double adapt1_threshold;
  if (params_.saturation == SaturationMode::Componentwise) {
    sat1 << sat(s1.x(), params_.epsilon[0]), sat(s1.y(), params_.epsilon[0]);
    adapt1_threshold = params_.epsilon[0] * std::sqrt(2.0);
  } else {
    sat1 = s1 / std::max(s1.norm(), params_.epsilon[0]);
    adapt1_threshold = params_.epsilon[0];
  }

  // eqs (20)–(22); −Ṗσ(0) = λ e^{−λt} σ(0)
  GuidanceCommand cmd;
  cmd.position_g.head<2>() =
      -(params_.C1.cwiseProduct(e.x2) + f2 + global_rate.head<2>() + kappa_[0] * sat1)
           .cwiseQuotient(k.head<2>());
  cmd.position_g.z() =
      -(params_.C2 * e.x4 + f4 + global_rate[kChannelZ] + kappa_[1] * sign(s2)) / k[2];
  cmd.heading =
      -(params_.C3 * e.x6 + f6 + global_rate[kChannelHeading] + kappa_[2] * sign(s3)) / k[3];

  // eqs (23)–(25), explicit Euler at the guidance rate: κ never decreases.
  const double n1 = s1.norm();
  if (n1 > adapt1_threshold) kappa_[0] += dt * params_.gamma[0] * n1;
  if (std::abs(s2) > params_.epsilon[1]) kappa_[1] += dt * params_.gamma[1] * std::abs(s2);
  if (std::abs(s3) > params_.epsilon[2]) kappa_[2] += dt * params_.gamma[2] * std::abs(s3);
  return cmd;
}

const std::vector<SignalInfo>& AgsmcGuidance::signals() const {
  static const std::vector<SignalInfo> signals = [] {
    std::vector<SignalInfo> v = sliding_variable_signals();
    v.push_back({"kappa1", "m/s^2", "switching gain κ1 of the x–y channel, eq (23)", "kappa"});
    v.push_back({"kappa2", "m/s^2", "switching gain κ2 of z, eq (24)", "kappa"});
    v.push_back({"kappa3", "rad/s^2", "switching gain κ3 of ψ, eq (25)", "kappa"});
    return v;
  }();
  return signals;
}

SignalValues AgsmcGuidance::signal_values() const {
  SignalValues v;
  v.push(s_);
  v.push(kappa_);
  return v;
}

}  // namespace wayguide
