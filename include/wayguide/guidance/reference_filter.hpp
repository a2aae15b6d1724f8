#pragma once
/// @file
/// The reference η that the guidance tracks (docs/model.md §4).
///
/// Without limits (the paper's), it is the third-order filter of the active target, per channel
/// `η''' = p³ (w − η) − 3p² η̇ − 3p η̈` (triple pole at −p), which gives η, η̇ and η̈ exactly.
///
/// With limits (`max_speed`, `max_acceleration`, `max_jerk`), the position channels follow a
/// time-parameterised trajectory instead: each leg goes from rest at one target to rest at the
/// next along the straight line between them, with the jerk-limited ("S-curve") speed profile
/// that never exceeds the leg's speed, the acceleration or the jerk bound (every derivative is
/// that of one piecewise-cubic position, so η̇ and η̈ are η's exact derivatives). A target that
/// changes during a leg is taken up when the leg ends. The heading stays on the filter.

#include <Eigen/Core>
#include <array>
#include <limits>

#include "wayguide/fields.hpp"

namespace wayguide {

/// η and its first two derivatives for the four channels (x, y, z, heading).
struct ReferenceSample {
  Eigen::Vector4d eta = Eigen::Vector4d::Zero();       ///< m, m, m, rad
  Eigen::Vector4d eta_dot = Eigen::Vector4d::Zero();   ///< m/s, rad/s
  Eigen::Vector4d eta_ddot = Eigen::Vector4d::Zero();  ///< m/s², rad/s²
};

struct ReferenceFilterParams {
  double pole = 1.0;  ///< p, rad/s (> 0)
  /// Limits of the position reference, ‖η̇_{1:3}‖, ‖η̈_{1:3}‖, ‖η⃛_{1:3}‖: m/s, m/s², m/s³.
  /// All infinite (the default, the paper's filter) or all finite and > 0.
  double max_speed = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  double max_jerk = std::numeric_limits<double>::infinity();

  /// The fields, once (wayguide/fields.hpp), from which validate(), the scenario reader and the
  /// table in docs/scenarios.md follow. The pole only: the limits are infinite unless given and
  /// are given together, which no FieldRule says, so validate() and the scenario reader check
  /// them by hand.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"pole", "rad/s", "p: the reference filter's triple pole", FieldRule::Positive},
            self.pole);
  }

  bool limited() const;
  /// Throws std::invalid_argument naming the key (reference.pole, reference.max_speed, ...).
  void validate() const;
};

/// A rest-to-rest motion over `distance` m along a line with piecewise-constant jerk: at most
/// seven phases (jerk +J, 0, −J, cruise, −J, 0, +J). Exposed for tests.
class JerkLimitedProfile {
 public:
  JerkLimitedProfile() = default;
  /// Throws std::invalid_argument for a negative distance or a limit that is not > 0.
  JerkLimitedProfile(double distance, double max_speed, double max_acceleration, double max_jerk);

  struct State {
    double s = 0.0;  ///< m along the line
    double v = 0.0;  ///< m/s
    double a = 0.0;  ///< m/s²
  };
  /// The state `t` s after the start (clamped to [0, duration()]).
  State at(double t) const;
  double duration() const { return duration_; }
  double distance() const { return distance_; }
  double peak_speed() const { return peak_speed_; }

 private:
  std::array<double, 7> length_{};  ///< s, each phase
  std::array<double, 7> jerk_{};    ///< m/s³, each phase
  std::array<State, 8> start_{};    ///< the state at the start of each phase (and the end)
  double duration_ = 0.0;
  double distance_ = 0.0;
  double peak_speed_ = 0.0;
};

class ReferenceFilter {
 public:
  explicit ReferenceFilter(const ReferenceFilterParams& params = {});

  /// At rest at `initial`.
  void reset(const Eigen::Vector4d& initial);

  /// Advances by `dt` (s) with the target `w` held over the step: without limits, an exact
  /// zero-order-hold discretisation of the filter (the matrix exponential is cached for the last
  /// `dt`); with limits, the leg towards `w` at `leg_speed` m/s (NaN or above max_speed: at
  /// max_speed) once the current leg has ended.
  void step(const Eigen::Vector4d& target, double dt,
            double leg_speed = std::numeric_limits<double>::quiet_NaN());

  const ReferenceSample& sample() const { return sample_; }
  const ReferenceFilterParams& params() const { return params_; }

 private:
  void discretise(double dt);
  void step_filter(ReferenceSample& state, const Eigen::Vector4d& target, double dt);
  void start_leg(const Eigen::Vector3d& goal, double leg_speed);

  ReferenceFilterParams params_;
  ReferenceSample sample_;
  double cached_dt_ = -1.0;
  Eigen::Matrix3d phi_;    ///< exp(A dt)
  Eigen::Vector3d gamma_;  ///< ∫ exp(A s) ds B over the step

  // The limited reference: the heading's filter state and the current leg.
  ReferenceSample heading_state_;
  bool in_leg_ = false;
  Eigen::Vector3d leg_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d leg_goal_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d leg_direction_ = Eigen::Vector3d::Zero();
  JerkLimitedProfile leg_;
  double leg_time_ = 0.0;
  bool has_pending_ = false;
  Eigen::Vector3d pending_goal_ = Eigen::Vector3d::Zero();
  double pending_speed_ = 0.0;
};

}  // namespace wayguide
