#pragma once
/// @file
/// The role of a guidance law (the paper's supervisory outer loop, Fig. 1): from the measured
/// vehicle state and the reference η to position and heading commands for the inner loops.

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wayguide/control/inner_loop.hpp"
#include "wayguide/guidance/reference_filter.hpp"
#include "wayguide/guidance/waypoint_supervisor.hpp"

namespace wayguide {

/// The mission as the supervisor sees it now, for laws that look ahead (the MPC).
struct MissionView {
  const std::vector<Waypoint>* waypoints = nullptr;
  std::size_t active_index = 0;
  Eigen::Vector4d active_target = Eigen::Vector4d::Zero();  ///< heading unwrapped
  const ReferenceFilter* reference_filter = nullptr;        ///< state and pole of η
  /// The supervisor itself, for a law that looks ahead: a copy stepped along a predicted path
  /// switches waypoints exactly as the flight's would.
  const WaypointSupervisor* supervisor = nullptr;
};

/// What a guidance law receives every guidance step.
struct GuidanceInput {
  double t = 0.0;                 ///< s since the start of the flight
  Vector3 r_g = Vector3::Zero();  ///< measured position, m
  Vector3 v_g = Vector3::Zero();  ///< measured velocity, m/s
  double heading = 0.0;           ///< measured ψ, rad, in (−π, π]
  double heading_rate = 0.0;      ///< measured ψ̇, rad/s
  ReferenceSample reference;      ///< η, η̇, η̈ at t
  MissionView mission;
  Matrix3 D_bg = Matrix3::Identity();  ///< attitude D^{b/g} as measured (no noise is added)
  Vector3 w_b = Vector3::Zero();       ///< body rates as measured (no noise is added), rad/s
};

/// Internal signals worth logging; empty for laws without them.
struct GuidanceDiagnostics {
  /// Which adaptive gain `switching_gain` holds.
  enum class Gain {
    Kappa,  ///< the switching gains κ of eqs (23)–(25), m/s², m/s², rad/s²
    Alpha,  ///< super-twisting's α, m^{1/2} s^{-3/2} (rad^{1/2} s^{-3/2} for ψ)
  };
  bool has_sliding_variables = false;
  Eigen::Vector4d sliding_variable = Eigen::Vector4d::Zero();  ///< (s1x, s1y, s2, s3)
  bool has_switching_gains = false;
  Gain gain = Gain::Kappa;
  Eigen::Vector3d switching_gain = Eigen::Vector3d::Zero();  ///< of (x–y, z, ψ)
  /// Ceiling of each adaptive gain (infinite where it is unbounded).
  Eigen::Vector3d switching_gain_max =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
};

/// "kappa" or "alpha".
inline const char* to_string(GuidanceDiagnostics::Gain gain) {
  return gain == GuidanceDiagnostics::Gain::Alpha ? "alpha" : "kappa";
}

/// How often a law with its own solver fell back instead of using a solution. Laws without a
/// solver report zero decisions; the simulator then never calls a run degraded.
struct GuidanceHealth {
  std::size_t decisions = 0;  ///< solver decisions due so far (solves attempted or skipped)
  std::size_t fallbacks = 0;  ///< of those, how many left the command to the fallback
};

/// Thrown by a guidance law whose solver failed beyond what its own fallback can absorb; the
/// simulator ends the run with MissionStatus::SolverFailed and this message.
class SolverFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Guidance {
 public:
  virtual ~Guidance() = default;

  /// Called once at t = 0, before the first update, with the initial measurement.
  virtual void reset(const GuidanceInput& initial) = 0;

  /// The command at `input.t`. Called once per guidance step with increasing t.
  virtual GuidanceCommand update(const GuidanceInput& input) = 0;

  /// Short name, as on the command line ("agsmc", "unsupervised", ...).
  virtual std::string name() const = 0;

  virtual GuidanceDiagnostics diagnostics() const { return {}; }

  /// Per-run statistics to add to metrics.json; a key "a.b" nests as {"a": {"b": ...}}.
  virtual std::vector<std::pair<std::string, double>> statistics() const { return {}; }

  /// Solver decisions and fallbacks of the current run; a run whose fallbacks exceed
  /// `DivergenceParams::max_fallback_fraction` of its decisions ends MissionStatus::Degraded.
  virtual GuidanceHealth health() const { return {}; }
};

}  // namespace wayguide
