#pragma once
// Flight records made by the identification's own model structures with known parameters, for
// tests that must know the truth.

#include <array>
#include <random>

#include "wayguide/estimators/identify.hpp"
#include "wayguide/guidance/excitation.hpp"

namespace wayguide::estimators::testing {

struct SyntheticFlight {
  std::array<ParameterVector, 4> truth{};
  ModelOptions model;
  double duration = 60.0;
  double step = 0.01;
  double position_noise = 0.01;  ///< m (rad for heading), white
  double velocity_noise = 0.02;  ///< m/s, white
  /// AR(1) coefficient of the position noise per sample: 0 white, near 1 strongly coloured
  /// (the variance stays position_noise²).
  double position_noise_ar1 = 0.0;
  std::uint64_t seed = 7;
  ExcitationType excitation = ExcitationType::Prbs;
  /// Adds `amplitude sin(ω t)` to the input of each channel (the input-referred d of eqs 6–7).
  double disturbance_amplitude = 0.0;
  double disturbance_frequency = 1.0;  ///< rad/s
  /// The share of that disturbance the logged setpoint cancels, as a guidance that rejects it
  /// does: the setpoint logged is the excitation − rejection · d, the plant's input that plus d.
  double disturbance_rejection = 0.0;
  Eigen::Vector4d amplitude{0.5, 0.5, 0.5, 0.5};  ///< of the excitation, m or rad
};

inline ParameterVector paper_parameters(double k, double c) {
  ParameterVector p{};
  p[kStiffness] = k;
  p[kDamping] = c;
  p[kLag] = 0.05;
  return p;
}

/// Integrates each channel finely (10 substeps) from rest at its centre, then samples and adds
/// noise. The setpoint is the excitation of ExcitationGuidance around (0, 0, 1, 0).
inline FlightRecord make_synthetic_flight(const SyntheticFlight& s) {
  const auto n = static_cast<Eigen::Index>(std::round(s.duration / s.step)) + 1;
  ExcitationParams ex;
  ex.type = s.excitation;
  ex.start_time = 1.0;
  ex.seed = s.seed;
  ex.prbs_hold = 0.8;
  ex.amplitude = s.amplitude;
  const Eigen::Vector4d centre(0.0, 0.0, 1.0, 0.0);
  FlightRecord r;
  r.source = "synthetic";
  r.resize(n);
  const int sub = 10;
  const double h = s.step / sub;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int c = 0; c < 4; ++c) {
    // Fine grid for the truth, so that the fit's own discretisation is not the truth's.
    const auto nf = (n - 1) * sub + 1;
    Eigen::VectorXd tf(nf), uf(nf), zero = Eigen::VectorXd::Zero(nf);
    for (Eigen::Index k = 0; k < nf; ++k) {
      tf(k) = static_cast<double>(k) * h;
      // The setpoint is computed at the log's samples and held between them, as a digital
      // controller holds it.
      const double t_held = static_cast<double>(k / sub) * s.step;
      uf(k) = centre[c] + ex.amplitude[c] * excitation_signal(ex, c, t_held - ex.start_time) -
              s.disturbance_rejection * s.disturbance_amplitude *
                  std::sin(s.disturbance_frequency * t_held) +
              s.disturbance_amplitude * std::sin(s.disturbance_frequency * tf(k));
    }
    const std::array<double, kStateCount> x0{centre[c], 0.0, 0.0, 0.0};
    const Eigen::VectorXd qf = simulate_channel(s.truth[c], s.model, x0, tf, uf, zero, zero);
    const Eigen::VectorXd vf = differentiate(tf, qf);
    const double phi = s.position_noise_ar1;
    double noise = s.position_noise * gauss(rng);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index j = k * sub;
      r.t(k) = static_cast<double>(k) * s.step;
      if (k > 0) noise = phi * noise + std::sqrt(1.0 - phi * phi) * s.position_noise * gauss(rng);
      r.position(k, c) = qf(j) + noise;
      r.velocity(k, c) = vf(j) + s.velocity_noise * gauss(rng);
      r.setpoint(k, c) = centre[c] +
                         ex.amplitude[c] * excitation_signal(ex, c, r.t(k) - ex.start_time) -
                         s.disturbance_rejection * s.disturbance_amplitude *
                             std::sin(s.disturbance_frequency * r.t(k));
    }
  }
  return r;
}

}  // namespace wayguide::estimators::testing
