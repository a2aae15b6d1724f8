#include "wayguide/scenario/field_tables.hpp"

#include "wayguide/control/inner_loop.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/reference_filter.hpp"
#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/guidance/waypoint_supervisor.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/measurement.hpp"
#include "wayguide/sim/simulator.hpp"
#include "wayguide/sim/wind.hpp"
#include "wayguide/vehicle/params.hpp"

namespace wayguide::scenario {

std::vector<std::pair<std::string, std::vector<config::FieldRow>>> scenario_field_tables() {
  using config::field_rows;
  const auto named = [](const char* name, const char* tail = "") {
    return std::string(name) + tail;
  };
  // A struct joins here once it has visit_fields and its section is read through them.
  return {
      {"divergence", field_rows<DivergenceParams>("divergence.")},
      {"vehicle", field_rows<VehicleParams>("vehicle.")},
      {"inner_loop", field_rows<InnerLoopGains>("inner_loop.")},
      {"reference", field_rows<ReferenceFilterParams>("reference.")},
      {"waypoints", field_rows<SupervisorParams>("waypoints.")},
      {"measurement", field_rows<MeasurementParams>("measurement.")},
      {"limits", field_rows<ScenarioLimits>("limits.")},
      {AgsmcGuidance::kName,
       field_rows<AgsmcParams>("guidance." + named(AgsmcGuidance::kName, "."))},
      {"known_bound", field_rows<KnownDisturbanceBound>(
                          "guidance." + named(AgsmcGuidance::kName, ".known_bound."))},
      {SuperTwistingGuidance::kName,
       field_rows<SuperTwistingParams>("guidance." + named(SuperTwistingGuidance::kName, "."))},
      {named(SinusoidalDisturbance::kName, ".force"),
       field_rows<SinusoidAxes>("force.", SinusoidalDisturbance::paper().force())},
      {named(SinusoidalDisturbance::kName, ".torque"),
       field_rows<SinusoidAxes>("torque.", SinusoidalDisturbance::paper().torque())},
      {SumOfSines::kName, field_rows<SineComponent>("force[].")},
      {DrydenWind::kName, field_rows<DrydenParams>("")},
      {named(DrydenWind::kName, ".drag"), field_rows<DragParams>("drag.")},
  };
}

}  // namespace wayguide::scenario
