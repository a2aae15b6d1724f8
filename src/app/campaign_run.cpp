// One run of a campaign: its flight, its row of runs.csv (the columns), its compact trajectory.
#include "wayguide/app/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/csv.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide::app {

using config::csv_field;
using config::csv_number;
using config::csv_quoted;
using config::format_number;
using scenario::GuidanceRegistry;
using scenario::parse_scenario;
using scenario::Scenario;

namespace {

// ---- the trajectory of one run, compact ---------------------------------------------------

class TrajectoryRecorder final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    if (first_) {
      first_ = false;
      if (r.signal_info)
        signals_ = SignalColumns(*r.signal_info, timeseries_signal_columns(), fixed_columns());
    }
    out_ += format_number(r.t);
    const auto put = [this](double v) { out_ += ',' + csv_number(v); };
    for (int i = 0; i < 3; ++i) put(r.state.r_g[i]);
    put(angles123_from_dcm(r.state.D_bg).z());
    for (int i = 0; i < 4; ++i) put(r.reference.eta[i]);
    for (int i = 0; i < 3; ++i) put(r.command.position_g[i]);
    put(r.command.heading);
    // κ and the super-twisting's α: different gains in different units, each in its columns.
    for (std::size_t j = kFirstGainColumn; j < timeseries_signal_columns().size(); ++j)
      put(signals_.known(r.signals, j));
    for (std::size_t j = 0; j < signals_.extra_names().size(); ++j)
      put(signals_.extra(r.signals, j));
    out_ += '\n';
  }
  std::vector<std::string> columns() const {
    std::vector<std::string> c = fixed_columns();
    c.insert(c.end(), timeseries_signal_columns().begin() + kFirstGainColumn,
             timeseries_signal_columns().end());
    c.insert(c.end(), signals_.extra_names().begin(), signals_.extra_names().end());
    return c;
  }
  std::string csv() const { return csv_header(columns()) + out_; }
  std::string units_json() const { return signals_.units_json(columns()); }

 private:
  static const std::vector<std::string>& fixed_columns() {
    static const std::vector<std::string> c = {
        "t",     "r_x",     "r_y",       "r_z",       "alpha3",    "eta_x",      "eta_y",
        "eta_z", "eta_psi", "command_x", "command_y", "command_z", "command_psi"};
    return c;
  }
  // Of timeseries_signal_columns(), this compact file keeps the adaptive gains (κ, α, from
  // kFirstGainColumn) and leaves out the sliding variables; the law's own signals follow them.

  std::string out_;
  bool first_ = true;
  SignalColumns signals_;
};

}  // namespace

const std::vector<std::string>& campaign_columns() {
  static const std::vector<std::string> columns = {"run",
                                                   "scenario",
                                                   "setting",
                                                   "parameter",
                                                   "value",
                                                   "guidance",
                                                   "seed",
                                                   "status",
                                                   "waypoints_reached",
                                                   "waypoints_total",
                                                   "completion_time_s",
                                                   "rms_tracking_error_m",
                                                   "rms_tracking_error_after_first_waypoint_m",
                                                   "max_tracking_error_m",
                                                   "max_tracking_error_first_5s_m",
                                                   "rms_heading_error_rad",
                                                   "command_total_variation_x",
                                                   "command_total_variation_y",
                                                   "command_total_variation_z",
                                                   "command_total_variation_psi",
                                                   "max_tilt_rad",
                                                   "rotor_saturation_steps",
                                                   "min_clearance_m",
                                                   "flight_time_s",
                                                   "kappa_final_1",
                                                   "kappa_final_2",
                                                   "kappa_final_3",
                                                   "alpha_final_1",
                                                   "alpha_final_2",
                                                   "alpha_final_3",
                                                   "adaptive_gain",
                                                   "adaptive_gains_at_cap",
                                                   "adaptive_gain_time_at_cap_s",
                                                   "initial_speed_m_s",
                                                   "initial_offset_m",
                                                   "reason",
                                                   "config_hash"};
  return columns;
}

std::size_t campaign_column(const std::string& name) {
  const auto& columns = campaign_columns();
  const auto at = std::find(columns.begin(), columns.end(), name);
  if (at == columns.end()) throw std::logic_error("runs.csv has no column '" + name + "'");
  return static_cast<std::size_t>(at - columns.begin());
}

CampaignRowResult run_campaign_entry(const Campaign& campaign, const CampaignRun& run,
                                     const GuidanceRegistry& registry,
                                     const PreparedScenario* prepared) {
  const CampaignCombination& combo = campaign.combinations.at(run.combination);
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  std::string status;
  TrajectoryRecorder trajectory;
  double initial_speed = std::nan("");
  double initial_offset = std::nan("");
  try {
    const SharedScenario* shared = prepared ? prepared->scenario.get() : combo.resolved.get();
    // A combination made without load_campaign (no parsed scenario) is parsed here.
    Scenario sc = shared ? shared->copy() : parse_scenario(combo.yaml, combo.scenario_file);
    sc.sim.seed = run.seed;
    combo.initial.apply(run.seed, sc.sim);
    initial_speed = sc.sim.initial_velocity.norm();
    initial_offset = sc.sim.initial_position_offset.norm();
    if (prepared && !prepared->error.empty()) throw std::runtime_error(prepared->error);
    // A setting's own measurement replaces the scenario's; without one the scenario's holds.
    if (!combo.measurement.ideal()) sc.measurement = combo.measurement;
    Flight flight(sc, run.method, registry);
    result = flight.fly(run.record_trajectory ? &trajectory : nullptr);
    status = to_string(result.status);
  } catch (const std::exception& e) {
    result = RunResult{};
    result.reason = e.what();
    status = "error";
  }
  const RunMetrics& m = result.metrics;

  CampaignRowResult out;
  out.success = status == "completed";
  out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string& row = out.row;
  row = std::to_string(run.index);
  const auto text = [&row](const std::string& s) { row += ',' + csv_field(s); };
  const auto num = [&row](double v) { row += ',' + csv_number(v); };
  text(combo.scenario);
  text(combo.setting);
  text(combo.parameter);
  text(combo.value);
  text(run.method);
  row += ',' + std::to_string(run.seed);
  text(status);
  row += ',' + std::to_string(m.waypoints_reached) + ',' + std::to_string(m.waypoints_total);
  const bool all_reached = m.waypoints_total > 0 && m.waypoints_reached == m.waypoints_total &&
                           !m.waypoint_reach_time_s.empty();
  num(all_reached ? m.waypoint_reach_time_s.back() : std::nan(""));
  num(m.rms_tracking_error_m);
  num(m.rms_tracking_error_after_first_waypoint_m);
  num(m.max_tracking_error_m);
  num(m.max_tracking_error_first_5s_m);
  num(m.rms_heading_error_rad);
  for (double tv : m.command_total_variation) num(tv);
  num(m.max_tilt_rad);
  row += ',' + std::to_string(m.rotor_saturation_steps);
  num(m.min_clearance_m);
  num(m.flight_time_s);
  // κ and the super-twisting's α are different gains in different units: each has its columns.
  for (const bool alpha : {false, true}) {
    const bool mine = (m.adaptive_gain == "alpha") == alpha;
    for (std::size_t i = 0; i < 3; ++i)
      num(mine && i < m.adaptive_gain_final.size() ? m.adaptive_gain_final[i] : std::nan(""));
  }
  text(m.adaptive_gain);
  row += ',' + (m.adaptive_gain.empty() ? std::string() : std::to_string(m.adaptive_gains_at_cap));
  num(m.adaptive_gain.empty() ? std::nan("") : m.adaptive_gain_time_at_cap_s);
  num(initial_speed);
  num(initial_offset);
  row += ',' + csv_quoted(result.reason);
  row += ',' + run.hash;
  if (run.record_trajectory && status != "error") {
    out.trajectory_csv = trajectory.csv();
    out.trajectory_units = trajectory.units_json();
  }
  return out;
}

}  // namespace wayguide::app
