// The 6-DOF identification experiment of docs/identification.md: excitation flights of the
// paper's vehicle → identified reduced model → AGSMC on the paper scenario. Prints the figures
// the docs quote. Run: build/bench/estimators/identification_experiment
#include <chrono>
#include <cstdio>

#include "../../tests/estimators/six_dof_flight.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/guidance/agsmc.hpp"

using namespace wayguide;
using namespace wayguide::estimators;
using wayguide::estimators::testing::excitation_flight;
using wayguide::estimators::testing::ExcitationFlight;

static RunResult fly(const ReducedModelGains& m, const Eigen::Vector3d& k0) {
  scenario::Scenario sc = scenario::paper_scenario();
  AgsmcParams p;
  p.kappa0 = k0;
  AgsmcGuidance g(p, m);
  auto d = scenario::build_disturbance(sc);
  return simulate(sc.sim, g, *d);
}

static ReducedModelGains gains(const Identification& f) {
  ReducedModelGains g;
  for (int c = 0; c < 4; ++c) {
    g.stiffness[c] = f.channels[c].value[kStiffness];
    g.damping[c] = f.channels[c].value[kDamping];
  }
  return g;
}

static void print_fit(const char* title, const Identification& f) {
  std::printf("%s (rho %.4f, quantile %.2f: %.4f)\n", title, f.disturbance.rho,
              f.disturbance.quantile_level, f.disturbance.rho_quantile);
  for (const auto& c : f.channels) {
    std::printf("  %-8s k %.3f ± %.3f  c %.3f ± %.3f  delay %.3f  lag %.3f  NRMSE val %.4f/%.4f",
                c.name.c_str(), c.value[kStiffness], c.standard_error[kStiffness],
                c.value[kDamping], c.standard_error[kDamping], c.value[kDelay], c.value[kLag],
                c.validation.nrmse_position, c.validation.nrmse_tracking_error);
    if (c.other_flight) {
      std::printf("  other %.4f/%.4f", c.other_flight->nrmse_position,
                  c.other_flight->nrmse_tracking_error);
    }
    std::printf("  d_max %.4f\n", c.disturbance_max);
  }
}

int main() {
  PreprocessOptions pre;
  pre.detect_motion = false;
  pre.t_begin = 3.0;
  ExcitationFlight calm;
  calm.paper_disturbance = false;
  const auto [id, val] = preprocess(excitation_flight(calm), pre);
  ExcitationFlight other = calm;
  other.seed = 2;
  const FlightRecord held_out = preprocess_whole(excitation_flight(other), pre);
  ExcitationFlight windy;
  windy.seed = 3;
  const FlightRecord w = preprocess_whole(excitation_flight(windy), pre);
  ExcitationFlight windy_id;  // identified under the disturbance itself
  const auto [wid, wval] = preprocess(excitation_flight(windy_id), pre);

  IdentifyOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  Identification paper = identify(id, val, o);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  evaluate_other_flight(paper, held_out);
  o.model.delay = o.model.lag = true;
  Identification lagged = identify(id, val, o);
  evaluate_other_flight(lagged, held_out);
  print_fit("paper structure, calm flight", paper);
  std::printf("  (identification of %.0f s at 100 Hz: %.0f ms wall)\n", id.duration(), ms);
  print_fit("paper structure + delay + lag, calm flight", lagged);
  Identification windy_fit = identify(wid, wval, IdentifyOptions{});
  print_fit("paper structure, identified under the paper disturbance", windy_fit);

  Identification paper_w = paper, lagged_w = lagged;
  estimate_disturbance(paper_w, w);
  estimate_disturbance(lagged_w, w);
  std::printf("rho-hat on a disturbed flight: paper gains %.4f, lagged gains %.4f (truth 0.141)\n",
              paper_w.disturbance.rho, lagged_w.disturbance.rho);

  const RunResult nominal = fly(ReducedModelGains{}, Eigen::Vector3d::Zero());
  const ReducedModelGains g = gains(paper);
  const RunResult ident = fly(g, Eigen::Vector3d::Zero());
  std::printf(
      "AGSMC paper scenario: nominal gains RMS %.4f m (first 5 s max %.4f), identified "
      "gains RMS %.4f m (first 5 s max %.4f), ratio %.3f\n",
      nominal.metrics.rms_tracking_error_m, nominal.metrics.max_tracking_error_first_5s_m,
      ident.metrics.rms_tracking_error_m, ident.metrics.max_tracking_error_first_5s_m,
      ident.metrics.rms_tracking_error_m / nominal.metrics.rms_tracking_error_m);
  for (double margin : {1.0, 1.2}) {
    for (const Identification* f : {&lagged_w, &paper_w}) {
      const double rho = f->disturbance.rho;
      const Eigen::Vector3d k0(margin * g.stiffness.head<2>().norm() * rho,
                               margin * g.stiffness[2] * rho, margin * g.stiffness[3] * rho);
      const RunResult r = fly(g, k0);
      std::printf(
          "  kappa0 from rho %.4f (%s), margin %.1f: kappa0 (%.3f %.3f %.3f) %s, first 5 s "
          "max %.4f m, RMS %.4f m %s\n",
          rho, f == &lagged_w ? "lagged" : "paper", margin, k0[0], k0[1], k0[2],
          to_string(r.status), r.metrics.max_tracking_error_first_5s_m,
          r.metrics.rms_tracking_error_m,
          r.status == MissionStatus::Completed ? "" : r.reason.c_str());
    }
  }
  return 0;
}
