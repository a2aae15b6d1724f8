#include "wayguide/math/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace wayguide {

Matrix3 skew(const Vector3& v) {
  Matrix3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

Matrix3 frame_rotation1(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 m;
  m << 1.0, 0.0, 0.0,  //
      0.0, c, s,       //
      0.0, -s, c;
  return m;
}

Matrix3 frame_rotation2(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 m;
  m << c, 0.0, -s,    //
      0.0, 1.0, 0.0,  //
      s, 0.0, c;
  return m;
}

Matrix3 frame_rotation3(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 m;
  m << c, s, 0.0,  //
      -s, c, 0.0,  //
      0.0, 0.0, 1.0;
  return m;
}

Matrix3 dcm_from_angles123(const Vector3& alpha) {
  // Expanded product R3(α3) R2(α2) R1(α1): cheaper than three matrix products on the hot path.
  const double c1 = std::cos(alpha.x()), s1 = std::sin(alpha.x());
  const double c2 = std::cos(alpha.y()), s2 = std::sin(alpha.y());
  const double c3 = std::cos(alpha.z()), s3 = std::sin(alpha.z());
  Matrix3 d;
  d << c3 * c2, c3 * s2 * s1 + s3 * c1, -c3 * s2 * c1 + s3 * s1,  //
      -s3 * c2, -s3 * s2 * s1 + c3 * c1, s3 * s2 * c1 + c3 * s1,  //
      s2, -c2 * s1, c2 * c1;
  return d;
}

Vector3 angles123_from_dcm(const Matrix3& d) {
  return {std::atan2(-d(2, 1), d(2, 2)), std::asin(std::clamp(d(2, 0), -1.0, 1.0)),
          std::atan2(-d(1, 0), d(0, 0))};
}

Vector3 angle123_rates(const Vector3& alpha, const Vector3& w_b) {
  const double c2 = std::cos(alpha.y()), s2 = std::sin(alpha.y());
  const double c3 = std::cos(alpha.z()), s3 = std::sin(alpha.z());
  const double a1 = (c3 * w_b.x() - s3 * w_b.y()) / c2;
  const double a2 = s3 * w_b.x() + c3 * w_b.y();
  const double a3 = w_b.z() - s2 * a1;
  return {a1, a2, a3};
}

double wrap_angle(double angle) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kTwoPi = 2.0 * kPi;
  double a = angle + kPi;
  // fmod is exact and returns its argument unchanged inside (0, 2π), and 2π maps to 0 and back to
  // 2π below: an angle already in range (nearly every call) skips it, with the same result.
  if (a > 0.0 && a <= kTwoPi) return a - kPi;
  a = std::fmod(a, kTwoPi);
  if (a <= 0.0) a += kTwoPi;  // fmod keeps the sign of the dividend; map to (0, 2π]
  return a - kPi;
}

Matrix3 reorthonormalize(const Matrix3& d) {
  return 0.5 * d * (3.0 * Matrix3::Identity() - d.transpose() * d);
}

}  // namespace wayguide
