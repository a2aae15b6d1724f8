#pragma once
/// @file
/// Guidance laws by name. Each law registers a builder that reads its own parameters from the
/// scenario's `guidance.<name>` mapping, with one WAYGUIDE_GUIDANCE_LAW line in its own source
/// file; the MPC and other optional targets register theirs the same way from their own sources,
/// so the core never depends on them (docs/architecture.md, "Add a guidance law").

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
  /// The inner loops the law commands and the rotors' time constant, s: what sets the largest
  /// switching gain the loop tolerates (guidance/switching_gain_limit.hpp).
  InnerLoopGains inner_loop;
  double rotor_time_constant = 0.02;
};

using GuidanceBuilder = std::function<std::unique_ptr<Guidance>(config::YamlMap& params,
                                                                const GuidanceContext& context)>;

/// One guidance law as the registry holds it: what `wayguide run --list-guidance`, the CLI's
/// choices, the docs table and the contract tests read.
struct GuidanceLaw {
  std::string name;         ///< as scenario files, campaign files and --guidance name it
  std::string description;  ///< one line for --help and --list-guidance
  GuidanceBuilder build;    ///< reads guidance.<name> and builds the law
  /// The law's flights hold a lock shared by the whole process (the MPC's Ipopt/MUMPS), so that
  /// threads do not make its campaigns faster but worker processes do.
  bool process_serialized = false;
};

class GuidanceRegistry {
 public:
  /// The registry with every law the core has (agsmc, unsupervised and their variants): the
  /// WAYGUIDE_GUIDANCE_LAW lines of the io library's sources.
  static GuidanceRegistry with_core_laws();

  /// Adds (or replaces) a law.
  void add(GuidanceLaw law);
  void add(const std::string& name, const std::string& description, GuidanceBuilder builder) {
    add(GuidanceLaw{name, description, std::move(builder)});
  }
  bool contains(const std::string& name) const { return laws_.count(name) > 0; }
  bool process_serialized(const std::string& name) const {
    const auto it = laws_.find(name);
    return it != laws_.end() && it->second.process_serialized;
  }
  /// Every law's name, sorted.
  std::vector<std::string> names() const;
  /// "a, b, c": the names for messages and help texts.
  std::string names_text() const;
  const std::string& description(const std::string& name) const;

  /// Builds `name` from `params` (the scenario's guidance.<name> mapping, possibly empty);
  /// throws ConfigError for an unknown name or a bad parameter.
  std::unique_ptr<Guidance> build(const std::string& name, config::YamlMap& params,
                                  const GuidanceContext& context) const;

 private:
  std::map<std::string, GuidanceLaw> laws_;
};

}  // namespace wayguide::scenario

/// Registers a guidance law: one line, in the law's own source file, at namespace scope outside
/// any namespace:
///
///     WAYGUIDE_GUIDANCE_LAW(my_law, {"my_law", "what it is, one line", build_my_law});
///
/// `id` (an identifier, unique in the program) names the registration function
/// `wayguide_guidance_law_<id>`; CMake lists every such line of a library's sources
/// (cmake/plugins.cmake), and the library's registry calls them all, so nothing else names the
/// law. The rest is a wayguide::scenario::GuidanceLaw, braced or returned by a function.
#define WAYGUIDE_GUIDANCE_LAW(id, ...)                                                \
  void wayguide_guidance_law_##id(::wayguide::scenario::GuidanceRegistry& registry);  \
  void wayguide_guidance_law_##id(::wayguide::scenario::GuidanceRegistry& registry) { \
    registry.add(__VA_ARGS__);                                                        \
  }                                                                                   \
  static_assert(true, "WAYGUIDE_GUIDANCE_LAW ends with a semicolon")
