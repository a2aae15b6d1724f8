#pragma once
// Excitation flights of the full 6-DOF simulator (the paper's vehicle, inner loops and
// disturbance), logged through the real timeseries.csv writer and read back with the
// "wayguide" preset, as `wayguide run` + `wayguide identify` would do.

#include "wayguide/app/results.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/guidance/excitation.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/simulator.hpp"

namespace wayguide::estimators::testing {

struct ExcitationFlight {
  double duration = 60.0;  ///< s
  std::uint64_t seed = 1;
  ExcitationType type = ExcitationType::Prbs;
  bool paper_disturbance = true;
  Eigen::Vector4d amplitude{0.1, 0.1, 0.1, 0.1};  ///< of the excitation, m or rad
  double prbs_hold = 1.2;                         ///< s
};

/// timeseries.csv text of one excitation flight around (0, 0, 1, 0).
inline std::string excitation_flight_csv(const ExcitationFlight& f) {
  scenario::Scenario sc = scenario::paper_scenario();
  sc.sim.waypoints = {Waypoint{Vector3(0.0, 0.0, 1.0), 0.0}};
  sc.sim.end.mode = EndCondition::Mode::FixedDuration;
  sc.sim.end.duration = f.duration;
  sc.sim.seed = f.seed;
  ExcitationParams p;
  p.type = f.type;
  p.seed = f.seed;
  p.amplitude = f.amplitude;
  p.prbs_hold = f.prbs_hold;
  ExcitationGuidance guidance(p);
  std::unique_ptr<Disturbance> disturbance =
      f.paper_disturbance ? scenario::build_disturbance(sc) : std::make_unique<NoDisturbance>();
  app::TimeseriesRecorder recorder;
  const RunResult result = simulate(sc.sim, guidance, *disturbance, &recorder);
  if (result.status != MissionStatus::Completed && result.status != MissionStatus::TimedOut) {
    throw std::runtime_error("excitation flight failed: " + result.reason);
  }
  return recorder.csv();
}

inline FlightRecord excitation_flight(const ExcitationFlight& f) {
  return parse_delimited_log(excitation_flight_csv(f),
                             "excitation flight (seed " + std::to_string(f.seed) + ")",
                             mapping_preset("wayguide"));
}

}  // namespace wayguide::estimators::testing
