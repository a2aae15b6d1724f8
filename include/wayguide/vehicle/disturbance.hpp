#pragma once
/// @file
/// The interface of an external disturbance acting on the plant (the `f_d`, `τ_d` of eqs 1–3).
/// Implementations live in sim/disturbances.hpp.

#include <cstdint>
#include <memory>

#include "wayguide/vehicle/state.hpp"

namespace wayguide {

class Disturbance {
 public:
  virtual ~Disturbance() = default;

  /// Disturbance force (ground, N) and torque (body, N m) at time `t` (s) in state `state`.
  /// Called at every RK4 stage, so it must be a pure function of its arguments once `reset` has
  /// run (and, within a step, once `begin_step` has): the same (t, state) gives the same wrench.
  virtual Wrench wrench(double t, const PlantState& state) const = 0;

  /// Told by the plant before the stages of each RK4 step from `t` to `t + dt` (at t, t + dt/2
  /// and t + dt): a disturbance may prepare those times' values cheaply here (the sinusoid
  /// advances its phases by rotation instead of calling sin). A value so prepared may differ
  /// from a direct evaluation in its last bits; a flight stays deterministic.
  virtual void begin_step(double t, double dt) const {
    (void)t;
    (void)dt;
  }

  /// Prepares a flight of `duration` s with the given seed (random disturbances draw here).
  virtual void reset(std::uint64_t seed, double duration) {
    (void)seed;
    (void)duration;
  }

  /// Throws std::invalid_argument, saying why, when a flight of `duration` s would ask more of
  /// this disturbance than it can hold (a sampled series too long for memory). The scenario
  /// reader calls it, so that the error names the file and the term before anything flies.
  virtual void check_horizon(double duration) const { (void)duration; }
};

/// No disturbance at all.
class NoDisturbance final : public Disturbance {
 public:
  Wrench wrench(double /*t*/, const PlantState& /*state*/) const override { return {}; }
};

}  // namespace wayguide
