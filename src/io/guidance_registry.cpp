#include "wayguide/io/guidance_registry.hpp"

#include <cmath>

#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/excitation.hpp"
#include "wayguide/guidance/super_twisting.hpp"

namespace wayguide::io {
namespace {

// The identification flight (issue 4, include/wayguide/guidance/excitation.hpp).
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

AgsmcParams read_agsmc(YamlMap& p, const GuidanceContext& ctx, AgsmcParams a) {
  a.C1 = p.positive_vector("C1", a.C1, 2);
  a.C2 = p.positive("C2", a.C2);
  a.C3 = p.positive("C3", a.C3);
  a.lambda = p.positive_vector("lambda", a.lambda, 3);
  a.gamma = p.vector("gamma", a.gamma, 3);
  a.kappa0 = p.vector("kappa0", a.kappa0, 3);
  a.epsilon = p.positive_vector("epsilon", a.epsilon, 3);
  const std::string sat = p.choice(
      "saturation", a.saturation == SaturationMode::Componentwise ? "componentwise" : "unit_vector",
      {"componentwise", "unit_vector"});
  a.saturation =
      sat == "componentwise" ? SaturationMode::Componentwise : SaturationMode::UnitVector;
  a.global = p.boolean("global", a.global);
  if (p.has("kappa0_from_rho")) {
    // κ(0) at the bound the log implies (the proof of Prop. 1: κ1 > ‖B1‖ρ, κ2 > B2ρ, κ3 > B3ρ),
    // so that the sliding mode holds from t = 0.
    YamlMap k = p.map("kappa0_from_rho");
    const double margin = k.positive("margin", 1.0);
    const double rho = k.has("rho") ? k.nonnegative("rho", 0.0) : ctx.rho_hat;
    k.finish();
    if (rho < 0.0)
      p.fail("kappa0_from_rho",
             "no disturbance bound known: give kappa0_from_rho.rho or guidance_model.from_file "
             "with a rho");
    const double b1 = ctx.model.stiffness.head<2>().maxCoeff();  // ‖diag(K3,11, K3,22)‖₂
    a.kappa0 = margin * rho * Eigen::Vector3d(b1, ctx.model.stiffness[2], ctx.model.stiffness[3]);
  } else {
    p.node("kappa0_from_rho");
  }
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    p.fail_here(e.what());
  }
  return a;
}

SuperTwistingParams read_super_twisting(YamlMap& p) {
  SuperTwistingParams a;
  a.C1 = p.positive_vector("C1", a.C1, 2);
  a.C2 = p.positive("C2", a.C2);
  a.C3 = p.positive("C3", a.C3);
  a.lambda = p.positive_vector("lambda", a.lambda, 3);
  a.global = p.boolean("global", a.global);
  a.alpha0 = p.vector("alpha0", a.alpha0, 3);
  a.alpha_min = p.vector("alpha_min", a.alpha_min, 3);
  a.alpha_max = p.vector("alpha_max", a.alpha_max, 3);
  a.alpha_rate = p.vector("alpha_rate", a.alpha_rate, 3);
  a.mu = p.vector("mu", a.mu, 3);
  a.beta_epsilon = p.vector("beta_epsilon", a.beta_epsilon, 3);
  a.beta_offset = p.vector("beta_offset", a.beta_offset, 3);
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    p.fail_here(e.what());
  }
  return a;
}

// The fixed-gain SMC's κ from a known disturbance bound (docs/campaigns.md): a force bound F
// (N per ground axis) and a torque bound τ (N m per body axis) give the bounds on σ̇ of
// ‖(F, F)‖/m, F/m and τ/J33, times a margin; kappa0 or kappa0_from_rho still override.
AgsmcParams fixed_gain_defaults(YamlMap& p, const GuidanceContext& ctx) {
  YamlMap b = p.map("known_bound");
  const double force = b.nonnegative("force", 0.2);
  const double torque = b.nonnegative("torque", 0.01);
  const double yaw_inertia = b.positive("yaw_inertia", 0.03);
  const double margin = b.positive("margin", 1.2);
  b.finish();
  AgsmcParams a;
  a.gamma.setZero();
  a.kappa0 = margin * Eigen::Vector3d(std::sqrt(2.0) * force / ctx.vehicle_mass,
                                      force / ctx.vehicle_mass, torque / yaw_inertia);
  return a;
}

}  // namespace

void GuidanceRegistry::add(const std::string& name, const std::string& description,
                           GuidanceBuilder builder) {
  builders_[name] = Entry{description, std::move(builder)};
}

std::vector<std::string> GuidanceRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, entry] : builders_) out.push_back(name);
  return out;
}

const std::string& GuidanceRegistry::description(const std::string& name) const {
  return builders_.at(name).description;
}

std::unique_ptr<Guidance> GuidanceRegistry::build(const std::string& name, YamlMap& params,
                                                  const GuidanceContext& context) const {
  const auto it = builders_.find(name);
  if (it == builders_.end()) {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("unknown guidance law '" + name + "' (known: " + known + ")");
  }
  std::unique_ptr<Guidance> g = it->second.builder(params, context);
  params.finish();
  return g;
}

GuidanceRegistry GuidanceRegistry::with_core_laws() {
  GuidanceRegistry r;
  r.add("agsmc", "adaptive global sliding-mode guidance (the paper, SPEC §5)",
        [](YamlMap& p, const GuidanceContext& ctx) {
          return std::make_unique<AgsmcGuidance>(read_agsmc(p, ctx, AgsmcParams{}), ctx.model,
                                                 "agsmc");
        });
  // The AGSMC's design choices one at a time (docs/campaigns.md).
  r.add("asmc",
        "conventional adaptive SMC, s = sigma (Huang et al. 2008): AGSMC without the global term",
        [](YamlMap& p, const GuidanceContext& ctx) {
          AgsmcParams a;
          a.global = false;
          return std::make_unique<AgsmcGuidance>(read_agsmc(p, ctx, a), ctx.model, "asmc");
        });
  r.add("smc_fixed", "fixed-gain SMC (gamma = 0), kappa from the known disturbance bound",
        [](YamlMap& p, const GuidanceContext& ctx) {
          const AgsmcParams a = fixed_gain_defaults(p, ctx);
          return std::make_unique<AgsmcGuidance>(read_agsmc(p, ctx, a), ctx.model, "smc_fixed");
        });
  r.add("agsmc_unit", "AGSMC with the unit-vector s/max(|s|, eps) in the x-y channel",
        [](YamlMap& p, const GuidanceContext& ctx) {
          AgsmcParams a;
          a.saturation = SaturationMode::UnitVector;
          return std::make_unique<AgsmcGuidance>(read_agsmc(p, ctx, a), ctx.model, "agsmc_unit");
        });
  r.add("super_twisting", "adaptive super-twisting (continuous second-order sliding mode)",
        [](YamlMap& p, const GuidanceContext& ctx) {
          return std::make_unique<SuperTwistingGuidance>(read_super_twisting(p), ctx.model);
        });
  r.add("excitation", "PRBS or chirp setpoint around the hover point, for identification flights",
        [](YamlMap& p, const GuidanceContext&) {
          return std::make_unique<ExcitationGuidance>(read_excitation(p));
        });
  r.add("unsupervised", "r̄ = η_{1:3}, ψ̄ = η4 (the paper's Fig. 4 baseline)",
        [](YamlMap& /*p*/, const GuidanceContext& /*ctx*/) {
          return std::make_unique<UnsupervisedGuidance>();
        });
  return r;
}

}  // namespace wayguide::io
