#pragma once
/// @file
/// The role of a guidance law (the paper's supervisory outer loop, Fig. 1): from the measured
/// vehicle state and the reference η to position and heading commands for the inner loops.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// A signal a law logs every step (docs/architecture.md, "Signals"): its column in
/// timeseries.csv, its unit as the units sidecar writes it, and one line of meaning. A signal
/// with a `gain_family` is an adaptive gain: the summaries report its final value, how many
/// gains end at their `cap` and how long any sat there.
struct SignalInfo {
  std::string name{};         ///< column name, e.g. "kappa1"; unique within a law
  std::string unit{};         ///< e.g. "m/s^2"; "1" for a count or flag
  std::string doc{};          ///< what it is, e.g. "switching gain κ1 of the x–y channel"
  std::string gain_family{};  ///< "kappa", "alpha", ...: an adaptive gain; empty otherwise
  double cap = std::numeric_limits<double>::infinity();  ///< an adaptive gain's ceiling
};

/// The values of a law's signals at one step, in the order Guidance::signals() declares them.
/// Fixed capacity, so that reading them every step allocates nothing.
struct SignalValues {
  static constexpr std::size_t kCapacity = 16;
  std::array<double, kCapacity> value{};
  std::size_t size = 0;

  void push(double v) {
    if (size == kCapacity) throw std::logic_error("a guidance law logs more than 16 signals");
    value[size++] = v;
  }
  template <class Derived>
  void push(const Eigen::MatrixBase<Derived>& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) push(v(i));
  }
};

/// The value of the signal `name` among `info`/`values`; throws std::out_of_range naming it
/// when the law declares no such signal.
double signal_value(const std::vector<SignalInfo>& info, const SignalValues& values,
                    std::string_view name);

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

  /// The signals this law logs (none by default); the same list for the law's whole life.
  virtual const std::vector<SignalInfo>& signals() const;

  /// Their values now, in the order of signals().
  virtual SignalValues signal_values() const { return {}; }

  /// Per-run statistics to add to metrics.json; a key "a.b" nests as {"a": {"b": ...}}.
  virtual std::vector<std::pair<std::string, double>> statistics() const { return {}; }

  /// Solver decisions and fallbacks of the current run; a run whose fallbacks exceed
  /// `DivergenceParams::max_fallback_fraction` of its decisions ends MissionStatus::Degraded.
  virtual GuidanceHealth health() const { return {}; }

  /// What in the law ran away, where it can tell (an adaptive gain past the stability limit of
  /// the inner loops, with its value and the time); empty otherwise. A run that diverges adds it
  /// to its reason.
  virtual std::string loss_mechanism() const { return {}; }
};

}  // namespace wayguide
