#include "wayguide/estimators/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace wayguide::estimators {

void PreprocessOptions::validate() const {
  if (!(step >= 0.0) || !std::isfinite(step)) {
    throw std::invalid_argument("preprocess: step must be >= 0 s, got " + std::to_string(step));
  }
  if (!(t_end > t_begin)) {
    throw std::invalid_argument("preprocess: the window end (" + std::to_string(t_end) +
                                " s) must be after its start (" + std::to_string(t_begin) + " s)");
  }
  if (!(motion_threshold > 0.0)) {
    throw std::invalid_argument("preprocess: motion_threshold must be > 0, got " +
                                std::to_string(motion_threshold));
  }
  if (!(motion_padding_s >= 0.0)) {
    throw std::invalid_argument("preprocess: motion_padding_s must be >= 0, got " +
                                std::to_string(motion_padding_s));
  }
  if (!(validation_fraction > 0.0 && validation_fraction < 1.0)) {
    throw std::invalid_argument("preprocess: validation_fraction must be in (0, 1), got " +
                                std::to_string(validation_fraction));
  }
  if (!(min_duration_s > 0.0)) {
    throw std::invalid_argument("preprocess: min_duration_s must be > 0, got " +
                                std::to_string(min_duration_s));
  }
}

double median_step(const FlightRecord& record) {
  if (record.size() < 2) throw LogError(record.source + ": fewer than two samples");
  std::vector<double> steps(static_cast<std::size_t>(record.size() - 1));
  for (Eigen::Index k = 1; k < record.size(); ++k) steps[k - 1] = record.t(k) - record.t(k - 1);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

FlightRecord resample(const FlightRecord& record, double step) {
  if (!(step > 0.0)) throw LogError(record.source + ": resampling step must be > 0");
  if (record.size() < 2) throw LogError(record.source + ": fewer than two samples to resample");
  const double t0 = record.t(0);
  // Bounded before anything is allocated: one time stamp of 1e12 s in a 60 s log would
  // otherwise ask for 1e14 samples. Resampling never needs more than a few times the samples it
  // has, even at a finer step than the log's.
  const double samples = std::floor((record.duration() + 1e-9 * step) / step) + 1.0;
  const double most = 16.0 * static_cast<double>(record.size()) + 1000.0;
  if (!(samples <= most)) {
    std::ostringstream msg;
    msg << record.source << ": resampling " << record.duration() << " s at a step of " << step
        << " s would make " << samples << " samples from " << record.size()
        << " (more than 16 times as many): the time stamps span far more than the samples do (a "
           "time stamp far in the future, or a long gap); choose a time window or a coarser "
           "step";
    throw LogError(msg.str());
  }
  const auto n = static_cast<Eigen::Index>(samples);
  FlightRecord out;
  out.source = record.source;
  out.warnings = record.warnings;
  out.has_setpoint_velocity = record.has_setpoint_velocity;
  out.has_setpoint_acceleration = record.has_setpoint_acceleration;
  out.resize(n);
  const ChannelMatrix* src[5] = {&record.position, &record.velocity, &record.setpoint,
                                 &record.setpoint_velocity, &record.setpoint_acceleration};
  ChannelMatrix* dst[5] = {&out.position, &out.velocity, &out.setpoint, &out.setpoint_velocity,
                           &out.setpoint_acceleration};
  Eigen::Index j = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * step;
    out.t(k) = t;
    while (j + 2 < record.size() && record.t(j + 1) < t) ++j;
    const double span = record.t(j + 1) - record.t(j);
    const double w = std::clamp((t - record.t(j)) / span, 0.0, 1.0);
    for (int q = 0; q < 5; ++q) {
      (*dst[q]).row(k) = (1.0 - w) * (*src[q]).row(j) + w * (*src[q]).row(j + 1);
    }
  }
  return out;
}

FlightRecord select_window(const FlightRecord& record, double t_begin, double t_end) {
  Eigen::Index b = 0;
  while (b < record.size() && record.t(b) < t_begin) ++b;
  Eigen::Index e = b;
  while (e < record.size() && record.t(e) <= t_end) ++e;
  if (e - b < 10) {
    throw LogError(record.source + ": only " + std::to_string(e - b) + " samples in the window [" +
                   std::to_string(t_begin) + ", " + std::to_string(t_end) + "] s");
  }
  return record.slice(b, e);
}

FlightRecord select_moving_segment(const FlightRecord& record, double threshold, double padding_s) {
  const Eigen::Index n = record.size();
  Eigen::Index first = -1, last = -1;
  for (Eigen::Index k = 0; k < n && first < 0; ++k) {
    if ((record.setpoint.row(k) - record.setpoint.row(0)).cwiseAbs().maxCoeff() > threshold) {
      first = k;
    }
  }
  for (Eigen::Index k = n - 1; k >= 0 && last < 0; --k) {
    if ((record.setpoint.row(k) - record.setpoint.row(n - 1)).cwiseAbs().maxCoeff() > threshold) {
      last = k;
    }
  }
  if (first < 0 || last < 0) {
    throw LogError(record.source + ": the setpoint never moves by more than " +
                   std::to_string(threshold) +
                   " (m or rad): nothing to identify from (give a time window instead)");
  }
  const double t_begin = record.t(first) - padding_s;
  const double t_end = record.t(std::max(first, last)) + padding_s;
  FlightRecord out = select_window(record, t_begin, t_end);
  out.warnings.push_back("setpoint moves from t = " + std::to_string(record.t(first)) +
                         " s to t = " + std::to_string(record.t(last)) + " s; kept [" +
                         std::to_string(out.t(0)) + ", " + std::to_string(out.t(out.size() - 1)) +
                         "] s");
  return out;
}

std::pair<FlightRecord, FlightRecord> split_for_validation(const FlightRecord& record,
                                                           double validation_fraction) {
  const auto n = record.size();
  const auto n_val =
      static_cast<Eigen::Index>(std::round(validation_fraction * static_cast<double>(n)));
  if (n_val < 10 || n - n_val < 10) {
    throw LogError(record.source + ": " + std::to_string(n) +
                   " samples are too few to split into identification and validation parts");
  }
  return {record.slice(0, n - n_val), record.slice(n - n_val, n)};
}

FlightRecord preprocess_whole(const FlightRecord& record, const PreprocessOptions& options) {
  options.validate();
  FlightRecord r = record;
  if (std::isfinite(options.t_begin) || std::isfinite(options.t_end)) {
    r = select_window(r, options.t_begin, options.t_end);
  }
  const double step = options.step > 0.0 ? options.step : median_step(r);
  r = resample(r, step);
  if (options.detect_motion) {
    r = select_moving_segment(r, options.motion_threshold, options.motion_padding_s);
  }
  return r;
}

std::pair<FlightRecord, FlightRecord> preprocess(const FlightRecord& record,
                                                 const PreprocessOptions& options) {
  const FlightRecord r = preprocess_whole(record, options);
  auto parts = split_for_validation(r, options.validation_fraction);
  if (parts.first.duration() < options.min_duration_s) {
    throw LogError(record.source + ": the identification part lasts " +
                   std::to_string(parts.first.duration()) + " s, less than the " +
                   std::to_string(options.min_duration_s) +
                   " s needed (log too short, or the setpoint moves too briefly)");
  }
  return parts;
}

}  // namespace wayguide::estimators
