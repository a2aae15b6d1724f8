#pragma once
/// @file
/// Adaptive super-twisting guidance: the continuous second-order sliding mode the paper names as
/// its future work (§5), on the same sliding variables as the AGSMC (eqs 14–16, docs/model.md §5) and the
/// gain adaptation of Shtessel, Taleb and Plestan (Automatica 48, 2012).
///
/// Per channel j ∈ {x, y, z, ψ}, with σ̇_j = C_j x_{2,j} + f_{2,j} + k_j u_j + k_j d_j (the reduced
/// model, eqs 8–13) and s_j = σ_j − e^{−λ t} σ_j(0) (eq. 14 when `global`, else s = σ):
///
///   u_j = −k_j⁻¹ ( C_j x_{2,j} + f_{2,j} + λ e^{−λt} σ_j(0) + α |s_j|^{1/2} sign(s_j) − v_j ),
///   v̇_j = −β sign(s_j),
///
/// so that ṡ_j = −α |s_j|^{1/2} sign(s_j) + v_j + k_j d_j: the super-twisting algorithm, which
/// reaches s = ṡ = 0 in finite time for any disturbance whose rate is bounded, while the command
/// stays continuous (the discontinuity is integrated in v). Gains adapt as
///
///   α̇ = +ω_α  if |s| > μ (the x–y pair uses ‖s1‖ > μ1√2, as eq. 23),
///   α̇ = −ω_α  otherwise, with α kept in [α_min, α_max],        β = 2 ε_β α + λ_β + 4 ε_β²,
///
/// which is Shtessel et al.'s law with ω_α = ω1 √(γ1/2) folded into one rate. The x and y
/// channels share one α (as the AGSMC shares κ1).

#include "wayguide/fields.hpp"
#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/guidance/sliding_surface.hpp"

namespace wayguide {

/// Three-vectors are per channel group (x–y, z, ψ), as in AgsmcParams.
struct SuperTwistingParams {
  Eigen::Vector2d C1{1.0, 1.0};           ///< diag(C1), 1/s
  double C2 = 1.0;                        ///< 1/s
  double C3 = 1.0;                        ///< 1/s
  Eigen::Vector3d lambda{1.0, 1.0, 1.0};  ///< λ of the global term, 1/s
  bool global = true;                     ///< false: s = σ
  /// α(0), in units of ṡ/|s|^{1/2}: m^{1/2} s^{-3/2} (x, y, z), rad^{1/2} s^{-3/2} (ψ)
  Eigen::Vector3d alpha0{1.0, 1.0, 1.0};
  Eigen::Vector3d alpha_min{0.2, 0.2, 0.2};  ///< floor of α (> 0)
  /// Ceiling of α. Shtessel et al. assume a bounded gain; without a ceiling the chattering that
  /// the attitude loop and the sampling add keeps |s| > μ and α runs away (docs/campaigns.md).
  Eigen::Vector3d alpha_max{2.0, 2.0, 2.0};
  Eigen::Vector3d alpha_rate{0.5, 0.5, 0.5};       ///< ω_α, units of α per s (0 freezes α)
  Eigen::Vector3d mu{0.01, 0.01, 0.01};            ///< boundary of the adaptation, units of s
  Eigen::Vector3d beta_epsilon{0.05, 0.05, 0.05};  ///< ε_β of β = 2 ε_β α + λ_β + 4 ε_β²
  Eigen::Vector3d beta_offset{0.0, 0.0, 0.0};      ///< λ_β, units of ṡ per s

  /// The fields, once (wayguide/fields.hpp), from which validate(), the scenario reader and the
  /// table in docs/scenarios.md follow, in the order the reader reads them. alpha0 and
  /// alpha_max have no rule of their own: alpha_min ≤ alpha0 ≤ alpha_max ties them to
  /// alpha_min, which validate() checks by hand.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    static const char* const kAlpha = "m^{1/2} s^{-3/2} (ψ: rad^{1/2} s^{-3/2})";
    visit_surface_fields(self, v);
    v.field({"global", "", "false: s = σ, no global term"}, self.global);
    v.field({"alpha0", kAlpha, "α(0), in [alpha_min, alpha_max]"}, self.alpha0);
    v.field({"alpha_min", kAlpha, "floor of α", FieldRule::Positive}, self.alpha_min);
    v.field({"alpha_max", kAlpha, "ceiling of α, >= alpha_min (docs/campaigns.md says why)"},
            self.alpha_max);
    v.field({"alpha_rate", "α per s", "ω_α: α grows or shrinks at this rate; 0 freezes α",
             FieldRule::NonNegative},
            self.alpha_rate);
    v.field(
        {"mu", "m/s (ψ: rad/s)",
         "μ: α grows while s is outside ±μ (x–y: ‖s1‖ > μ1√2), else shrinks", FieldRule::Positive},
        self.mu);
    v.field({"beta_epsilon", "", "ε_β of β = 2 ε_β α + λ_β + 4 ε_β²", FieldRule::Positive},
            self.beta_epsilon);
    v.field({"beta_offset", "m/s³ (ψ: rad/s³)", "λ_β of β = 2 ε_β α + λ_β + 4 ε_β²",
             FieldRule::NonNegative},
            self.beta_offset);
  }

  /// Throws std::invalid_argument naming the parameter and the bad value
  /// ("super_twisting.mu[2] must be > 0, got 0").
  void validate() const;
};

class SuperTwistingGuidance final : public Guidance {
 public:
  /// The name it is registered and logged under (the only place the name is spelled).
  static constexpr const char* kName = "super_twisting";

  SuperTwistingGuidance(const SuperTwistingParams& params, const ReducedModelGains& model,
                        std::string name = kName);

  void reset(const GuidanceInput& initial) override;
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return name_; }
  /// s1_x, s1_y, s2, s3 (the sliding variables) and alpha_xy, alpha_z, alpha_psi (the adapted
  /// α of each channel, capped at alpha_max).
  const std::vector<SignalInfo>& signals() const override;
  SignalValues signal_values() const override;
  /// "alpha_peak.{xy,z,heading}": the largest α of the flight.
  std::vector<std::pair<std::string, double>> statistics() const override;

  const Eigen::Vector3d& alpha() const { return alpha_; }
  Eigen::Vector3d beta() const;

 private:
  SuperTwistingParams params_;
  ReducedModelGains model_;
  std::string name_;
  GlobalSlidingSurface surface_;
  std::vector<SignalInfo> signals_;
  Eigen::Vector4d v_ = Eigen::Vector4d::Zero();  ///< integral terms v_j
  Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_peak_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d s_ = Eigen::Vector4d::Zero();
  double last_t_ = 0.0;
};

}  // namespace wayguide
