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
  /// run: the same (t, state) gives the same wrench.
  virtual Wrench wrench(double t, const PlantState& state) const = 0;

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
