#pragma once
/// @file
/// The third-order reference filter of docs/model.md §4: per channel
/// `η''' = p³ (w − η) − 3p² η̇ − 3p η̈` (triple pole at −p), which gives η, η̇ and η̈ exactly.

#include <Eigen/Core>

namespace wayguide {

/// η and its first two derivatives for the four channels (x, y, z, heading).
struct ReferenceSample {
  Eigen::Vector4d eta = Eigen::Vector4d::Zero();       ///< m, m, m, rad
  Eigen::Vector4d eta_dot = Eigen::Vector4d::Zero();   ///< m/s, rad/s
  Eigen::Vector4d eta_ddot = Eigen::Vector4d::Zero();  ///< m/s², rad/s²
};

struct ReferenceFilterParams {
  double pole = 1.0;  ///< p, rad/s (> 0)
  void validate() const;
};

class ReferenceFilter {
 public:
  explicit ReferenceFilter(const ReferenceFilterParams& params = {});

  /// At rest at `initial`.
  void reset(const Eigen::Vector4d& initial);

  /// Advances by `dt` (s) with the target `w` held over the step: an exact zero-order-hold
  /// discretisation (the matrix exponential is cached for the last `dt`).
  void step(const Eigen::Vector4d& target, double dt);

  const ReferenceSample& sample() const { return sample_; }
  const ReferenceFilterParams& params() const { return params_; }

 private:
  void discretise(double dt);

  ReferenceFilterParams params_;
  ReferenceSample sample_;
  double cached_dt_ = -1.0;
  Eigen::Matrix3d phi_;    ///< exp(A dt)
  Eigen::Vector3d gamma_;  ///< ∫ exp(A s) ds B over the step
};

}  // namespace wayguide
