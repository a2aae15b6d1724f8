#pragma once
/// @file
/// Attitude kinematics in the paper's conventions (docs/model.md §2, docs/conventions.md).
///
/// `D = D^{b/g}` maps ground coordinates to body coordinates (`r_b = D r_g`). The 1-2-3 angles
/// `α = (α1, α2, α3)` parameterise `D = R3(α3) R2(α2) R1(α1)` with the elementary *frame*
/// rotations `R1, R2, R3`. All angles in rad.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wayguide {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Vector4 = Eigen::Vector4d;

/// `[v×]`, the skew-symmetric matrix with `[v×] u = v × u`.
Matrix3 skew(const Vector3& v);

/// Elementary frame rotations about the first, second and third axis (docs/model.md §2).
Matrix3 frame_rotation1(double angle);
Matrix3 frame_rotation2(double angle);
Matrix3 frame_rotation3(double angle);

/// `D = R3(α3) R2(α2) R1(α1)`.
Matrix3 dcm_from_angles123(const Vector3& alpha);

/// 1-2-3 angles of a rotation matrix: `α1 = atan2(−D32, D33)`, `α2 = asin(D31)`,
/// `α3 = atan2(−D21, D11)`. `α2` is clamped to [−π/2, π/2] against round-off.
Vector3 angles123_from_dcm(const Matrix3& dcm);

/// Rates of the 1-2-3 angles from the body angular velocity `ω_b` (rad/s):
/// `ω_b = R3 R2 e1 α̇1 + R3 e2 α̇2 + e3 α̇3`. Singular at `α2 = ±π/2`.
Vector3 angle123_rates(const Vector3& alpha, const Vector3& w_b);

/// Wraps an angle to (−π, π].
double wrap_angle(double angle);

/// One Newton step of the polar decomposition, `D ← D (3I − DᵀD)/2`: it brings a matrix that is
/// close to SO(3) back onto it with quadratic convergence, and costs two 3×3 products.
Matrix3 reorthonormalize(const Matrix3& dcm);

}  // namespace wayguide
