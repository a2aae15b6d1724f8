#pragma once
/// @file
/// The reduced closed-loop model the guidance is designed on (eqs 6–7, docs/model.md §3):
/// per channel `q̈ = −k q − c q̇ + k (u + d)` with channels x, y, z (stiffness K3,ii, damping
/// K4,ii) and heading (K1,33, K2,33). The guidance holds its own copy of these gains, nominal or
/// identified from logs; they need not equal the plant's.

#include <Eigen/Core>
#include <string>

namespace wayguide {

/// Channel order used everywhere a 4-vector holds (x, y, z, heading).
enum Channel : int { kChannelX = 0, kChannelY = 1, kChannelZ = 2, kChannelHeading = 3 };

struct ReducedModelGains {
  Eigen::Vector4d stiffness{3.0, 3.0, 3.0, 3.0};  ///< (K3,11 K3,22 K3,33 K1,33), 1/s²
  Eigen::Vector4d damping{4.5, 4.5, 4.5, 4.5};    ///< (K4,11 K4,22 K4,33 K2,33), 1/s

  /// Throws std::invalid_argument naming the channel and the bad value.
  void validate() const;
};

/// eq. (6)/(7) for one channel: acceleration of a channel from its position `q`, rate `q_dot`
/// and input `u + d`. Templated so that Ceres Jets and autodiff scalars can flow through it.
template <typename T>
T reduced_channel_acceleration(const T& stiffness, const T& damping, const T& q, const T& q_dot,
                               const T& input) {
  return -stiffness * q - damping * q_dot + stiffness * input;
}

}  // namespace wayguide
