#pragma once
/// @file
/// Guidance laws by name. Each law registers a builder that reads its own parameters from the
/// scenario's `guidance.<name>` mapping; the MPC, planners' and other targets register theirs
/// from their own code (`register_mpc_guidance(registry)`), so the core never depends on them.

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wayguide/config/yaml_util.hpp"
#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/sim/environment.hpp"

namespace wayguide::scenario {

/// What a builder may need besides its own parameters.
struct GuidanceContext {
  ReducedModelGains model;      ///< the guidance's reduced-model gains (nominal or identified)
  double step = 0.01;           ///< the simulation/guidance step T, s
  Environment environment;      ///< obstacles, for laws with keep-out constraints
  double vehicle_mass = 1.0;    ///< kg, for thrust limits
  double gravity = 9.81;        ///< m/s²
  double max_total_thrust = 0;  ///< N, 4 k_f ω_max²
  double rho_hat = -1.0;        ///< identified disturbance bound (input-referred), < 0 if unknown
  /// Per-channel identified bounds (x, y, z, heading: m, m, m, rad); negative where unknown.
  Eigen::Vector4d channel_rho_hat = Eigen::Vector4d::Constant(-1.0);
};

using GuidanceBuilder = std::function<std::unique_ptr<Guidance>(config::YamlMap& params,
                                                                const GuidanceContext& context)>;

class GuidanceRegistry {
 public:
  /// The registry with every law the core has (agsmc, unsupervised and their variants).
  static GuidanceRegistry with_core_laws();

  void add(const std::string& name, const std::string& description, GuidanceBuilder builder);
  bool contains(const std::string& name) const { return builders_.count(name) > 0; }
  /// Marks `name` as a law whose flights hold a lock shared by the whole process (the MPC's
  /// Ipopt/MUMPS), so that threads do not make its campaigns faster but worker processes do.
  void mark_process_serialized(const std::string& name) { process_serialized_.push_back(name); }
  bool process_serialized(const std::string& name) const {
    return std::find(process_serialized_.begin(), process_serialized_.end(), name) !=
           process_serialized_.end();
  }
  std::vector<std::string> names() const;
  const std::string& description(const std::string& name) const;

  /// Builds `name` from `params` (the scenario's guidance.<name> mapping, possibly empty);
  /// throws ConfigError for an unknown name or a bad parameter.
  std::unique_ptr<Guidance> build(const std::string& name, config::YamlMap& params,
                                  const GuidanceContext& context) const;

 private:
  struct Entry {
    std::string description;
    GuidanceBuilder builder;
  };
  std::map<std::string, Entry> builders_;
  std::vector<std::string> process_serialized_;
};

}  // namespace wayguide::scenario
