#pragma once
/// @file
/// Identification of the closed loop (model.hpp) and of the input-referred disturbance bound
/// from a flight record, per channel:
///
/// 1. equation error: a linear least-squares fit of the smoothed acceleration on the regressors
///    of the structure (delay and lag by a grid search), for the initial guess;
/// 2. output error with Ceres: the model is simulated (RK4 at the record step) from the logged
///    setpoints over short shooting segments, each with its own free initial state (multiple
///    shooting, so that long logs and slow drifts do not break the fit), the position error is
///    minimised with a robust (Huber) loss per segment, gains bounded positive;
/// 3. standard errors from ceres::Covariance, scaled by the residual variance;
/// 4. the disturbance `d̂(t)` that the fitted model leaves unexplained, input-referred as in
///    eqs (6)–(7): `q̈ = a_c(q, q̇, u) + k d` (with a lag: `τ_l q⃛ + q̈ = a_c + k d`), so
///    `d̂ = (τ_l q⃛ + q̈ − a_c)/k`, with q̈, q⃛ from the logged velocity smoothed at its own,
///    lower cutoff (`disturbance_cutoff_hz`); per channel a bound `b_i`: the upper confidence
///    bound of a quantile of |d̂_i| with the sensor noise's share removed, and `ρ̂ = ‖b‖`
///    (docs/identification.md derives it).
///
/// Fit quality on a validation record (gains fixed, initial state estimated, one free run):
/// `nrmse_position = rms(q̂ − q) / rms(q − mean q)` and
/// `nrmse_tracking_error = rms(ê − e) / rms(e)` with `e = q − u`, `ê = q̂ − u`.
/// The record must be uniformly sampled (preprocess.hpp).

#include <array>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wayguide/estimators/flight_record.hpp"
#include "wayguide/estimators/model.hpp"

namespace wayguide::estimators {

/// A fit that failed: the message says which channel and why; no model is to be written.
class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdentifyOptions {
  ModelOptions model;
  double shooting_segment_s = 4.0;   ///< length of one shooting segment, s
  double robust_loss_scale = 0.05;   ///< Huber threshold on a segment's RMS error, m or rad
  int max_iterations = 100;          ///< Levenberg–Marquardt iterations per channel
  double smoothing_cutoff_hz = 4.0;  ///< zero-phase low-pass before differentiation, Hz
  double rho_quantile_level = 0.95;  ///< p: the quantile of |d̂_i| that bounds channel i
  double rho_confidence = 0.90;      ///< confidence of the upper bound on that quantile
  /// Zero-phase low-pass of the signals d̂ is computed from, Hz: lower than
  /// `smoothing_cutoff_hz`, since d̂ (an acceleration residual) amplifies the sensor noise.
  double disturbance_cutoff_hz = 1.0;
  bool fit_disturbance_sinusoid = false;  ///< fit a + A sin(ω t + φ) to each d̂_i
  /// Sinusoids in the output-error fit's disturbance model. 0 (the default) fits the gains
  /// alone. N > 0 estimates with them, per channel, an input-referred disturbance
  /// `d(t) = a + Σ_j A_j sin(ω_j t + φ_j)` (`q̈ = a_c + k d`) shared by the shooting segments,
  /// each ω_j started from the strongest lines of a first fit's d̂ (at most
  /// `kMaxDisturbanceSinusoids`). For closed-loop logs whose guidance rejects a periodic
  /// disturbance: its setpoint holds the disturbance's image, and the gains alone come out biased.
  int disturbance_sinusoids = 0;
  double max_delay_s = 0.3;  ///< upper bound of τ_d, s
  bool compute_covariance = true;
  /// Keep Ceres' full report per channel (ChannelFit::solver_report) and let its log through
  /// (set_solver_logging); otherwise only the brief report is kept.
  bool verbose = false;
  /// Threads identify_best_structure() screens its candidates on (≥ 1); the result is the same,
  /// bit for bit, at any count.
  int jobs = 1;
  /// identify_best_structure() chooses the disturbance model's number of lines too, from 0 to
  /// this many (≤ kMaxDisturbanceSinusoids), by the same criterion as the structure;
  /// `disturbance_sinusoids` is then ignored. 0: the lines are `disturbance_sinusoids`.
  int max_disturbance_sinusoids = 0;

  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// The most sinusoids IdentifyOptions::disturbance_sinusoids may ask for.
inline constexpr int kMaxDisturbanceSinusoids = 8;

/// A sinusoid fitted to one channel of d̂: offset + amplitude sin(ω t + phase).
struct Sinusoid {
  double offset = 0.0;
  double amplitude = 0.0;
  double angular_frequency = 0.0;  ///< rad/s
  double phase = 0.0;              ///< rad, at the record's t = 0
};

/// The disturbance the output-error fit estimated with a channel's gains
/// (IdentifyOptions::disturbance_sinusoids): `offset + Σ amplitude sin(ω t + phase)`, m or rad,
/// input-referred; each sinusoid's own `offset` is 0.
struct DisturbanceModel {
  double offset = 0.0;
  std::vector<Sinusoid> sinusoids;
  /// The log's time, s, at which each sinusoid has its `phase` (the identification part's start).
  double time_origin = 0.0;
  /// The gains fitted alone, without the disturbance model, for comparison (NaN when that fit
  /// failed, and `without_failed` says why).
  double stiffness_without = 0.0;
  double damping_without = 0.0;
  std::string without_failed;
};

/// Fit quality of a channel on one record.
struct FitQuality {
  double nrmse_position = std::numeric_limits<double>::quiet_NaN();
  double nrmse_tracking_error = std::numeric_limits<double>::quiet_NaN();
};

/// Whether the residuals of a channel are white: their autocorrelation at lags 1..`lags`
/// against the band ±z/√N of white noise at `level` (as MATLAB's `resid`).
struct ResidualWhiteness {
  int lags = 0;          ///< lags tested
  int outside = 0;       ///< lags whose autocorrelation is outside the band
  double band = 0.0;     ///< z/√N
  double level = 0.99;   ///< confidence of the band
  double max_abs = 0.0;  ///< largest |autocorrelation| over the lags tested
  double lag1 = 0.0;     ///< autocorrelation at lag 1
  /// White when no more lags than chance allows fall outside (at most 1 + 2 % of them).
  bool white() const { return outside <= 1 + lags / 50; }
};

/// One parameter at (or within 1 % of) one of its bounds.
struct BoundHit {
  int parameter = 0;   ///< ParameterIndex
  bool upper = false;  ///< the upper bound (else the lower)
  double bound = 0.0;
};

struct ChannelFit {
  std::string name;  ///< x, y, z, heading
  /// Whether the channel was identified. When not, `reason` says why, and `value` holds
  /// nothing to use: the guidance falls back to its nominal gains for this channel.
  bool identified = true;
  std::string reason;       ///< why the channel was not identified
  ParameterVector value{};  ///< see ParameterIndex
  /// Standard errors that allow for correlated residuals (Newey–West, Bartlett kernel, over
  /// the influence of each sample on the estimate); NaN where not estimated.
  ParameterVector standard_error{};
  ParameterVector standard_error_white{};  ///< the same assuming white residuals
  int hac_bandwidth = 0;                   ///< Newey–West bandwidth, samples
  std::vector<BoundHit> at_bound;          ///< free parameters at or near a bound
  ResidualWhiteness whiteness;             ///< of the output error on the identification part
  ParameterVector initial_guess{};         ///< from the equation-error fit
  std::array<bool, kParameterCount> estimated{};
  FitQuality validation;                   ///< on the validation part
  std::optional<FitQuality> other_flight;  ///< on another flight, when given
  double rms_residual = 0.0;  ///< RMS output error on the identification part, m or rad
  int iterations = 0;
  std::string solver_report;          ///< Ceres' brief report (full with `verbose`)
  double disturbance_max = 0.0;       ///< max |d̂_i|, m or rad
  double disturbance_quantile = 0.0;  ///< the p-quantile of |d̂_i|
  /// σ of the sensor noise's share of d̂_i, propagated from the noise estimated in the log
  double disturbance_noise = 0.0;
  /// b_i: the bound on |d_i| (confidence bound of the p-quantile, noise removed), m or rad
  double disturbance_bound = 0.0;
  std::optional<Sinusoid> disturbance_sinusoid;
  std::optional<DisturbanceModel> disturbance_model;  ///< with disturbance_sinusoids > 0
};

/// The input-referred disturbance the fitted model leaves unexplained.
struct DisturbanceEstimate {
  Eigen::VectorXd t;          ///< s
  ChannelMatrix d_hat;        ///< (γ_x, γ_y, γ_z, β): m, m, m, rad
  double rho = 0.0;           ///< ‖b‖ over the channels' bounds: what the guidance designs on
  double rho_max = 0.0;       ///< max ‖d̂‖ (noise included)
  double rho_quantile = 0.0;  ///< the p-quantile of ‖d̂‖ (noise included)
  double quantile_level = 0.95;  ///< p
  double confidence = 0.90;
  double bound_level = 0.95;       ///< the level of the order statistic the bounds were read at
  double effective_samples = 0.0;  ///< independent samples of d̂: duration × 2 × cutoff
};

/// The model predicted on a record (for figures and NRMSEs).
struct Prediction {
  Eigen::VectorXd t;
  ChannelMatrix measured;   ///< q
  ChannelMatrix predicted;  ///< q̂
  ChannelMatrix setpoint;   ///< u
};

struct Identification {
  ModelOptions model;
  std::array<ChannelFit, 4> channels;
  DisturbanceEstimate disturbance;
  Prediction validation_prediction;
  std::optional<Prediction> other_flight_prediction;
  std::vector<std::string> warnings;
  bool has_standard_errors = true;     ///< IdentifyOptions::compute_covariance
  double step = 0.0;                   ///< s, of the identification record
  double smoothing_cutoff_hz = 4.0;    ///< as in the options, reused by predict()
  double disturbance_cutoff_hz = 1.0;  ///< as in the options, reused by estimate_disturbance()
  double rho_confidence = 0.90;        ///< as in the options
  double identification_duration_s = 0.0;
  double validation_duration_s = 0.0;
};

/// Identifies each of the four channels from `identification` and scores it on `validation`.
/// A channel whose fit fails (solver failure, non-finite gains or standard errors, a stiffness or
/// damping at a bound) is marked unidentified with the reason; the others stand. Throws LogError
/// for a record that is not uniformly sampled or too short for one shooting segment, and
/// IdentificationError when no channel at all could be identified, naming each and why.
Identification identify(const FlightRecord& identification, const FlightRecord& validation,
                        const IdentifyOptions& options);

/// One structure tried by identify_best_structure().
struct StructureCandidate {
  ModelOptions model;
  int disturbance_sinusoids = 0;  ///< the disturbance model's lines it was fitted with
  bool fitted = false;            ///< whether identify() returned a model; `reason` says why not
  std::string reason;
  int identified_channels = 0;
  int parameters = 0;  ///< free parameters over the identified channels
  /// Σ over the identified channels of N ln(NRMSE²) + p ln N, with N the validation samples,
  /// NRMSE the validation tracking-error NRMSE and p the channel's free parameters (the Bayesian
  /// information criterion on the validation record; smaller is better). NaN when not fitted.
  double criterion = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 4> nrmse_tracking_error{
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  /// Each identified channel's stiffness standard error over its value (NaN otherwise).
  std::array<double, 4> stiffness_relative_error{
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// Every candidate and the one chosen (index into `candidates`).
struct StructureSelection {
  std::vector<StructureCandidate> candidates;
  std::size_t chosen = 0;
};

/// The twelve structures `--model auto` tries, simplest first: paper, feedforward and
/// feedforward-integral, each without and with delay, lag, and both.
std::vector<ModelOptions> candidate_structures();

/// identify() with each of `structures` (`options.model` is ignored), keeping the one that
/// identifies the most channels and, among those, has the smallest criterion (ties: the
/// simpler). With `options.max_disturbance_sinusoids` = M > 0 the disturbance model's lines are
/// chosen with it: the first structure (the simplest) is also tried with 1 … M lines, the others
/// without (a richer structure with lines trades its extra parameters against them). The
/// candidates are screened with at most 25
/// iterations per channel; the one kept is fitted again with `options.max_iterations` (its row
/// scored on that fit; should it fail, the next best is). `selection` receives the table, in the
/// order tried. Throws IdentificationError, naming each candidate and why, when none gives a
/// model.
Identification identify_best_structure(
    const FlightRecord& identification, const FlightRecord& validation,
    const IdentifyOptions& options, StructureSelection& selection,
    const std::vector<ModelOptions>& structures = candidate_structures());

/// "paper", "feedforward+lag, 2 disturbance lines", ...
std::string describe(const StructureCandidate& candidate);

/// The most disturbance lines `wayguide identify` tries when it chooses them itself.
inline constexpr int kDefaultMaxDisturbanceSinusoids = 3;

/// What `wayguide identify` fits: with `choose_structure` (`--model auto`) or lines to choose
/// (`options.max_disturbance_sinusoids` > 0), identify_best_structure() over every candidate
/// structure or over `options.model` alone, filling `selection` and returning true in
/// `selected`; otherwise identify() with `options` as they are.
Identification identify_as_asked(const FlightRecord& identification, const FlightRecord& validation,
                                 const IdentifyOptions& options, bool choose_structure,
                                 StructureSelection& selection, bool& selected);

/// The prediction of `record` by the fitted channels (initial state estimated per channel).
/// With `continuing` (`record` is a part of the identified flight, on the same clock: its
/// validation part), the disturbance models fitted with the gains act too, continued in time;
/// on another flight their phase means nothing and they are left out.
Prediction predict(const Identification& fit, const FlightRecord& record, bool continuing = false);

/// NRMSEs of a prediction, per channel.
std::array<FitQuality, 4> fit_quality(const Prediction& prediction);

/// Scores the fit on another flight of the same vehicle and stores it as `other_flight`.
void evaluate_other_flight(Identification& fit, const FlightRecord& other);

/// Replaces `fit.disturbance` (and the per-channel bounds) by d̂ on another record of the same
/// vehicle, with the fitted gains: for a bound measured on a disturbed flight with gains
/// identified on a calm one.
void estimate_disturbance(Identification& fit, const FlightRecord& record,
                          double quantile_level = 0.95, bool sinusoid = false);

/// Simulates one channel from the initial state `x0` over the record's setpoints (RK4 at the
/// record step, the delay interpolated): the model's position at each sample. For tests and for
/// making logs from a known model.
Eigen::VectorXd simulate_channel(const ParameterVector& parameters, const ModelOptions& model,
                                 const std::array<double, kStateCount>& x0,
                                 const Eigen::VectorXd& t, const Eigen::VectorXd& u,
                                 const Eigen::VectorXd& u_dot, const Eigen::VectorXd& u_ddot);

/// Lets Ceres' and glog's log messages through to stderr (`verbose`), or keeps them quiet (the
/// default: the fit's outcome is in the Identification). A process-wide setting of glog.
void set_solver_logging(bool verbose);

/// The range a parameter is fitted in (model.hpp's ParameterIndex): gains positive, τ_d in
/// [0, max_delay_s], τ_l in [0.005, 1] s.
std::pair<double, double> parameter_range(int parameter, double max_delay_s);

/// Zero-phase second-order Butterworth low-pass (forward and backward), cutoff in Hz.
Eigen::VectorXd zero_phase_lowpass(const Eigen::VectorXd& y, double step, double cutoff_hz);

}  // namespace wayguide::estimators
