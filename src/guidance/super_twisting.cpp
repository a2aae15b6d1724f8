#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/guidance/tracking_errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wayguide/math/rotation.hpp"

namespace wayguide {
namespace {

void require(bool ok, const std::string& name, double value, const char* what) {
  if (!ok) {
    std::ostringstream msg;
    msg << "super_twisting." << name << " must be " << what << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
}

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// Channel j (x, y, z, ψ) → parameter group (x–y, z, ψ).
constexpr int kGroup[4] = {0, 0, 1, 2};

}  // namespace

void SuperTwistingParams::validate() const {
  validate_fields(*this, SuperTwistingGuidance::kName);
  // The rule that ties α's start and ceiling to its floor, per channel group.
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    require(alpha_max[i] >= alpha_min[i], "alpha_max" + idx, alpha_max[i], ">= alpha_min");
    require(alpha0[i] >= alpha_min[i] && alpha0[i] <= alpha_max[i], "alpha0" + idx, alpha0[i],
            "in [alpha_min, alpha_max]");
  }
}

SuperTwistingGuidance::SuperTwistingGuidance(const SuperTwistingParams& params,
                                             const ReducedModelGains& model, std::string name)
    : params_((params.validate(), params)),
      model_((model.validate(), model)),
      name_(std::move(name)),
      surface_({params_.C1.x(), params_.C1.y(), params_.C2, params_.C3}, params_.lambda,
               params_.global, GlobalSlidingSurface::DecayEvaluation::PerChannel),
      signals_(sliding_variable_signals()) {
  const char* doc[3] = {"adapted α of the x–y channel", "adapted α of z", "adapted α of ψ"};
  const char* column[3] = {"alpha_xy", "alpha_z", "alpha_psi"};
  for (int g = 0; g < 3; ++g)
    signals_.push_back({column[g], g == 2 ? "rad^0.5/s^1.5" : "m^0.5/s^1.5", doc[g], "alpha",
                        params_.alpha_max[g]});
}

Eigen::Vector3d SuperTwistingGuidance::beta() const {
  const Eigen::Vector3d& e = params_.beta_epsilon;
  return 2.0 * e.cwiseProduct(alpha_) + params_.beta_offset + 4.0 * e.cwiseProduct(e);
}

void SuperTwistingGuidance::reset(const GuidanceInput& initial) {
  surface_.reset(tracking_errors(initial));
  v_.setZero();
  alpha_ = params_.alpha0;
  alpha_peak_ = alpha_;
  s_.setZero();
  last_t_ = initial.t;
}

GuidanceCommand SuperTwistingGuidance::update(const GuidanceInput& in) {
  const TrackingErrors e = tracking_errors(in);
  const ReferenceSample& ref = in.reference;
  const double t = in.t;
  const double dt = t - last_t_;
  last_t_ = t;

  const Eigen::Vector4d& k = model_.stiffness;
  const Eigen::Vector4d& C = surface_.slopes();
  const Eigen::Vector3d beta_now = beta();

  const Eigen::Vector4d f = reduced_drift(e, ref, model_);  // eqs (9), (11), (13)
  const SlidingSurfaceSample surface = surface_.evaluate(e, t);
  Eigen::Vector4d u;
  for (int j = 0; j < 4; ++j) {
    const int g = kGroup[j];
    const double s = surface.s[j];
    s_[j] = s;
    const double twisting = alpha_[g] * std::sqrt(std::abs(s)) * sign(s) - v_[j];
    u[j] = -(C[j] * e.rate[j] + f[j] + surface.global_rate[j] + twisting) / k[j];
    // v̇ = −β sign(s), explicit Euler at the guidance rate; v enters the next command.
    v_[j] -= dt * beta_now[g] * sign(s);
  }

  // Shtessel et al. (2012): α grows while outside the boundary, decays back inside it.
  const double m[3] = {std::hypot(s_[0], s_[1]), std::abs(s_[2]), std::abs(s_[3])};
  const double threshold[3] = {params_.mu[0] * std::sqrt(2.0), params_.mu[1], params_.mu[2]};
  for (int g = 0; g < 3; ++g) {
    const double direction = m[g] > threshold[g] ? 1.0 : -1.0;
    alpha_[g] = std::clamp(alpha_[g] + dt * direction * params_.alpha_rate[g], params_.alpha_min[g],
                           params_.alpha_max[g]);
    alpha_peak_[g] = std::max(alpha_peak_[g], alpha_[g]);
  }

  GuidanceCommand cmd;
  cmd.position_g = u.head<3>();
  cmd.heading = u[3];
  return cmd;
}

const std::vector<SignalInfo>& SuperTwistingGuidance::signals() const { return signals_; }

SignalValues SuperTwistingGuidance::signal_values() const {
  SignalValues v;
  v.push(s_);
  v.push(alpha_);
  return v;
}

std::vector<std::pair<std::string, double>> SuperTwistingGuidance::statistics() const {
  return {{"alpha_peak.xy", alpha_peak_[0]},
          {"alpha_peak.z", alpha_peak_[1]},
          {"alpha_peak.heading", alpha_peak_[2]}};
}

}  // namespace wayguide
