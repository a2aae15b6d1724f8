#include "wayguide/io/results.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wayguide/io/atomic_file.hpp"

namespace wayguide::io {
namespace {

void put(std::string& line, double v) {
  line += ',';
  if (std::isfinite(v)) line += fmt::format("{}", v);
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json list(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number_or_null(v));
  return out;
}

std::string cell(double v, int digits = 4) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string("–");
}

}  // namespace

std::string format_number(double value) { return fmt::format("{}", value); }

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns = {"t[s]",
                                                   "r_x[m]",
                                                   "r_y[m]",
                                                   "r_z[m]",
                                                   "v_x[m/s]",
                                                   "v_y[m/s]",
                                                   "v_z[m/s]",
                                                   "alpha1[rad]",
                                                   "alpha2[rad]",
                                                   "alpha3[rad]",
                                                   "w_x[rad/s]",
                                                   "w_y[rad/s]",
                                                   "w_z[rad/s]",
                                                   "cmd_x[m]",
                                                   "cmd_y[m]",
                                                   "cmd_z[m]",
                                                   "cmd_psi[rad]",
                                                   "eta_x[m]",
                                                   "eta_y[m]",
                                                   "eta_z[m]",
                                                   "eta_psi[rad]",
                                                   "eta_dot_x[m/s]",
                                                   "eta_dot_y[m/s]",
                                                   "eta_dot_z[m/s]",
                                                   "eta_dot_psi[rad/s]",
                                                   "eta_ddot_x[m/s^2]",
                                                   "eta_ddot_y[m/s^2]",
                                                   "eta_ddot_z[m/s^2]",
                                                   "eta_ddot_psi[rad/s^2]",
                                                   "s1_x[m/s]",
                                                   "s1_y[m/s]",
                                                   "s2[m/s]",
                                                   "s3[rad/s]",
                                                   "kappa1[m/s^2]",
                                                   "kappa2[m/s^2]",
                                                   "kappa3[rad/s^2]",
                                                   "waypoint[-]",
                                                   "rotor1[rad/s]",
                                                   "rotor2[rad/s]",
                                                   "rotor3[rad/s]",
                                                   "rotor4[rad/s]",
                                                   "sat1[-]",
                                                   "sat2[-]",
                                                   "sat3[-]",
                                                   "sat4[-]",
                                                   "alpha_xy[m^0.5/s^1.5]",
                                                   "alpha_z[m^0.5/s^1.5]",
                                                   "alpha_psi[rad^0.5/s^1.5]"};
  return columns;
}

const std::vector<std::string>& measured_timeseries_columns() {
  static const std::vector<std::string> columns = {
      "meas_r_x[m]",   "meas_r_y[m]",   "meas_r_z[m]",   "meas_v_x[m/s]",
      "meas_v_y[m/s]", "meas_v_z[m/s]", "meas_psi[rad]", "meas_psi_dot[rad/s]"};
  return columns;
}

std::string timeseries_header(bool measured) {
  std::string out;
  const auto& columns = timeseries_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  // The measured columns only when there was a measurement model: an ideal flight's file is
  // what it always was.
  if (measured)
    for (const std::string& c : measured_timeseries_columns()) out += "," + c;
  out += '\n';
  return out;
}

void append_timeseries_row(std::string& line, const StepRecord& r, bool measured) {
  line += fmt::format("{}", r.t);
  for (int i = 0; i < 3; ++i) put(line, r.state.r_g[i]);
  for (int i = 0; i < 3; ++i) put(line, r.state.v_g[i]);
  for (int i = 0; i < 3; ++i) put(line, r.euler[i]);
  for (int i = 0; i < 3; ++i) put(line, r.state.w_b[i]);
  for (int i = 0; i < 3; ++i) put(line, r.command.position_g[i]);
  put(line, r.command.heading);
  for (int i = 0; i < 4; ++i) put(line, r.reference.eta[i]);
  for (int i = 0; i < 4; ++i) put(line, r.reference.eta_dot[i]);
  for (int i = 0; i < 4; ++i) put(line, r.reference.eta_ddot[i]);
  const double nan = std::nan("");
  for (int i = 0; i < 4; ++i)
    put(line, r.diagnostics.has_sliding_variables ? r.diagnostics.sliding_variable[i] : nan);
  // κ and the super-twisting's α are different gains: each has its own columns.
  const bool kappa =
      r.diagnostics.has_switching_gains && r.diagnostics.gain == GuidanceDiagnostics::Gain::Kappa;
  const bool alpha =
      r.diagnostics.has_switching_gains && r.diagnostics.gain == GuidanceDiagnostics::Gain::Alpha;
  for (int i = 0; i < 3; ++i) put(line, kappa ? r.diagnostics.switching_gain[i] : nan);
  line += fmt::format(",{}", r.active_waypoint + 1);
  for (double w : r.state.rotor_speed) put(line, w);
  for (bool s : r.rotors.saturated) line += s ? ",1" : ",0";
  for (int i = 0; i < 3; ++i) put(line, alpha ? r.diagnostics.switching_gain[i] : nan);
  if (measured) {
    for (int i = 0; i < 3; ++i) put(line, r.measured_r_g[i]);
    for (int i = 0; i < 3; ++i) put(line, r.measured_v_g[i]);
    put(line, r.measured_heading);
    put(line, r.measured_heading_rate);
  }
  line += '\n';
}

void TimeseriesRecorder::on_step(const StepRecord& record) {
  if (rows_ == 0) measured_ = record.has_measurement;
  append_timeseries_row(body_, record, measured_);
  ++rows_;
}

std::string TimeseriesRecorder::csv() const { return timeseries_header(measured_) + body_; }

TimeseriesFileWriter::TimeseriesFileWriter(const std::filesystem::path& path,
                                           std::size_t log_every)
    : log_every_(log_every) {
  if (log_every == 0) throw std::invalid_argument("--log-every must be >= 1, got 0");
  file_ = std::make_unique<StreamedFile>(path);
}

TimeseriesFileWriter::~TimeseriesFileWriter() = default;

void TimeseriesFileWriter::write_row(const StepRecord& record) {
  if (rows_ == 0) {
    measured_ = record.has_measurement;
    file_->write(timeseries_header(measured_));
  }
  line_.clear();
  append_timeseries_row(line_, record, measured_);
  file_->write(line_);
  ++rows_;
}

void TimeseriesFileWriter::on_step(const StepRecord& record) {
  if (step_++ % log_every_ == 0) {
    write_row(record);
    skipped_.reset();
  } else {
    skipped_ = record;
  }
}

void TimeseriesFileWriter::finish() {
  if (skipped_) write_row(*skipped_);
  skipped_.reset();
  if (rows_ == 0) file_->write(timeseries_header(false));
  file_->commit();
}

nlohmann::json metrics_json(const std::string& scenario, const std::string& guidance,
                            std::uint64_t seed, const RunResult& result, bool reproducible) {
  const RunMetrics& m = result.metrics;
  nlohmann::json j;
  j["scenario"] = scenario;
  j["guidance"] = guidance;
  j["seed"] = seed;
  j["status"] = to_string(result.status);
  j["reason"] = result.reason;
  j["waypoints_total"] = m.waypoints_total;
  j["waypoints_reached"] = m.waypoints_reached;
  j["waypoint_reach_time_s"] = list(m.waypoint_reach_time_s);
  // κ and super-twisting's α are different gains in different units: never one key for both.
  j[m.adaptive_gain == "alpha" ? "alpha_final" : "kappa_final"] = list(m.adaptive_gain_final);
  if (!m.adaptive_gain.empty()) {
    j["adaptive_gain"] = m.adaptive_gain;
    j["adaptive_gains_at_cap"] = m.adaptive_gains_at_cap;
    j["adaptive_gain_time_at_cap_s"] = number_or_null(m.adaptive_gain_time_at_cap_s);
  }
  j["rms_tracking_error_m"] = number_or_null(m.rms_tracking_error_m);
  j["rms_tracking_error_after_first_waypoint_m"] =
      number_or_null(m.rms_tracking_error_after_first_waypoint_m);
  j["max_tracking_error_m"] = number_or_null(m.max_tracking_error_m);
  j["max_tracking_error_first_5s_m"] = number_or_null(m.max_tracking_error_first_5s_m);
  j["rms_heading_error_rad"] = number_or_null(m.rms_heading_error_rad);
  j["command_total_variation"] =
      list({m.command_total_variation.begin(), m.command_total_variation.end()});
  j["min_distance_to_waypoint_m"] = list(m.min_distance_to_waypoint_m);
  j["min_clearance_m"] = number_or_null(m.min_clearance_m);
  j["max_tilt_rad"] = number_or_null(m.max_tilt_rad);
  j["rotor_saturation_steps"] = m.rotor_saturation_steps;
  j["steps"] = m.steps;
  j["flight_time_s"] = number_or_null(m.flight_time_s);
  j["wall_time_s"] = reproducible ? nlohmann::json() : number_or_null(m.wall_time_s);
  for (const auto& [key, value] : m.guidance_statistics) {
    // Timing statistics depend on the machine: left out of reproducible files.
    if (reproducible && key.find("time") != std::string::npos) continue;
    nlohmann::json* node = &j;
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
      node = &(*node)[key.substr(start, dot - start)];
      start = dot + 1;
    }
    (*node)[key.substr(start)] = number_or_null(value);
  }
  return j;
}

std::string summary_markdown(const std::string& scenario, const std::vector<SummaryRow>& rows) {
  std::ostringstream out;
  out << "# " << scenario << "\n\n"
      << "| guidance | status | waypoints | RMS error [m] | RMS error after 1st waypoint [m] "
         "| max error [m] | RMS heading error [rad] | TV(r̄1, r̄2, r̄3, ψ̄) | max tilt [rad] "
         "| adaptive gain final |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SummaryRow& row : rows) {
    const RunMetrics& m = row.result.metrics;
    std::string tv, kappa;
    for (std::size_t i = 0; i < 4; ++i)
      tv += (i ? ", " : "") + cell(m.command_total_variation[i], 3);
    for (std::size_t i = 0; i < m.adaptive_gain_final.size(); ++i)
      kappa += (i ? ", " : "") + cell(m.adaptive_gain_final[i], 3);
    if (!kappa.empty()) kappa = (m.adaptive_gain == "alpha" ? "α " : "κ ") + kappa;
    if (m.adaptive_gains_at_cap > 0)
      kappa += " (" + std::to_string(m.adaptive_gains_at_cap) + " at cap)";
    out << "| " << row.guidance << " | " << to_string(row.result.status) << " | "
        << m.waypoints_reached << "/" << m.waypoints_total << " | " << cell(m.rms_tracking_error_m)
        << " | " << cell(m.rms_tracking_error_after_first_waypoint_m) << " | "
        << cell(m.max_tracking_error_m) << " | " << cell(m.rms_heading_error_rad) << " | " << tv
        << " | " << cell(m.max_tilt_rad, 3) << " | " << (kappa.empty() ? "–" : kappa) << " |\n";
  }
  out << "\n";
  for (const SummaryRow& row : rows)
    out << "- **" << row.guidance << "**: " << row.result.reason << "\n";
  return out.str();
}

std::string summary_csv(const std::vector<SummaryRow>& rows) {
  std::string out =
      "guidance,status,waypoints_reached,waypoints_total,rms_tracking_error_m,"
      "rms_tracking_error_after_first_waypoint_m,max_tracking_error_m,rms_heading_error_rad,"
      "tv_cmd_x,tv_cmd_y,tv_cmd_z,tv_cmd_psi,max_tilt_rad,adaptive_gain,gain_final_1,"
      "gain_final_2,gain_final_3,adaptive_gains_at_cap,min_clearance_m,steps\n";
  for (const SummaryRow& row : rows) {
    const RunMetrics& m = row.result.metrics;
    std::string line = row.guidance + "," + to_string(row.result.status) + "," +
                       std::to_string(m.waypoints_reached) + "," +
                       std::to_string(m.waypoints_total);
    put(line, m.rms_tracking_error_m);
    put(line, m.rms_tracking_error_after_first_waypoint_m);
    put(line, m.max_tracking_error_m);
    put(line, m.rms_heading_error_rad);
    for (double tv : m.command_total_variation) put(line, tv);
    put(line, m.max_tilt_rad);
    line += "," + m.adaptive_gain;
    for (std::size_t i = 0; i < 3; ++i)
      put(line, i < m.adaptive_gain_final.size() ? m.adaptive_gain_final[i] : std::nan(""));
    line += "," + std::to_string(m.adaptive_gains_at_cap);
    put(line, m.min_clearance_m);
    line += "," + std::to_string(m.steps);
    out += line + "\n";
  }
  return out;
}

}  // namespace wayguide::io
