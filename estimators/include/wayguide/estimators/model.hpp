#pragma once
/// @file
/// The model structures the identification fits, per channel (x, y, z, heading), all extensions
/// of the paper's reduced closed-loop model (eqs 6–7, docs/model.md §3) `q̈ = −k q − c q̇ + k (u + d)`:
///
///   commanded acceleration  a_c = k (u_τ − q) − c q̇ + f_v u̇_τ + f_a ü_τ + k_i z,   ż = u_τ − q
///   without lag             q̈ = a_c
///   with a first-order lag  q̈ = a,   ȧ = (a_c − a) / τ_l
///
/// where `u_τ(t) = u(t − τ_d)` is the setpoint delayed by τ_d. The paper's structure has
/// f_v = f_a = k_i = 0; "feedforward" frees f_v and f_a (a PID with reference feed-forward has
/// c = f_v = K_D, f_a = 1); "feedforward-integral" also frees k_i. The lag stands for what the
/// attitude loop adds between the commanded and the actual acceleration, the delay for transport
/// and estimation delays. For the heading channel k = K1,33 and c = K2,33.

#include <array>
#include <cmath>
#include <string>

namespace wayguide::estimators {

enum class ModelStructure {
  Paper,                ///< eqs 6–7: position command only
  Feedforward,          ///< + setpoint velocity and acceleration feed-forward
  FeedforwardIntegral,  ///< + integral action
};
const char* to_string(ModelStructure structure);
/// "paper", "feedforward", "feedforward-integral"; throws std::invalid_argument otherwise.
ModelStructure parse_model_structure(const std::string& name);

struct ModelOptions {
  ModelStructure structure = ModelStructure::Paper;
  bool delay = false;  ///< fit an input delay τ_d
  bool lag = false;    ///< fit a first-order lag τ_l on the acceleration
};
/// "paper", "feedforward+delay", "feedforward-integral+delay+lag", ...
std::string describe(const ModelOptions& options);

/// Index of each parameter in the fixed-size parameter vector of a channel.
enum ParameterIndex : int {
  kStiffness = 0,                ///< k (K3,ii or K1,33), 1/s²
  kDamping = 1,                  ///< c (K4,ii or K2,33), 1/s
  kIntegral = 2,                 ///< k_i, 1/s³
  kVelocityFeedforward = 3,      ///< f_v, 1/s
  kAccelerationFeedforward = 4,  ///< f_a, dimensionless
  kDelay = 5,                    ///< τ_d, s
  kLag = 6,                      ///< τ_l, s
  kParameterCount = 7,
};
/// Names as written in model.yaml: stiffness, damping, integral, velocity_feedforward,
/// acceleration_feedforward, delay_s, lag_s.
const char* parameter_name(int index);

/// Index of each state of a channel: position, rate, integral of the error, lagged acceleration.
enum StateIndex : int { kQ = 0, kQDot = 1, kZ = 2, kA = 3, kStateCount = 4 };

using ParameterVector = std::array<double, kParameterCount>;

/// Which parameters a structure frees (the others are held at their neutral value: 0, except
/// the lag, which is unused).
std::array<bool, kParameterCount> free_parameters(const ModelOptions& options);
/// Which states a structure has (q and q̇ always; z with integral action; a with a lag).
std::array<bool, kStateCount> used_states(const ModelOptions& options);

/// The setpoint and its derivatives at one instant (already delayed).
template <typename T>
struct ChannelInput {
  T u;
  T u_dot;
  T u_ddot;
};

/// The state derivative of one channel (see the file comment). `p` is the parameter vector,
/// `x` the state, `in` the delayed setpoint, `lag` whether the lag state is used. Templated so
/// that Ceres Jets flow through it.
template <typename T, typename P>
void channel_derivative(const P* p, const T* x, const ChannelInput<T>& in, bool lag, T* dx) {
  const T commanded = p[kStiffness] * (in.u - x[kQ]) - p[kDamping] * x[kQDot] +
                      p[kVelocityFeedforward] * in.u_dot + p[kAccelerationFeedforward] * in.u_ddot +
                      p[kIntegral] * x[kZ];
  dx[kQ] = x[kQDot];
  dx[kZ] = in.u - x[kQ];
  if (lag) {
    dx[kQDot] = x[kA];
    dx[kA] = (commanded - x[kA]) / p[kLag];
  } else {
    dx[kQDot] = commanded;
    dx[kA] = T(0.0);
  }
}

}  // namespace wayguide::estimators
