// Identified model → guidance → flight, on the full 6-DOF simulator (the closed loop).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "six_dof_flight.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/guidance/agsmc.hpp"

namespace wayguide::estimators {
namespace {

using testing::excitation_flight;
using testing::ExcitationFlight;

PreprocessOptions after_climb() {
  PreprocessOptions pre;
  pre.detect_motion = false;
  pre.t_begin = 3.0;  // the climb to the hover point is not part of the excitation
  return pre;
}

/// Identified once for all tests of this file (≈ 1 s).
struct IdentifiedFlight {
  Identification paper;   ///< the paper's structure, what the AGSMC designs on
  Identification lagged;  ///< with delay and lag: the better predictor
  FlightRecord held_out;
  Identification windy_paper;   ///< d̂ of a disturbed flight under the paper-structure gains
  Identification windy_lagged;  ///< the same under the lagged model
};

const IdentifiedFlight& identified() {
  static const IdentifiedFlight f = [] {
    IdentifiedFlight out;
    ExcitationFlight calm;
    calm.paper_disturbance = false;
    const auto [id, val] = preprocess(excitation_flight(calm), after_climb());
    ExcitationFlight other = calm;
    other.seed = 2;
    out.held_out = preprocess_whole(excitation_flight(other), after_climb());
    IdentifyOptions o;
    out.paper = identify(id, val, o);
    o.model.delay = true;
    o.model.lag = true;
    out.lagged = identify(id, val, o);
    evaluate_other_flight(out.lagged, out.held_out);
    // ρ̂ from a flight under the paper's disturbance, with the gains of the calm flight. The
    // lagged model is used for it: the paper's structure leaves the attitude loop's lag in d̂
    // (ρ̂ ≈ 0.24 on a calm flight), the lagged one leaves ≈ 0.05, so its d̂ is the disturbance.
    ExcitationFlight windy;
    windy.seed = 3;
    out.windy_paper = out.paper;
    const FlightRecord w = preprocess_whole(excitation_flight(windy), after_climb());
    estimate_disturbance(out.windy_paper, w);
    out.windy_lagged = out.lagged;
    estimate_disturbance(out.windy_lagged, w);
    return out;
  }();
  return f;
}

ReducedModelGains gains_of(const Identification& fit) {
  ReducedModelGains g;
  for (int c = 0; c < 4; ++c) {
    g.stiffness[c] = fit.channels[c].value[kStiffness];
    g.damping[c] = fit.channels[c].value[kDamping];
  }
  return g;
}

RunResult fly_paper(const ReducedModelGains& model, const Eigen::Vector3d& kappa0) {
  scenario::Scenario sc = scenario::paper_scenario();
  AgsmcParams p;
  p.kappa0 = kappa0;
  AgsmcGuidance guidance(p, model);
  auto disturbance = scenario::build_disturbance(sc);
  return simulate(sc.sim, guidance, *disturbance);
}

TEST(IdentificationClosedLoop, LaggedModelPredictsHeldOutSixDofFlightUnder5Percent) {
  const auto& f = identified();
  for (const auto& ch : f.lagged.channels) {
    SCOPED_TRACE(ch.name);
    ASSERT_TRUE(ch.other_flight.has_value());
    EXPECT_LT(ch.other_flight->nrmse_position, 0.05);
    EXPECT_LT(ch.validation.nrmse_position, 0.05);
  }
}

TEST(IdentificationClosedLoop, HeadingAndHeightGainsAreNearNominalOnSixDofFlight) {
  // z and heading have no attitude loop in between: the reduced model is nearly exact there.
  const auto& f = identified();
  for (int c : {2, 3}) {
    EXPECT_NEAR(f.paper.channels[c].value[kStiffness], 3.0, 0.15);
    EXPECT_NEAR(f.paper.channels[c].value[kDamping], 4.5, 0.2);
  }
}

TEST(IdentificationClosedLoop, AgsmcOnIdentifiedGainsTracksWithin10PercentOfNominal) {
  const auto& f = identified();
  const RunResult nominal = fly_paper(ReducedModelGains{}, Eigen::Vector3d::Zero());
  const RunResult ident = fly_paper(gains_of(f.paper), Eigen::Vector3d::Zero());
  ASSERT_EQ(nominal.status, MissionStatus::Completed) << nominal.reason;
  ASSERT_EQ(ident.status, MissionStatus::Completed) << ident.reason;
  EXPECT_LT(std::abs(ident.metrics.rms_tracking_error_m - nominal.metrics.rms_tracking_error_m),
            0.10 * nominal.metrics.rms_tracking_error_m);
}

TEST(IdentificationClosedLoop, KappaFromRhoHatShrinksTheEarlyExcursion) {
  const auto& f = identified();
  const ReducedModelGains g = gains_of(f.paper);
  ASSERT_GT(f.windy_lagged.disturbance.rho, 0.0);
  // κ(0) from the proof of Prop. 1 as kappa0_from_rho makes it: each channel's bound times its
  // input gain, with a margin. Margin 1: at 1.2 the paper scenario's switching chatters the
  // attitude loop into divergence after ~20 s (docs/identification.md), whatever the early
  // excursion.
  const double margin = 1.0;
  Eigen::Vector4d b;
  for (int c = 0; c < 4; ++c) b[c] = f.windy_lagged.channels[c].disturbance_bound;
  const Eigen::Vector3d kappa0(margin * std::hypot(g.stiffness[0] * b[0], g.stiffness[1] * b[1]),
                               margin * g.stiffness[2] * b[2], margin * g.stiffness[3] * b[3]);
  const RunResult from_zero = fly_paper(g, Eigen::Vector3d::Zero());
  const RunResult from_rho = fly_paper(g, kappa0);
  ASSERT_EQ(from_zero.status, MissionStatus::Completed) << from_zero.reason;
  ASSERT_EQ(from_rho.status, MissionStatus::Completed) << from_rho.reason;
  EXPECT_LT(from_rho.metrics.max_tracking_error_first_5s_m,
            0.5 * from_zero.metrics.max_tracking_error_first_5s_m);
}

TEST(IdentificationClosedLoop, RhoHatOfLaggedModelMatchesThePaperDisturbance) {
  // The paper's disturbance, input-referred, as the closed loop feels it: γ = f_d/(m K3) =
  // 0.2/3 sin t per axis and β = τ_d/(J33 K1,33) = 0.01/(0.03·3) sin 2t, plus the tilt the
  // torque causes, which turns thrust sideways. Measured on the true state at hover
  // (experiments/identified/effective_truth.py): max ‖(γ, β)‖ = 0.167, per-channel maxima
  // (0.110, 0.110, 0.067, 0.114), whose norm is 0.204. ρ̂ = ‖b‖ bounds the former and, with exact
  // per-channel bounds, would equal the latter.
  const auto& f = identified();
  EXPECT_GT(f.windy_lagged.disturbance.rho, 0.9 * 0.167);
  EXPECT_LT(f.windy_lagged.disturbance.rho, 1.1 * 0.204);
  // On a calm flight the lagged model leaves far less unexplained than the paper's structure.
  EXPECT_LT(f.lagged.disturbance.rho, 0.5 * f.paper.disturbance.rho);
}

}  // namespace
}  // namespace wayguide::estimators
