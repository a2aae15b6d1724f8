#pragma once
/// @file
/// Adaptive global sliding-mode guidance (the paper's §3, eqs 14–25, docs/model.md §5).
///
/// Errors are actual minus reference: x1 = r_{1:2} − η_{1:2}, x2 = ṙ_{1:2} − η̇_{1:2},
/// x3 = r3 − η3, x4 = ṙ3 − η̇3, x5 = ψ − η4, x6 = ψ̇ − η̇4. Sliding variables
/// s = σ − e^{−λt} σ(0) with σ1 = C1 x1 + x2, σ2 = C2 x3 + x4, σ3 = C3 x5 + x6 (eqs 14–16).
/// Laws (20)–(22): u_{1:2} quasi-sliding with sat, u3 and u4 switching with sign; switching gains
/// adapted monotonically (23)–(25). The same class, through its options, is also the conventional
/// adaptive SMC (no global term), the fixed-gain SMC (no adaptation), the unit-vector variant and
/// the adaptations whose gain can come down or is bounded (docs/guidance.md): the
/// increase/decrease law of Plestan et al. (2010), a leakage (σ-modification) term and a ceiling
/// from the inner loop's stability limit (switching_gain_limit.hpp).

#include <limits>
#include <string>

#include "wayguide/fields.hpp"
#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/guidance/sliding_surface.hpp"
#include "wayguide/guidance/tracking_errors.hpp"

namespace wayguide {

/// How the x–y channel saturates its sliding variable.
enum class SaturationMode {
  Componentwise,  ///< sat_i = s_i/ε inside |s_i| ≤ ε, sign(s_i) outside; adapts while ‖s1‖ > ε√2
  UnitVector,  ///< s / max(‖s‖, ε); adapts while ‖s1‖ > ε
};

/// How the switching gains adapt; ‖s‖ > ε below means outside the adaptation's dead zone (ε√2 for
/// the componentwise x–y channel), and every law keeps κ ≤ κ_max.
enum class Adaptation {
  Monotonic,  ///< κ̇ = γ‖s‖ outside the dead zone, 0 inside: the paper's eqs (23)–(25)
  /// κ̇ = γ‖s‖ sign(‖s‖ − ε) while κ > κ_min (Plestan, Shtessel, Brégeault and Poznyak 2010):
  /// the gain comes down inside the boundary layer, never below κ_min.
  IncreaseDecrease,
  /// κ̇ = γ‖s‖·[‖s‖ > ε] − ℓ (κ − κ_min): σ-modification (Ioannou and Kokotović 1983), the gain
  /// relaxes towards κ_min at the rate ℓ.
  Leakage,
};

struct AgsmcParams {
  Eigen::Vector2d C1{1.0, 1.0};                 ///< diag(C1), 1/s
  double C2 = 1.0;                              ///< 1/s
  double C3 = 1.0;                              ///< 1/s
  Eigen::Vector3d lambda{1.0, 1.0, 1.0};        ///< λ1..3 of the global term, 1/s
  Eigen::Vector3d gamma{1.0, 1.0, 1.0};         ///< adaptation rates γ1..3 (0 freezes κ)
  Eigen::Vector3d kappa0{0.0, 0.0, 0.0};        ///< κ(0) (m/s², m/s², rad/s²)
  Eigen::Vector3d epsilon{0.081, 0.006, 0.01};  ///< boundary layers ε1..3
  SaturationMode saturation = SaturationMode::Componentwise;
  bool global = true;  ///< false: s = σ (conventional adaptive SMC, Huang et al. 2008)
  Adaptation adaptation = Adaptation::Monotonic;
  Eigen::Vector3d kappa_min{0.0, 0.0, 0.0};  ///< κ_min, the floor of the decreasing laws
  Eigen::Vector3d leakage{0.2, 0.2, 0.2};    ///< ℓ of `Adaptation::Leakage`, 1/s
  Eigen::Vector3d kappa_max{0.0, 0.0, 0.0};  ///< κ_max, the ceiling of every adaptation; 0: none
  /// κ1's ceiling as a fraction of the stability limit the law is built with (0: none).
  double kappa1_ceiling = 0.0;

  /// The fields, once (wayguide/fields.hpp), from which validate(), the scenario reader and the
  /// table in docs/scenarios.md follow, in the order the reader reads them. The reader's
  /// `known_bound` and `kappa0_from_rho` are not fields: they compute `kappa0` from a disturbance
  /// bound and the guidance context, so the reader keeps them by hand (the keys of
  /// `known_bound` are the field list of KnownDisturbanceBound).
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    static const FieldChoices<SaturationMode> saturation_modes = {
        {"componentwise", SaturationMode::Componentwise},
        {"unit_vector", SaturationMode::UnitVector}};
    static const FieldChoices<Adaptation> adaptations = {
        {"monotonic", Adaptation::Monotonic},
        {"increase_decrease", Adaptation::IncreaseDecrease},
        {"leakage", Adaptation::Leakage}};
    visit_surface_fields(self, v);
    v.field({"gamma", "1/s", "γ1..3: adaptation rates of κ, eqs (23)–(25); 0 freezes κ",
             FieldRule::NonNegative},
            self.gamma);
    v.field({"kappa0", "m/s², m/s², rad/s²", "κ(0): the switching gains at the start",
             FieldRule::NonNegative},
            self.kappa0);
    v.field({"epsilon", "m/s, m/s, rad/s",
             "ε1..3: boundary layers of sat and of the adaptation, eqs (20), (23)–(25)",
             FieldRule::Positive},
            self.epsilon);
    v.choice({"saturation", "",
              "the x–y term of eq. (20): `componentwise`: sat(s1_i, ε1) per axis; "
              "`unit_vector`: s1/max(‖s1‖, ε1)"},
             self.saturation, saturation_modes);
    v.field({"global", "", "false: s = σ, no global term (conventional adaptive SMC)"},
            self.global);
    v.choice({"adaptation", "",
              "how κ adapts: `monotonic` (eqs (23)–(25), never decreases), `increase_decrease` "
              "(Plestan et al. 2010: decreases inside the boundary layer) or `leakage` "
              "(σ-modification: −ℓ(κ − κ_min) added)"},
             self.adaptation, adaptations);
    v.field({"kappa_min", "m/s², m/s², rad/s²",
             "κ_min: the floor `increase_decrease` and `leakage` bring κ down to",
             FieldRule::NonNegative},
            self.kappa_min);
    v.field({"leakage", "1/s", "ℓ: the rate at which `leakage` brings κ back to κ_min",
             FieldRule::NonNegative},
            self.leakage);
    v.field({"kappa_max", "m/s², m/s², rad/s²",
             "κ_max: the ceiling of κ under every adaptation; 0: none", FieldRule::NonNegative},
            self.kappa_max);
    v.field({"kappa1_ceiling", "",
             "κ1's ceiling as a fraction of the inner loops' stability limit ε1 g* "
             "(docs/guidance.md); 0: none",
             FieldRule::NonNegative},
            self.kappa1_ceiling);
  }

  /// Throws std::invalid_argument naming the parameter and the bad value ("agsmc.gamma[1] must
  /// be >= 0, got -1"), and where κ(0) or κ_min lies above a ceiling κ_max.
  void validate() const;
};

/// A known bound on the disturbance, from which the fixed-gain SMC (`smc_fixed`) takes its
/// κ(0) (docs/campaigns.md): a force F on each ground axis and a torque τ on each body axis bound
/// σ̇ by ‖(F, F)‖/m in x–y, F/m in z and τ/J33 in heading; κ(0) is that times a margin. The
/// reader of guidance.<law>.known_bound is its field list and applies its rules; nothing else
/// holds one, so it has no validate().
struct KnownDisturbanceBound {
  double force = 0.2;         ///< F, N per ground axis
  double torque = 0.01;       ///< τ, N m per body axis
  double yaw_inertia = 0.03;  ///< J33, kg m²
  double margin = 1.2;        ///< κ(0) over the bound

  /// The fields, once (wayguide/fields.hpp), from which the reader and the table in
  /// docs/scenarios.md follow, in the order the reader reads them.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"force", "N", "F: bound of the force on each ground axis", FieldRule::NonNegative},
            self.force);
    v.field({"torque", "N m", "τ: bound of the torque on each body axis", FieldRule::NonNegative},
            self.torque);
    v.field({"yaw_inertia", "kg m²", "J33, that turns τ into a bound on σ̇3", FieldRule::Positive},
            self.yaw_inertia);
    v.field({"margin", "", "κ(0) = margin (√2 F/m, F/m, τ/J33)", FieldRule::Positive}, self.margin);
  }
};

class AgsmcGuidance final : public Guidance {
 public:
  /// The name it is registered and logged under (the only place the name is spelled).
  static constexpr const char* kName = "agsmc";

  /// `kappa1_limit` (m/s²): the x–y switching gain past which the inner loops lose stability
  /// (ε1 times lateral_switching_gain_limit); a lost flight's reason says when κ1 passed it, and
  /// `params.kappa1_ceiling` > 0 caps κ1 at that fraction of it.
  AgsmcGuidance(const AgsmcParams& params, const ReducedModelGains& model, std::string name = kName,
                double kappa1_limit = std::numeric_limits<double>::infinity());

  void reset(const GuidanceInput& initial) override;
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return name_; }
  /// s1_x, s1_y, s2, s3 (the sliding variables) and kappa1..3 (the switching gains, with their
  /// ceilings where the law has any).
  const std::vector<SignalInfo>& signals() const override;
  SignalValues signal_values() const override;
  /// Where κ1 passed its stability limit: the value, the limit and the time.
  std::string loss_mechanism() const override;

  const Eigen::Vector3d& switching_gain() const { return kappa_; }
  /// (s1x, s1y, s2, s3) of the last update.
  const Eigen::Vector4d& sliding_variables() const { return s_; }
  const AgsmcParams& params() const { return params_; }

 private:
  struct Errors {
    Eigen::Vector2d x1, x2;
    double x3, x4, x5, x6;
  };
  static Errors errors(const TrackingErrors& tracking);

  AgsmcParams params_;
  ReducedModelGains model_;
  std::string name_;
  GlobalSlidingSurface surface_;
  Eigen::Vector3d kappa_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d s_ = Eigen::Vector4d::Zero();
  double last_t_ = 0.0;
  double kappa1_limit_;
  Eigen::Vector3d ceiling_;                 ///< ceilings(params_, kappa1_limit_)
  std::vector<SignalInfo> capped_signals_;  ///< signals() with the ceilings; empty without any
  double limit_passed_t_ = -1.0;            ///< when κ1 first passed kappa1_limit_ (< 0: never)

  void adapt(double dt, double n1, double adapt1_threshold, double s2, double s3);
  /// The ceilings in force: kappa_max, 0 read as none, and κ1's from kappa1_ceiling.
  static Eigen::Vector3d ceilings(const AgsmcParams& params, double kappa1_limit);
};

/// The paper's unsupervised guidance (Fig. 4 baseline): r̄ = η_{1:3}, ψ̄ = η4.
class UnsupervisedGuidance final : public Guidance {
 public:
  /// The name it is registered and logged under (the only place the name is spelled).
  static constexpr const char* kName = "unsupervised";

  void reset(const GuidanceInput& /*initial*/) override {}
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return kName; }
};

}  // namespace wayguide
