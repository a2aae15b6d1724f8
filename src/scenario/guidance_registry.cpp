#include "wayguide/scenario/guidance_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "wayguide/config/field_reader.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/excitation.hpp"
#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/guidance/switching_gain_limit.hpp"

namespace wayguide::scenario {

using config::parse_yaml_text;

using config::ConfigError;
using config::YamlMap;
namespace {

// The identification flight (include/wayguide/guidance/excitation.hpp).
ExcitationParams read_excitation(YamlMap& p) {
  ExcitationParams e;
  e.type = p.choice("type", "prbs", {"prbs", "chirp"}) == "chirp" ? ExcitationType::Chirp
                                                                  : ExcitationType::Prbs;
  e.amplitude = p.vector("amplitude", e.amplitude, 4);
  if (p.has("centre")) {
    e.centre = p.vector("centre", e.centre, 4);
    e.centre_at_first_waypoint = false;
  }
  e.start_time = p.nonnegative("start_time", e.start_time);
  e.prbs_hold = p.positive("prbs_hold", e.prbs_hold);
  e.chirp_f0 = p.positive("chirp_f0", e.chirp_f0);
  e.chirp_f1 = p.positive("chirp_f1", e.chirp_f1);
  e.chirp_duration = p.positive("chirp_duration", e.chirp_duration);
  e.seed = p.unsigned_integer("seed", e.seed);
  try {
    e.validate();
  } catch (const std::invalid_argument& err) {
    p.fail_here(err.what());
  }
  return e;
}

// κ(0) at the bound the log implies, so that the sliding mode holds from t = 0. The proof of
// Prop. 1 needs κ1 > ‖B1 γ‖, κ2 > B2 |γz|, κ3 > B3 |β| with B1 = diag(K3,11, K3,22),
// B2 = K3,33, B3 = K1,33. With each channel's own bound b (identify's disturbance_bound):
// κ1 = m ‖(K3,11 b_x, K3,22 b_y)‖₂, κ2 = m K3,33 b_z, κ3 = m K1,33 b_ψ. With one bound ρ on the
// whole vector: κ1 = m ‖B1‖ ρ (the induced 2-norm, max(K3,11, K3,22)), κ2 = m K3,33 ρ,
// κ3 = m K1,33 ρ.
Eigen::Vector3d kappa0_from_rho(YamlMap& p, const GuidanceContext& ctx) {
  YamlMap k = p.map("kappa0_from_rho");
  const double margin = k.positive("margin", 1.0);
  const bool given = k.has("rho");
  const double rho = given ? k.nonnegative("rho", 0.0) : ctx.rho_hat;
  k.finish();
  const Eigen::Vector4d& K = ctx.model.stiffness;
  const Eigen::Vector4d& b = ctx.channel_rho_hat;
  Eigen::Vector3d kappa = Eigen::Vector3d::Zero();
  std::string source;
  if (!given && (b.array() >= 0.0).any()) {
    // A channel the model file could not identify has no bound: its κ(0) stays at zero, the
    // adaptive law alone, as in the nominal design.
    if (b[0] >= 0.0 && b[1] >= 0.0) kappa[0] = Eigen::Vector2d(K[0] * b[0], K[1] * b[1]).norm();
    if (b[2] >= 0.0) kappa[1] = K[2] * b[2];
    if (b[3] >= 0.0) kappa[2] = K[3] * b[3];
    source = fmt::format(
        "the per-channel bounds ({}, {}, {}, {}; negative: not identified, "
        "kappa(0) = 0 there)",
        b[0], b[1], b[2], b[3]);
  } else if (rho >= 0.0) {
    kappa << K.head<2>().maxCoeff() * rho, K[2] * rho, K[3] * rho;
    source = fmt::format("rho = {}", rho);
  } else {
    p.fail("kappa0_from_rho",
           "no disturbance bound known: give kappa0_from_rho.rho or guidance_model.from_file "
           "with a rho");
  }
  kappa *= margin;
  // What no vehicle can give is an error, not a flight: a lateral switching gain of g or more
  // asks for a tilt of 45° or more from the switching term alone, and a vertical one beyond what
  // the rotors can add to hover (or beyond g, which would cut the thrust to zero) cannot be met.
  // Such a bound is almost always sensor noise left in d̂, not a disturbance.
  const double g = ctx.gravity;
  const double climb = ctx.max_total_thrust > 0.0 ? ctx.max_total_thrust / ctx.vehicle_mass - g
                                                  : std::numeric_limits<double>::infinity();
  const double vertical = std::min(g, climb);
  const auto implausible = [&](const std::string& why) {
    p.fail(
        "kappa0_from_rho",
        fmt::format("kappa(0) = ({:.4g}, {:.4g}, {:.4g}) from {} (margin {}) is implausible: {}; "
                    "a bound this large is usually sensor noise left in the identified "
                    "disturbance (identify with a lower disturbance cutoff, or give "
                    "kappa0_from_rho.rho)",
                    kappa[0], kappa[1], kappa[2], source, margin, why));
  };
  if (!kappa.allFinite()) implausible("it is not finite");
  if (kappa[0] >= g)
    implausible(
        fmt::format("kappa1(0) = {:.4g} m/s^2 >= g = {} m/s^2 would ask for a tilt of "
                    "45 deg or more from the switching term alone",
                    kappa[0], g));
  if (kappa[1] >= vertical)
    implausible(
        fmt::format("kappa2(0) = {:.4g} m/s^2 exceeds the {:.4g} m/s^2 the rotors can "
                    "add to or take from hover",
                    kappa[1], vertical));
  return kappa;
}

// The fixed-gain SMC's κ from a known disturbance bound (docs/campaigns.md): a force bound F
// (N per ground axis) and a torque bound τ (N m per body axis) give the bounds on σ̇ of
// ‖(F, F)‖/m, F/m and τ/J33, times a margin; kappa0 or kappa0_from_rho still override.
Eigen::Vector3d kappa0_from_known_bound(YamlMap b, const GuidanceContext& ctx) {
  KnownDisturbanceBound k;
  config::read_fields(b, k);  // its field list: force, torque, yaw_inertia, margin
  b.finish();
  return k.margin * Eigen::Vector3d(std::sqrt(2.0) * k.force / ctx.vehicle_mass,
                                    k.force / ctx.vehicle_mass, k.torque / k.yaw_inertia);
}

// The x–y switching gain past which the inner loops lose stability: ε1 g* (m/s²).
double kappa1_stability_limit(const AgsmcParams& a, const GuidanceContext& ctx) {
  return a.epsilon[0] * lateral_switching_gain_limit(LateralLoop::of(
                            ctx.inner_loop, a.C1, ctx.rotor_time_constant, ctx.step));
}

// Reads one mapping of AGSMC parameters over `a`: a preset's, then the scenario's.
AgsmcParams read_agsmc(YamlMap& p, const GuidanceContext& ctx, AgsmcParams a) {
  if (p.has("known_bound")) a.kappa0 = kappa0_from_known_bound(p.map("known_bound"), ctx);
  else p.node("known_bound");
  config::read_fields(p, a);  // its field list: C1 .. kappa1_ceiling, each with its rule
  if (p.has("kappa0_from_rho")) a.kappa0 = kappa0_from_rho(p, ctx);
  else p.node("kappa0_from_rho");
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    p.fail_here(e.what());
  }
  return a;
}

// The AGSMC and its design choices one at a time (docs/campaigns.md) are one law with presets:
// a preset is a mapping of AGSMC parameters read before the scenario's guidance.<name>, which
// overrides it key by key. Add a variant: one row here and its registration line below.
struct AgsmcPreset {
  const char* name;
  const char* description;
  const char* parameters;  // YAML flow mapping
};
constexpr AgsmcPreset kAgsmcPresets[] = {
    {AgsmcGuidance::kName, "adaptive global sliding-mode guidance (the paper, docs/model.md §5)",
     "{}"},
    {"asmc",
     "conventional adaptive SMC, s = sigma (Huang et al. 2008): AGSMC without the global term",
     "{global: false}"},
    {"smc_fixed", "fixed-gain SMC (gamma = 0), kappa from the known disturbance bound",
     "{gamma: [0, 0, 0], known_bound: {}}"},
    {"agsmc_unit", "AGSMC with the unit-vector s/max(|s|, eps) in the x-y channel",
     "{saturation: unit_vector}"},
    {"agsmc_capped",
     "AGSMC with kappa1 capped at 0.8 of the inner loops' stability limit (docs/guidance.md)",
     "{kappa1_ceiling: 0.8}"},
    {"agsmc_id", "AGSMC whose gains also come down inside the layer (Plestan et al. 2010)",
     "{adaptation: increase_decrease}"},
    {"agsmc_leak", "AGSMC with leakage: the gains relax back to kappa_min (sigma-modification)",
     "{adaptation: leakage}"},
    {"asmc_capped", "agsmc_capped without the global term", "{kappa1_ceiling: 0.8, global: false}"},
    {"asmc_id", "agsmc_id without the global term",
     "{adaptation: increase_decrease, global: false}"},
    {"asmc_leak", "agsmc_leak without the global term", "{adaptation: leakage, global: false}"},
};

GuidanceLaw agsmc_preset(const std::string& name) {
  const auto* preset = std::find_if(std::begin(kAgsmcPresets), std::end(kAgsmcPresets),
                                    [&name](const AgsmcPreset& p) { return name == p.name; });
  if (preset == std::end(kAgsmcPresets))
    throw std::logic_error("no AGSMC preset '" + name + "' in kAgsmcPresets");
  const std::string parameters = preset->parameters;
  return {name, preset->description,
          [name, parameters](YamlMap& p, const GuidanceContext& ctx) -> std::unique_ptr<Guidance> {
            const std::string where = "<preset " + name + ">";
            YamlMap defaults(parse_yaml_text(parameters, where), where, "guidance." + name);
            const AgsmcParams a = read_agsmc(defaults, ctx, AgsmcParams{});
            defaults.finish();
            const AgsmcParams params = read_agsmc(p, ctx, a);
            const double limit = kappa1_stability_limit(params, ctx);
            // A κ1(0) from a bound past the limit cannot fly under a law that never lowers it.
            if (p.has("kappa0_from_rho") && params.adaptation == Adaptation::Monotonic &&
                params.kappa0[0] > limit)
              p.fail("kappa0_from_rho",
                     fmt::format("kappa1(0) = {:.4g} m/s^2 exceeds the {:.4g} m/s^2 the inner "
                                 "loops tolerate (kappa1/epsilon1 = {:.4g} 1/s past the stability "
                                 "limit {:.4g} 1/s, docs/guidance.md), and adaptation: monotonic "
                                 "never lowers it; a larger epsilon1, a smaller margin, or a law "
                                 "whose gain comes down would fly",
                                 params.kappa0[0], limit, params.kappa0[0] / params.epsilon[0],
                                 limit / params.epsilon[0]));
            try {
              return std::make_unique<AgsmcGuidance>(params, ctx.model, name, limit);
            } catch (const std::invalid_argument& e) {
              p.fail_here(e.what());
            }
          }};
}

SuperTwistingParams read_super_twisting(YamlMap& p) {
  SuperTwistingParams a;
  config::read_fields(p, a);  // its field list: every key, rule and default
  try {                       // alpha_min <= alpha0 <= alpha_max
    a.validate();
  } catch (const std::invalid_argument& e) {
    p.fail_here(e.what());
  }
  return a;
}

}  // namespace

void GuidanceRegistry::add(GuidanceLaw law) {
  const std::string name = law.name;
  laws_[name] = std::move(law);
}

std::vector<std::string> GuidanceRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, law] : laws_) out.push_back(name);
  return out;
}

std::string GuidanceRegistry::names_text() const {
  std::string known;
  for (const auto& [name, law] : laws_) known += (known.empty() ? "" : ", ") + name;
  return known;
}

const std::string& GuidanceRegistry::description(const std::string& name) const {
  return laws_.at(name).description;
}

std::unique_ptr<Guidance> GuidanceRegistry::build(const std::string& name, YamlMap& params,
                                                  const GuidanceContext& context) const {
  const auto it = laws_.find(name);
  if (it == laws_.end())
    throw ConfigError("unknown guidance law '" + name + "' (known: " + names_text() + ")");
  std::unique_ptr<Guidance> g = it->second.build(params, context);
  params.finish();
  return g;
}

}  // namespace wayguide::scenario

// The list of the scenario library's WAYGUIDE_GUIDANCE_LAW lines (generated; cmake/plugins.cmake).
void wayguide_core_guidance_laws(wayguide::scenario::GuidanceRegistry& registry);

namespace wayguide::scenario {

GuidanceRegistry GuidanceRegistry::with_core_laws() {
  GuidanceRegistry r;
  wayguide_core_guidance_laws(r);
  return r;
}

}  // namespace wayguide::scenario

// ---- the core's laws, one registration line each ----------------------------------------------

using wayguide::config::YamlMap;
using wayguide::scenario::agsmc_preset;
using wayguide::scenario::GuidanceContext;

WAYGUIDE_GUIDANCE_LAW(agsmc, agsmc_preset(wayguide::AgsmcGuidance::kName));
WAYGUIDE_GUIDANCE_LAW(asmc, agsmc_preset("asmc"));
WAYGUIDE_GUIDANCE_LAW(smc_fixed, agsmc_preset("smc_fixed"));
WAYGUIDE_GUIDANCE_LAW(agsmc_unit, agsmc_preset("agsmc_unit"));
WAYGUIDE_GUIDANCE_LAW(agsmc_capped, agsmc_preset("agsmc_capped"));
WAYGUIDE_GUIDANCE_LAW(agsmc_id, agsmc_preset("agsmc_id"));
WAYGUIDE_GUIDANCE_LAW(agsmc_leak, agsmc_preset("agsmc_leak"));
WAYGUIDE_GUIDANCE_LAW(asmc_capped, agsmc_preset("asmc_capped"));
WAYGUIDE_GUIDANCE_LAW(asmc_id, agsmc_preset("asmc_id"));
WAYGUIDE_GUIDANCE_LAW(asmc_leak, agsmc_preset("asmc_leak"));
WAYGUIDE_GUIDANCE_LAW(super_twisting,
                      {wayguide::SuperTwistingGuidance::kName,
                       "adaptive super-twisting (continuous second-order sliding mode)",
                       [](YamlMap& p, const GuidanceContext& ctx) {
                         return std::make_unique<wayguide::SuperTwistingGuidance>(
                             wayguide::scenario::read_super_twisting(p), ctx.model);
                       }});
WAYGUIDE_GUIDANCE_LAW(excitation,
                      {wayguide::ExcitationGuidance::kName,
                       "PRBS or chirp setpoint around the hover point, for identification flights",
                       [](YamlMap& p, const GuidanceContext&) {
                         return std::make_unique<wayguide::ExcitationGuidance>(
                             wayguide::scenario::read_excitation(p));
                       }});
WAYGUIDE_GUIDANCE_LAW(unsupervised, {wayguide::UnsupervisedGuidance::kName,
                                     "r̄ = η_{1:3}, ψ̄ = η4 (the paper's Fig. 4 baseline)",
                                     [](YamlMap& /*p*/, const GuidanceContext& /*ctx*/) {
                                       return std::make_unique<wayguide::UnsupervisedGuidance>();
                                     }});
