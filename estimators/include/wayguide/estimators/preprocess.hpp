#pragma once
/// @file
/// Preprocessing of a flight record before identification: resampling to a uniform step (linear
/// interpolation, which also bridges gaps), segment selection (a time window, or the part where
/// the setpoint moves), and a split into an identification part and a validation part.

#include <limits>
#include <utility>

#include "wayguide/estimators/flight_record.hpp"

namespace wayguide::estimators {

struct PreprocessOptions {
  double step = 0.0;  ///< resampling step, s; 0 takes the median step of the log
  double t_begin = -std::numeric_limits<double>::infinity();  ///< window start, s (log time)
  double t_end = std::numeric_limits<double>::infinity();     ///< window end, s
  bool detect_motion = true;         ///< keep only the part where the setpoint moves
  double motion_threshold = 0.02;    ///< m or rad away from the setpoint's first/last value
  double motion_padding_s = 1.0;     ///< s kept before and after the moving part
  double validation_fraction = 0.3;  ///< the last part held out for validation, in (0, 1)
  double min_duration_s = 4.0;       ///< shortest identification part accepted, s

  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// Linear interpolation onto t(0), t(0)+step, ... ≤ t(end). Throws LogError for step ≤ 0.
FlightRecord resample(const FlightRecord& record, double step);

/// The median sample step of a record, s.
double median_step(const FlightRecord& record);

/// The rows with t_begin ≤ t ≤ t_end. Throws LogError when fewer than 10 rows remain.
FlightRecord select_window(const FlightRecord& record, double t_begin, double t_end);

/// The part from `padding_s` before the setpoint first leaves its initial value by more than
/// `threshold` (any channel) to `padding_s` after it last differs from its final value by more
/// than `threshold`. Throws LogError when the setpoint never moves.
FlightRecord select_moving_segment(const FlightRecord& record, double threshold, double padding_s);

/// (identification part, validation part): the validation part is the last
/// `validation_fraction` of the record.
std::pair<FlightRecord, FlightRecord> split_for_validation(const FlightRecord& record,
                                                           double validation_fraction);

/// Window, resampling, motion detection and split, in that order, with every step noted in the
/// records' warnings. Throws LogError when the identification part is shorter than
/// `min_duration_s`.
std::pair<FlightRecord, FlightRecord> preprocess(const FlightRecord& record,
                                                 const PreprocessOptions& options);

/// Window, resampling and motion detection only (for a second flight used whole for validation).
FlightRecord preprocess_whole(const FlightRecord& record, const PreprocessOptions& options);

}  // namespace wayguide::estimators
