#include "wayguide/guidance/agsmc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "wayguide/guidance/tracking_errors.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide {
namespace {

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

double sat(double s, double eps) { return std::abs(s) <= eps ? s / eps : sign(s); }

}  // namespace

void AgsmcParams::validate() const {
  validate_fields(*this, AgsmcGuidance::kName);
  for (int i = 0; i < 3; ++i) {
    const auto fail = [i](const char* what, double value, double ceiling) {
      std::ostringstream msg;
      msg << AgsmcGuidance::kName << "." << what << "[" << i << "] = " << value
          << " must not exceed kappa_max[" << i << "] = " << ceiling;
      throw std::invalid_argument(msg.str());
    };
    if (kappa_max[i] == 0.0) continue;  // no ceiling
    if (kappa0[i] > kappa_max[i]) fail("kappa0", kappa0[i], kappa_max[i]);
    if (kappa_min[i] > kappa_max[i]) fail("kappa_min", kappa_min[i], kappa_max[i]);
  }
}

AgsmcGuidance::AgsmcGuidance(const AgsmcParams& params, const ReducedModelGains& model,
                             std::string name, double kappa1_limit)
    : params_((params.validate(), params)),
      model_((model.validate(), model)),
      name_(std::move(name)),
      surface_({params_.C1.x(), params_.C1.y(), params_.C2, params_.C3}, params_.lambda,
               params_.global, GlobalSlidingSurface::DecayEvaluation::Vectorised),
      kappa1_limit_(kappa1_limit),
      ceiling_(ceilings(params_, kappa1_limit)) {
  if ((ceiling_.array() == std::numeric_limits<double>::infinity()).all()) return;
  capped_signals_ = signals();
  for (std::size_t i = 0; i < 3; ++i)
    capped_signals_[4 + i].cap = ceiling_[static_cast<Eigen::Index>(i)];
}

Eigen::Vector3d AgsmcGuidance::ceilings(const AgsmcParams& params, double kappa1_limit) {
  Eigen::Vector3d c;
  for (int i = 0; i < 3; ++i)
    c[i] =
        params.kappa_max[i] > 0.0 ? params.kappa_max[i] : std::numeric_limits<double>::infinity();
  if (params.kappa1_ceiling > 0.0) {
    if (!std::isfinite(kappa1_limit))
      throw std::invalid_argument(
          std::string(kName) +
          ".kappa1_ceiling needs the inner loops' stability limit, which this law was built "
          "without");
    const double ceiling = params.kappa1_ceiling * kappa1_limit;
    if (params.kappa0[0] > ceiling || params.kappa_min[0] > ceiling) {
      std::ostringstream msg;
      msg << kName << ": kappa0[0] = " << params.kappa0[0]
          << " and kappa_min[0] = " << params.kappa_min[0] << " must not exceed kappa1's ceiling "
          << ceiling << " m/s^2 (kappa1_ceiling " << params.kappa1_ceiling
          << " x the inner loops' stability limit " << kappa1_limit << " m/s^2)";
      throw std::invalid_argument(msg.str());
    }
    c[0] = std::min(c[0], ceiling);
  }
  return c;
}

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
  limit_passed_t_ = -1.0;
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

  adapt(dt, s1.norm(), adapt1_threshold, s2, s3);
  if (limit_passed_t_ < 0.0 && kappa_[0] > kappa1_limit_) limit_passed_t_ = t;
  return cmd;
}

void AgsmcGuidance::adapt(double dt, double n1, double adapt1_threshold, double s2, double s3) {
  const double size[3] = {n1, std::abs(s2), std::abs(s3)};
  const double threshold[3] = {adapt1_threshold, params_.epsilon[1], params_.epsilon[2]};
  for (int i = 0; i < 3; ++i) {
    const bool outside = size[i] > threshold[i];
    // dt γ ‖s‖, in the order the paper's published flights were computed in
    const double step = dt * params_.gamma[i] * size[i];
    switch (params_.adaptation) {
      case Adaptation::Monotonic:  // eqs (23)–(25), explicit Euler at the guidance rate
        if (outside) kappa_[i] += step;
        break;
      case Adaptation::IncreaseDecrease:  // down inside the layer, not below κ_min
        if (outside) kappa_[i] += step;
        else if (kappa_[i] > params_.kappa_min[i])
          kappa_[i] = std::max(kappa_[i] - step, params_.kappa_min[i]);
        break;
      case Adaptation::Leakage:
        kappa_[i] +=
            (outside ? step : 0.0) - dt * params_.leakage[i] * (kappa_[i] - params_.kappa_min[i]);
        break;
    }
    kappa_[i] = std::min(kappa_[i], ceiling_[i]);
  }
}

std::string AgsmcGuidance::loss_mechanism() const {
  if (limit_passed_t_ < 0.0) return {};
  const bool monotonic = params_.adaptation == Adaptation::Monotonic;
  std::ostringstream msg;
  msg.precision(3);
  msg << "the switching gain kappa1 passed the " << kappa1_limit_
      << " m/s^2 the inner loops tolerate (kappa1/epsilon1 = " << kappa1_limit_ / params_.epsilon[0]
      << " 1/s, the attitude loop's stability limit) at t = " << limit_passed_t_ << " s and was "
      << kappa_[0] << " m/s^2 at the end"
      << (monotonic ? " (adaptation: monotonic never lowers it)"
                    : " (its adaptation did not bring it back in time)")
      << "; cap it with kappa_max or kappa1_ceiling (as agsmc_capped does)";
  return msg.str();
}

const std::vector<SignalInfo>& AgsmcGuidance::signals() const {
  static const std::vector<SignalInfo> signals = [] {
    std::vector<SignalInfo> v = sliding_variable_signals();
    v.push_back({"kappa1", "m/s^2", "switching gain κ1 of the x–y channel, eq (23)", "kappa"});
    v.push_back({"kappa2", "m/s^2", "switching gain κ2 of z, eq (24)", "kappa"});
    v.push_back({"kappa3", "rad/s^2", "switching gain κ3 of ψ, eq (25)", "kappa"});
    return v;
  }();
  // A law with a ceiling declares it, so that the summaries count the gains held there.
  if (!capped_signals_.empty()) return capped_signals_;
  return signals;
}

SignalValues AgsmcGuidance::signal_values() const {
  SignalValues v;
  v.push(s_);
  v.push(kappa_);
  return v;
}

}  // namespace wayguide
