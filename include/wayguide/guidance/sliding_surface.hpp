#pragma once
/// @file
/// The global sliding surface shared by the sliding-mode guidance laws (eqs 14–16, docs/model.md
/// §5). Per channel j ∈ {x, y, z, ψ}, with the tracking errors of tracking_errors.hpp,
///
///   σ_j = C_j x_{pos,j} + x_{rate,j},      s_j = σ_j − e^{−λ_g t} σ_j(0)   (s = σ without the
///   global term), and the term the laws add to cancel Ṗσ(0):  λ_g e^{−λ_g t} σ_j(0),
///
/// where g is the channel's group (x–y, z, ψ): the x and y channels share λ1, as they share one
/// switching gain.

#include <Eigen/Core>
#include <vector>

#include "wayguide/fields.hpp"
#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/tracking_errors.hpp"

namespace wayguide {

/// The surface's keys in a law's field list (wayguide/fields.hpp), for the parameter structs of
/// the laws built on it: members `C1` (x, y), `C2`, `C3` and `lambda` (x–y, z, ψ).
template <class Self, class Visitor>
void visit_surface_fields(Self& self, Visitor& v) {
  v.field({"C1", "1/s", "diag(C1): slopes of σ1 = C1 x1 + x2, eq. (14)", FieldRule::Positive},
          self.C1);
  v.field({"C2", "1/s", "slope of σ2 = C2 x3 + x4, eq. (15)", FieldRule::Positive}, self.C2);
  v.field({"C3", "1/s", "slope of σ3 = C3 x5 + x6, eq. (16)", FieldRule::Positive}, self.C3);
  v.field(
      {"lambda", "1/s", "λ1..3: decay rates of the global term e^{−λt} σ(0)", FieldRule::Positive},
      self.lambda);
}

/// The surface at one instant.
struct SlidingSurfaceSample {
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();  ///< σ, units of the rate errors
  Eigen::Vector4d s = Eigen::Vector4d::Zero();      ///< the sliding variables (s1x, s1y, s2, s3)
  /// λ e^{−λt} σ(0) per channel (−Ṗσ(0)); zero without the global term.
  Eigen::Vector4d global_rate = Eigen::Vector4d::Zero();
};

class GlobalSlidingSurface {
 public:
  /// How e^{−λt} is evaluated. The two give the same number up to the last bit; each law keeps
  /// the one its published flights were computed with, so that they stay bit-identical.
  enum class DecayEvaluation {
    Vectorised,  ///< one Eigen array exp over the three groups (the AGSMC family)
    PerChannel,  ///< std::exp per channel (the super-twisting law)
  };

  /// `slopes` = (C1x, C1y, C2, C3), 1/s; `lambda` = λ of (x–y, z, ψ), 1/s; `global` false: s = σ.
  GlobalSlidingSurface(const Eigen::Vector4d& slopes, const Eigen::Vector3d& lambda, bool global,
                       DecayEvaluation decay);

  /// Stores σ(0) from the errors at the start of the flight.
  void reset(const TrackingErrors& initial);

  /// σ, s and the global term at time `t` (s since the start of the flight). e^{−λt} follows
  /// from the previous call's by a factor e^{−λΔt} while calls come at a constant step Δt
  /// (exactly again every kAnchorCalls calls, and after a reset or a change of step): exp()'s
  /// number to within about 1e-12 relative (the rounding of the times and of the factors).
  SlidingSurfaceSample evaluate(const TrackingErrors& errors, double t) const;

  /// Calls between exact evaluations of e^{−λt}.
  static constexpr int kAnchorCalls = 256;

  const Eigen::Vector4d& slopes() const { return slopes_; }
  const Eigen::Vector4d& initial_sigma() const { return sigma0_; }

 private:
  Eigen::Vector4d slopes_;
  Eigen::Vector3d lambda_;
  bool global_;
  DecayEvaluation decay_;
  Eigen::Vector4d sigma0_ = Eigen::Vector4d::Zero();

  Eigen::Vector3d exact_decay(double t) const;
  // e^{−λt} at the last call, and the factor of its step (a cache of the flight in progress).
  mutable double last_t_ = -1.0;
  mutable double last_step_ = 0.0;
  mutable int calls_since_anchor_ = 0;
  mutable Eigen::Vector3d last_decay_ = Eigen::Vector3d::Ones();
  mutable Eigen::Vector3d step_factor_ = Eigen::Vector3d::Ones();
};

/// The signals a law on this surface logs for it: s1_x, s1_y, s2, s3 (in that order).
std::vector<SignalInfo> sliding_variable_signals();

}  // namespace wayguide
