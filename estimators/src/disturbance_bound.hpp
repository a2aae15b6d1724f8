#pragma once
// The disturbance bound of an identification (estimators/src only): from d̂, the identified
// model's estimate of the lumped disturbance along a record, to ρ̂, each channel's bound with
// the sensor noise's share removed, and the confidence of the quantile that bounds it
// (docs/identification.md, "A ρ̂ that survives noise").

#include "wayguide/estimators/flight_record.hpp"
#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators::detail {

/// ρ̂, its quantile and the per-channel bounds from `out.disturbance.d_hat`, trimmed at the ends
/// where differences are one-sided. `record` gives the noise estimate; `d_hat` was smoothed at
/// `cutoff_hz`; `level` is the quantile, `confidence` the confidence of its bound; `sinusoid`
/// also fits each channel's d̂ with a sinusoid.
void summarise_disturbance(Identification& out, const FlightRecord& record, double level,
                           bool sinusoid, double confidence, double cutoff_hz);

}  // namespace wayguide::estimators::detail
