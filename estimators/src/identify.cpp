#include "wayguide/estimators/identify.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include "channel_fit.hpp"
#include "disturbance_bound.hpp"

namespace wayguide::estimators {
namespace {

using detail::channel_data;
using detail::ChannelData;
using detail::cumulative_integral;
using detail::delayed;
using detail::estimate_initial_state;
using detail::fit_channel;
using detail::fit_with_disturbance_model;
using detail::kChannelNames;
using detail::kNaN;
using detail::rms;
using detail::simulate_segment;

void check_uniform(const FlightRecord& r) {
  if (r.size() < 20) {
    throw LogError(r.source + ": " + std::to_string(r.size()) +
                   " samples are too few to identify from (at least 20)");
  }
  const double dt = (r.t(r.size() - 1) - r.t(0)) / static_cast<double>(r.size() - 1);
  for (Eigen::Index k = 1; k < r.size(); ++k) {
    if (std::abs(r.t(k) - r.t(k - 1) - dt) > 1e-6 * std::max(dt, 1.0) + 1e-9) {
      throw LogError(r.source + ": not uniformly sampled at t = " + std::to_string(r.t(k)) +
                     " s (resample it first)");
    }
  }
  if (!r.position.allFinite() || !r.velocity.allFinite() || !r.setpoint.allFinite()) {
    throw LogError(r.source + ": non-finite values in the record");
  }
}

/// d̂ of one channel: (τ_l q⃛ + q̈ − a_c)/k from the smoothed signals.
Eigen::VectorXd disturbance_channel(const ChannelData& d, const ParameterVector& p,
                                    const ModelOptions& m, double z0, double cutoff_hz) {
  const double steps = p[kDelay] / d.dt + d.hold_shift;
  // The setpoint is smoothed like the measured signals, so that both sides see the same filter.
  const Eigen::VectorXd u = zero_phase_lowpass(delayed(d.u, steps), d.dt, cutoff_hz);
  const Eigen::VectorXd ud = delayed(d.u_dot, steps);
  const Eigen::VectorXd udd = delayed(d.u_ddot, steps);
  const Eigen::VectorXd z = cumulative_integral(u - d.q_f, d.dt).array() + z0;
  const bool integral = free_parameters(m)[kIntegral];
  Eigen::VectorXd out(d.n);
  for (Eigen::Index k = 0; k < d.n; ++k) {
    const double commanded = p[kStiffness] * (u(k) - d.q_f(k)) - p[kDamping] * d.qd_f(k) +
                             p[kVelocityFeedforward] * ud(k) +
                             p[kAccelerationFeedforward] * udd(k) +
                             (integral ? p[kIntegral] * z(k) : 0.0);
    const double actual = d.qdd_f(k) + (m.lag ? p[kLag] * d.qddd_f(k) : 0.0);
    out(k) = (actual - commanded) / p[kStiffness];
  }
  return out;
}

ChannelFit unidentified_channel(int c, const std::string& reason) {
  ChannelFit fit;
  fit.name = kChannelNames[c];
  fit.identified = false;
  fit.reason = reason;
  fit.value.fill(kNaN);
  fit.standard_error.fill(kNaN);
  fit.standard_error_white.fill(kNaN);
  fit.initial_guess.fill(kNaN);
  fit.rms_residual = kNaN;
  fit.disturbance_max = fit.disturbance_quantile = fit.disturbance_noise = kNaN;
  fit.disturbance_bound = kNaN;
  return fit;
}

// The warning that channel `c` is not identified, and why.
std::string not_identified_warning(int c, const std::string& reason) {
  return std::string("channel ") + kChannelNames[c] + " not identified: " + reason +
         "; a guidance designed on this model uses its nominal gains there";
}

// Why a fitted channel predicts nothing a guidance could design on, or "" when it does.
std::string unpredictive_reason(const ChannelFit& ch) {
  for (const BoundHit& h : ch.at_bound) {
    if (h.parameter != kStiffness && h.parameter != kDamping) continue;
    return std::string("its ") + parameter_name(h.parameter) + " sits at its " +
           (h.upper ? "upper" : "lower") + " bound (" + std::to_string(ch.value[h.parameter]) +
           ", bound " + std::to_string(h.bound) + "): the data put the optimum outside the model";
  }
  const double e = ch.validation.nrmse_tracking_error;
  if (std::isfinite(e) && e >= 1.0) {
    return "its prediction of the validation part's tracking error is worse than none (NRMSE " +
           std::to_string(e) + " >= 1: predicting zero error does better)";
  }
  return {};
}

}  // namespace

void set_solver_logging(bool verbose) {
  // glog, which Ceres logs through, writes to stderr until InitGoogleLogging; its level decides.
  FLAGS_minloglevel = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  FLAGS_stderrthreshold = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  if (verbose) FLAGS_v = 1;
}

void IdentifyOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("identify: ") + name + " must be > 0, got " +
                                  std::to_string(v));
    }
  };
  positive(shooting_segment_s, "shooting_segment_s");
  positive(robust_loss_scale, "robust_loss_scale");
  positive(smoothing_cutoff_hz, "smoothing_cutoff_hz");
  positive(max_delay_s, "max_delay_s");
  if (max_iterations < 1) {
    throw std::invalid_argument("identify: max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
  if (max_disturbance_sinusoids < 0 || max_disturbance_sinusoids > kMaxDisturbanceSinusoids) {
    throw std::invalid_argument("identify: max_disturbance_sinusoids must be in [0, " +
                                std::to_string(kMaxDisturbanceSinusoids) + "], got " +
                                std::to_string(max_disturbance_sinusoids));
  }
  if (jobs < 1) {
    throw std::invalid_argument("identify: jobs must be >= 1, got " + std::to_string(jobs));
  }
  if (!(rho_quantile_level > 0.0 && rho_quantile_level < 1.0)) {
    throw std::invalid_argument("identify: rho_quantile_level must be in (0, 1), got " +
                                std::to_string(rho_quantile_level));
  }
  if (!(rho_confidence > 0.0 && rho_confidence < 1.0)) {
    throw std::invalid_argument("identify: rho_confidence must be in (0, 1), got " +
                                std::to_string(rho_confidence));
  }
  positive(disturbance_cutoff_hz, "disturbance_cutoff_hz");
  if (disturbance_sinusoids < 0 || disturbance_sinusoids > kMaxDisturbanceSinusoids) {
    throw std::invalid_argument("identify: disturbance_sinusoids must be in [0, " +
                                std::to_string(kMaxDisturbanceSinusoids) + "], got " +
                                std::to_string(disturbance_sinusoids));
  }
}

std::array<FitQuality, 4> fit_quality(const Prediction& p) {
  std::array<FitQuality, 4> out;
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXd q = p.measured.col(c);
    const Eigen::VectorXd err = p.predicted.col(c) - q;
    const Eigen::VectorXd centred = q.array() - q.mean();
    const Eigen::VectorXd tracking = q - p.setpoint.col(c);
    out[c].nrmse_position = rms(err) / std::max(rms(centred), 1e-12);
    out[c].nrmse_tracking_error = rms(err) / std::max(rms(tracking), 1e-12);
  }
  return out;
}

Prediction predict(const Identification& fit, const FlightRecord& record, bool continuing) {
  const double cutoff_hz = fit.smoothing_cutoff_hz;
  check_uniform(record);
  Prediction p;
  p.t = record.t;
  p.measured = record.position;
  p.setpoint = record.setpoint;
  p.predicted = ChannelMatrix::Zero(record.size(), 4);
  for (int c = 0; c < 4; ++c) {
    if (!fit.channels[c].identified) {
      p.predicted.col(c).setConstant(kNaN);
      continue;
    }
    const ChannelData d = channel_data(record, c, cutoff_hz);
    const ParameterVector& theta = fit.channels[c].value;
    const std::optional<DisturbanceModel>& model = fit.channels[c].disturbance_model;
    std::optional<detail::DisturbanceLines> lines;
    if (continuing && model) lines = detail::disturbance_lines_of(*model, d.t(0));
    const auto x0 = estimate_initial_state(d, theta, fit.model, 0.0, lines ? &*lines : nullptr);
    Eigen::VectorXd q(d.n);
    simulate_segment(theta.data(), x0.data(), d, 0, d.n, fit.model.lag, q.data(),
                     lines ? lines->lines.data() : nullptr, lines ? lines->sinusoids : 0,
                     lines ? lines->tau0 : 0.0);
    p.predicted.col(c) = q;
  }
  return p;
}

void evaluate_other_flight(Identification& fit, const FlightRecord& other) {
  fit.other_flight_prediction = predict(fit, other);
  const auto q = fit_quality(*fit.other_flight_prediction);
  for (int c = 0; c < 4; ++c) {
    if (fit.channels[c].identified) fit.channels[c].other_flight = q[c];
  }
}

void estimate_disturbance(Identification& fit, const FlightRecord& record, double quantile_level,
                          bool sinusoid) {
  check_uniform(record);
  fit.disturbance.t = record.t;
  fit.disturbance.d_hat = ChannelMatrix::Zero(record.size(), 4);
  for (int c = 0; c < 4; ++c) {
    if (!fit.channels[c].identified) continue;
    const ChannelData d = channel_data(record, c, fit.smoothing_cutoff_hz);
    // The integral state is not known on another record: start it from the one that explains
    // the first second of the record best, i.e. the free run's.
    const auto x0 = estimate_initial_state(d, fit.channels[c].value, fit.model, 0.0);
    const ChannelData dd = channel_data(record, c, fit.disturbance_cutoff_hz);
    fit.disturbance.d_hat.col(c) = disturbance_channel(dd, fit.channels[c].value, fit.model, x0[kZ],
                                                       fit.disturbance_cutoff_hz);
  }
  detail::summarise_disturbance(fit, record, quantile_level, sinusoid, fit.rho_confidence,
                                fit.disturbance_cutoff_hz);
}

Identification identify(const FlightRecord& identification, const FlightRecord& validation,
                        const IdentifyOptions& options) {
  options.validate();
  check_uniform(identification);
  check_uniform(validation);
  Identification out;
  out.model = options.model;
  out.has_standard_errors = options.compute_covariance;
  out.smoothing_cutoff_hz = options.smoothing_cutoff_hz;
  out.disturbance_cutoff_hz = options.disturbance_cutoff_hz;
  out.rho_confidence = options.rho_confidence;
  out.warnings = identification.warnings;
  out.step = (identification.t(identification.size() - 1) - identification.t(0)) /
             static_cast<double>(identification.size() - 1);
  // A low-pass cutoff at or past the log's Nyquist frequency filters nothing and says nothing
  // (1e308 Hz was accepted and moved ρ̂ threefold).
  const double nyquist_hz = 0.5 / out.step;
  for (const auto& [cutoff, name] :
       {std::pair{options.smoothing_cutoff_hz, "smoothing_cutoff_hz"},
        std::pair{options.disturbance_cutoff_hz, "disturbance_cutoff_hz"}}) {
    if (!(cutoff < nyquist_hz)) {
      std::ostringstream e;
      e << "identify: " << name << " (" << cutoff
        << " Hz) must be below the log's Nyquist frequency (" << nyquist_hz << " Hz at its "
        << out.step << " s step)";
      throw std::invalid_argument(e.str());
    }
  }
  out.identification_duration_s = identification.duration();
  out.validation_duration_s = validation.duration();
  if (identification.duration() < options.shooting_segment_s) {
    throw LogError(identification.source + ": the identification part lasts " +
                   std::to_string(identification.duration()) +
                   " s, shorter than one shooting segment (" +
                   std::to_string(options.shooting_segment_s) + " s)");
  }
  out.disturbance.t = identification.t;
  out.disturbance.d_hat = ChannelMatrix::Zero(identification.size(), 4);
  out.disturbance.quantile_level = options.rho_quantile_level;
  for (int c = 0; c < 4; ++c) {
    const ChannelData d = channel_data(identification, c, options.smoothing_cutoff_hz);
    const double excitation = rms(Eigen::VectorXd(d.u.array() - d.u.mean()));
    double z0 = 0.0;
    const std::size_t warnings_before = out.warnings.size();
    try {
      // A setpoint that does not move leaves the input gain to the regulation response alone,
      // which cannot tell it from the disturbance.
      if (excitation < 1e-3) {
        throw IdentificationError("its setpoint does not move (RMS " + std::to_string(excitation) +
                                  "): nothing in the log determines its gains");
      }
      if (options.disturbance_sinusoids > 0) {
        out.channels[c] =
            fit_with_disturbance_model(identification, d, c, options, out.warnings, z0);
      } else {
        out.channels[c] = fit_channel(d, c, options, out.warnings, z0);
      }
    } catch (const IdentificationError& e) {
      // This channel only: its warnings give way to the reason, the others stand.
      out.warnings.resize(warnings_before);
      out.channels[c] = unidentified_channel(c, e.what());
      out.warnings.push_back(not_identified_warning(c, e.what()));
      continue;
    }
    const ChannelData dd = channel_data(identification, c, options.disturbance_cutoff_hz);
    out.disturbance.d_hat.col(c) = disturbance_channel(dd, out.channels[c].value, options.model, z0,
                                                       options.disturbance_cutoff_hz);
  }
  // A fitted channel that does not predict is not a model either: one whose stiffness or damping
  // sits at its bound (the optimum lies outside what the model can be), or whose prediction of
  // the validation part's tracking error is worse than predicting none at all.
  out.validation_prediction = predict(out, validation, /*continuing=*/true);
  const auto q = fit_quality(out.validation_prediction);
  for (int c = 0; c < 4; ++c) {
    ChannelFit& ch = out.channels[c];
    if (!ch.identified) continue;
    ch.validation = q[c];
    const std::string reason = unpredictive_reason(ch);
    if (reason.empty()) continue;
    ch = unidentified_channel(c, reason);
    out.disturbance.d_hat.col(c).setZero();
    out.validation_prediction.predicted.col(c).setConstant(kNaN);  // as predict() leaves it
    out.warnings.push_back(not_identified_warning(c, reason));
  }
  std::string failures;
  for (const ChannelFit& ch : out.channels) {
    if (ch.identified) {
      failures.clear();
      break;
    }
    failures += std::string(failures.empty() ? "" : "; ") + "channel " + ch.name + ": " + ch.reason;
  }
  if (!failures.empty()) throw IdentificationError("no channel could be identified: " + failures);
  detail::summarise_disturbance(out, identification, options.rho_quantile_level,
                                options.fit_disturbance_sinusoid, options.rho_confidence,
                                options.disturbance_cutoff_hz);
  return out;
}

}  // namespace wayguide::estimators
