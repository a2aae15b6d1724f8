#pragma once
// The per-channel fits of identify() (estimators/src only): the equation error for the initial
// guess and the disturbance model's lines, the output error with Ceres, and the channel's
// simulation they share.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "channel_signals.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/math/rk4.hpp"

namespace wayguide::estimators::detail {

/// The Newey–West sum Σ_{|l| ≤ L} (1 − |l|/(L + 1)) Σ_t w_t w_{t−l}ᵀ (Bartlett kernel, bandwidth
/// L ≥ 0) of the samples' influences `w`, in O(n) outer products rather than O(n L).
Eigen::Matrix<double, kParameterCount, kParameterCount> newey_west(
    const std::vector<Eigen::Matrix<double, kParameterCount, 1>>& w, int bandwidth);

/// The disturbance model `[a, a_1, b_1, ω_1, …]` at `tau` s after the record's start:
/// `a + Σ a_j sin(ω_j τ) + b_j cos(ω_j τ)`.
template <typename T>
T disturbance_at(const T* w, int sinusoids, const T& tau) {
  using std::cos;
  using std::sin;
  T out = w[0];
  for (int j = 0; j < sinusoids; ++j) {
    const T* line = w + 1 + 3 * j;
    out += line[0] * sin(line[2] * tau) + line[1] * cos(line[2] * tau);
  }
  return out;
}

/// RK4 (the core's rk4_step) over samples [b, e) from `x0`; writes q at each sample into `q_out`
/// (e − b values). With `disturbance` (IdentifyOptions::disturbance_sinusoids lines), `k d(τ)`
/// acts on the acceleration (through the lag, when there is one), at τ = `tau0` + t − t(0) of
/// the record (`tau0` = 0: the disturbance model's time origin is this record's start).
template <typename T>
void simulate_segment(const T* p, const T* x0, const ChannelData& d, Eigen::Index b, Eigen::Index e,
                      bool lag, T* q_out, const T* disturbance = nullptr, int sinusoids = 0,
                      double tau0 = 0.0) {
  using State = std::array<T, kStateCount>;
  State x;
  for (int i = 0; i < kStateCount; ++i) x[i] = x0[i];
  const T delay_steps = p[kDelay] / d.dt;
  const bool delay_varies = has_derivative(delay_steps);
  const T h = T(d.dt);
  const auto advance = [](const State& s, const State& k, const T& a) {
    State out;
    for (int i = 0; i < kStateCount; ++i) out[i] = s[i] + a * k[i];
    return out;
  };
  const auto weighted_sum = [](const State& k1, const State& k2, const State& k3, const State& k4) {
    State out;
    for (int i = 0; i < kStateCount; ++i) out[i] = k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i];
    return out;
  };
  q_out[0] = x[kQ];
  // k d at the step's nodes; the end of one step is the start of the next, so each step
  // evaluates the lines' sines twice, not at each of its four stages.
  T kd[3] = {T(0.0), T(0.0), T(0.0)};
  const auto kd_at = [&](Eigen::Index k, int node) {
    const double tau = tau0 + d.t(k) - d.t(0) + 0.5 * node * d.dt;
    return p[kStiffness] * disturbance_at(disturbance, sinusoids, T(tau));
  };
  if (disturbance != nullptr && b + 1 < e) kd[2] = kd_at(b, 0);
  for (Eigen::Index k = b; k + 1 < e; ++k) {
    if (disturbance != nullptr) {
      kd[0] = kd[2];
      kd[1] = kd_at(k, 1);
      kd[2] = kd_at(k, 2);
    }
    // The setpoint at the stages' nodes 0, ½, ½, 1 of the step; in doubles where the delay has
    // no derivative (a structure without one, or a pass of the autodiff that does not take it).
    ChannelInput<T> in[3];
    if (delay_varies) {
      const T s0 = T(static_cast<double>(k)) - delay_steps;
      in[0] = input_at(d, s0);
      in[1] = input_at(d, T(s0 + 0.5));
      in[2] = input_at(d, T(s0 + 1.0));
    } else {
      const double s0 = static_cast<double>(k) - scalar(delay_steps);
      for (int node = 0; node < 3; ++node) {
        const ChannelInput<double> v = input_at(d, s0 + 0.5 * node);
        in[node] = {T(v.u), T(v.u_dot), T(v.u_ddot)};
      }
    }
    const auto f = [&](int stage, const State& xs) {
      State dx;
      const int node = (stage + 1) / 2;  // the stage's node: 0, ½, ½, 1 of the step
      channel_derivative(p, xs.data(), in[node], lag, dx.data());
      if (disturbance != nullptr) {
        if (lag) dx[kA] += kd[node] / p[kLag];
        else dx[kQDot] += kd[node];
      }
      return dx;
    };
    x = rk4_step(x, h, f, advance, weighted_sum);
    q_out[k + 1 - b] = x[kQ];
  }
}

struct EquationErrorFit {
  ParameterVector p{};
  double integral_bias = 0.0;  ///< k_i z(0), when the structure has integral action
  double cost = std::numeric_limits<double>::infinity();
};

/// The equation error's regressors of the structure at delay `tau_d`, rows [trim, n − trim):
/// columns k, c, (k_i, bias), (f_v, f_a).
Eigen::MatrixXd equation_error_regressors(const ChannelData& d, const ModelOptions& m,
                                          const IdentifyOptions& o, double tau_d,
                                          Eigen::Index trim);
/// Least squares of q̈ (+ τ_l q⃛) on the structure's regressors, grid over delay and lag.
EquationErrorFit equation_error(const ChannelData& d, const ModelOptions& m,
                                const IdentifyOptions& o);

/// The range parameter `i` is fitted in.
struct Bounds {
  double lower;
  double upper;
};
Bounds parameter_bounds(int i, const IdentifyOptions& o);

/// A fitted disturbance model as simulate_segment() takes it: `[a, a_1, b_1, ω_1, …]`, and the
/// τ of a record starting at `t0` (τ = 0 at the model's time origin).
struct DisturbanceLines {
  std::vector<double> lines;
  int sinusoids = 0;
  double tau0 = 0.0;
};
DisturbanceLines disturbance_lines_of(const DisturbanceModel& model, double t0);

/// Estimates the initial state of a free run over the whole record, parameters fixed (and the
/// disturbance model, when given, acting).
std::array<double, kStateCount> estimate_initial_state(
    const ChannelData& d, const ParameterVector& p, const ModelOptions& m, double z0_guess,
    const DisturbanceLines* disturbance = nullptr);

/// The output-error fit of one channel. With `disturbance` (`[a, a_1, b_1, ω_1, …]`, the start
/// of the disturbance model), the model's parameters are fitted with the gains, each ω_j within
/// half the record's resolution, π/T, of its start (so that two lines never merge). Throws
/// IdentificationError when the log does not determine the channel; `z0_out` receives the
/// integral state at the start.
ChannelFit fit_channel(const ChannelData& d, int c, const IdentifyOptions& o,
                       std::vector<std::string>& warnings, double& z0_out,
                       const std::vector<double>& disturbance = {});

/// The fit of a channel with a disturbance model. The model's lines are found by the equation
/// error (q̈ on the structure's regressors at the delay and lag of a first fit of the gains alone,
/// plus an offset and the lines, between one cycle over the record and the disturbance cutoff):
/// there the lines are fitted beside the gains, so that the disturbance cancelled in the setpoint
/// does not hide them. Then the output error fits the gains, the initial states and the lines
/// together.
ChannelFit fit_with_disturbance_model(const FlightRecord& record, const ChannelData& d, int c,
                                      const IdentifyOptions& o, std::vector<std::string>& warnings,
                                      double& z0);

}  // namespace wayguide::estimators::detail
