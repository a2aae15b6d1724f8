#pragma once
// The disturbance bound of an identification (estimators/src only): from d̂, the identified
// model's estimate of the lumped disturbance along a record, to ρ̂, each channel's bound with
// the sensor noise's share removed, and the confidence of the quantile that bounds it
// (docs/identification.md, "A ρ̂ that survives noise").

#include <vector>

#include "wayguide/estimators/flight_record.hpp"
#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators::detail {

/// ρ̂, its quantile and the per-channel bounds from `out.disturbance.d_hat`, trimmed at the ends
/// where differences are one-sided. `record` gives the noise estimate; `d_hat` was smoothed at
/// `cutoff_hz`; `level` is the quantile, `confidence` the confidence of its bound; `sinusoid`
/// also fits each channel's d̂ with a sinusoid.
void summarise_disturbance(Identification& out, const FlightRecord& record, double level,
                           bool sinusoid, double confidence, double cutoff_hz);

/// The `count` strongest lines of `y(t)` beside the regressors `x`, with angular frequencies in
/// [w_min, w_max], found one after another: each the frequency whose sinusoid, fitted by least
/// squares together with `x`, an offset and the lines found before, leaves the least residual (a
/// grid finer than the record's resolution 2π/T, each at least that far from the others, then
/// golden-section refinement). Returns that
/// fit as `[θ_x…, offset, a_1, b_1, ω_1, …, a_N, b_N, ω_N]`,
/// `y ≈ x θ_x + offset + Σ a_j sin(ω_j t) + b_j cos(ω_j t)`.
std::vector<double> disturbance_lines(const Eigen::VectorXd& t, const Eigen::VectorXd& y,
                                      const Eigen::MatrixXd& x, int count, double w_min,
                                      double w_max);

}  // namespace wayguide::estimators::detail
