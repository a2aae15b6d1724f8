#include "wayguide/app/results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "wayguide/config/atomic_file.hpp"

namespace wayguide::app {

using config::StreamedFile;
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

namespace {

// The unit of every column name any CSV of `wayguide run` or `wayguide campaign` has (docs/files.md):
// "" for text, "1" for a count, flag or index. One table, so that a name means one thing in every file.
const std::map<std::string, std::string>& unit_table() {
  static const std::map<std::string, std::string> units = [] {
    std::map<std::string, std::string> u;
    const char* xyz[3] = {"x", "y", "z"};
    u["t"] = "s";
    for (const char* a : xyz) {
      const std::string s = a;
      u["r_" + s] = "m";
      u["v_" + s] = "m/s";
      u["w_" + s] = "rad/s";
      u["command_" + s] = "m";
      u["eta_" + s] = "m";
      u["eta_dot_" + s] = "m/s";
      u["eta_ddot_" + s] = "m/s^2";
      u["measured_r_" + s] = "m";
      u["measured_v_" + s] = "m/s";
      u[s] = "m";  // waypoints.csv
      u["command_total_variation_" + s] = "m";
    }
    for (const char* a : {"alpha1", "alpha2", "alpha3"}) u[a] = "rad";
    u["command_psi"] = "rad";
    u["eta_psi"] = "rad";
    u["eta_dot_psi"] = "rad/s";
    u["eta_ddot_psi"] = "rad/s^2";
    u["s1_x"] = u["s1_y"] = u["s2"] = "m/s";
    u["s3"] = "rad/s";
    u["kappa1"] = u["kappa2"] = u["kappa_final_1"] = u["kappa_final_2"] = "m/s^2";
    u["kappa3"] = u["kappa_final_3"] = "rad/s^2";
    u["waypoint"] = "1";
    for (const char* r : {"1", "2", "3", "4"}) {
      u[std::string("rotor") + r] = "rad/s";
      u[std::string("saturated") + r] = "1";
    }
    u["alpha_xy"] = u["alpha_z"] = u["alpha_final_1"] = u["alpha_final_2"] = "m^0.5/s^1.5";
    u["alpha_psi"] = u["alpha_final_3"] = "rad^0.5/s^1.5";
    u["measured_psi"] = "rad";
    u["measured_psi_dot"] = "rad/s";
    u["psi"] = "rad";  // waypoints.csv
    u["command_total_variation_psi"] = "rad";
    // Metrics: the names of metrics.json, whose last word is their unit.
    for (const char* text : {"scenario", "setting", "parameter", "value", "guidance", "status",
                             "adaptive_gain", "reason", "config_hash"})
      u[text] = "";
    for (const char* count : {"run", "seed", "waypoints_reached", "waypoints_total",
                              "adaptive_gains_at_cap", "rotor_saturation_steps", "steps"})
      u[count] = "1";
    for (const char* m : {"rms_tracking_error_m", "rms_tracking_error_after_first_waypoint_m",
                          "max_tracking_error_m", "max_tracking_error_first_5s_m",
                          "min_clearance_m", "initial_offset_m"})
      u[m] = "m";
    for (const char* rad : {"rms_heading_error_rad", "max_tilt_rad"}) u[rad] = "rad";
    for (const char* s :
         {"completion_time_s", "flight_time_s", "adaptive_gain_time_at_cap_s", "wall_time_s"})
      u[s] = "s";
    u["initial_speed_m_s"] = "m/s";
    return u;
  }();
  return units;
}

}  // namespace

const std::string& column_unit(const std::string& name) {
  const auto& table = unit_table();
  const auto it = table.find(name);
  if (it == table.end())
    throw std::logic_error("column '" + name + "' has no unit (docs/files.md)");
  return it->second;
}

std::string units_json(const std::vector<std::string>& columns) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const std::string& c : columns) j[c] = column_unit(c);
  return j.dump(2) + "\n";
}

std::filesystem::path units_path(const std::filesystem::path& csv) {
  std::filesystem::path p = csv;
  p.replace_extension(".units.json");
  return p;
}

std::string csv_header(const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  return out + "\n";
}

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns = {
      "t",           "r_x",        "r_y",        "r_z",        "v_x",          "v_y",
      "v_z",         "alpha1",     "alpha2",     "alpha3",     "w_x",          "w_y",
      "w_z",         "command_x",  "command_y",  "command_z",  "command_psi",  "eta_x",
      "eta_y",       "eta_z",      "eta_psi",    "eta_dot_x",  "eta_dot_y",    "eta_dot_z",
      "eta_dot_psi", "eta_ddot_x", "eta_ddot_y", "eta_ddot_z", "eta_ddot_psi", "s1_x",
      "s1_y",        "s2",         "s3",         "kappa1",     "kappa2",       "kappa3",
      "waypoint",    "rotor1",     "rotor2",     "rotor3",     "rotor4",       "saturated1",
      "saturated2",  "saturated3", "saturated4", "alpha_xy",   "alpha_z",      "alpha_psi"};
  return columns;
}

const std::vector<std::string>& measured_timeseries_columns() {
  static const std::vector<std::string> columns = {
      "measured_r_x", "measured_r_y", "measured_r_z", "measured_v_x",
      "measured_v_y", "measured_v_z", "measured_psi", "measured_psi_dot"};
  return columns;
}

const std::vector<std::string>& timeseries_signal_columns() {
  static const std::vector<std::string> columns = {
      "s1_x", "s1_y", "s2", "s3", "kappa1", "kappa2", "kappa3", "alpha_xy", "alpha_z", "alpha_psi"};
  return columns;
}

const std::vector<std::string>& timeseries_fixed_columns() {
  static const std::vector<std::string> columns = [] {
    const std::vector<std::string>& signals = timeseries_signal_columns();
    std::vector<std::string> c;
    for (const auto* list : {&timeseries_columns(), &measured_timeseries_columns()})
      for (const std::string& name : *list)
        if (std::find(signals.begin(), signals.end(), name) == signals.end()) c.push_back(name);
    return c;
  }();
  return columns;
}

TimeseriesLayout::TimeseriesLayout(const StepRecord& first)
    : measured_(first.has_measurement),
      signals_(first.signal_info ? SignalColumns(*first.signal_info, timeseries_signal_columns(),
                                                 timeseries_fixed_columns())
                                 : SignalColumns()) {}

std::vector<std::string> TimeseriesLayout::columns() const {
  std::vector<std::string> c = timeseries_columns();
  // The measured columns only when there was a measurement model: an ideal flight's file is
  // what it always was.
  if (measured_)
    c.insert(c.end(), measured_timeseries_columns().begin(), measured_timeseries_columns().end());
  c.insert(c.end(), signals_.extra_names().begin(), signals_.extra_names().end());
  return c;
}

std::string TimeseriesLayout::header() const { return csv_header(columns()); }

std::string TimeseriesLayout::units_json() const { return signals_.units_json(columns()); }

void TimeseriesLayout::append_row(std::string& line, const StepRecord& r) const {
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
  // timeseries_signal_columns(): s1_x..s3 and kappa1..3 here, alpha_* after the rotors.
  for (std::size_t j = 0; j < kFirstAlphaColumn; ++j) put(line, signals_.known(r.signals, j));
  line += fmt::format(",{}", r.active_waypoint + 1);
  for (double w : r.state.rotor_speed) put(line, w);
  for (bool s : r.rotors.saturated) line += s ? ",1" : ",0";
  for (std::size_t j = kFirstAlphaColumn; j < timeseries_signal_columns().size(); ++j)
    put(line, signals_.known(r.signals, j));
  if (measured_) {
    for (int i = 0; i < 3; ++i) put(line, r.measured_r_g[i]);
    for (int i = 0; i < 3; ++i) put(line, r.measured_v_g[i]);
    put(line, r.measured_heading);
    put(line, r.measured_heading_rate);
  }
  for (std::size_t j = 0; j < signals_.extra_names().size(); ++j)
    put(line, signals_.extra(r.signals, j));
  line += '\n';
}

void TimeseriesRecorder::on_step(const StepRecord& record) {
  if (rows_ == 0) layout_ = TimeseriesLayout(record);
  layout_.append_row(body_, record);
  ++rows_;
}

std::string TimeseriesRecorder::csv() const { return layout_.header() + body_; }

std::vector<std::string> TimeseriesRecorder::columns() const { return layout_.columns(); }

std::string TimeseriesRecorder::units_json() const { return layout_.units_json(); }

std::vector<std::string> TimeseriesFileWriter::columns() const { return layout_.columns(); }

std::string TimeseriesFileWriter::units_json() const { return layout_.units_json(); }

TimeseriesFileWriter::TimeseriesFileWriter(const std::filesystem::path& path, std::size_t log_every)
    : log_every_(log_every) {
  if (log_every == 0) throw std::invalid_argument("log_every must be >= 1, got 0");
  file_ = std::make_unique<StreamedFile>(path);
}

TimeseriesFileWriter::~TimeseriesFileWriter() = default;

void TimeseriesFileWriter::write_row(const StepRecord& record) {
  if (rows_ == 0) {
    layout_ = TimeseriesLayout(record);
    file_->write(layout_.header());
  }
  line_.clear();
  layout_.append_row(line_, record);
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
  if (rows_ == 0) file_->write(layout_.header());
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

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> columns = {"guidance",
                                                   "status",
                                                   "waypoints_reached",
                                                   "waypoints_total",
                                                   "rms_tracking_error_m",
                                                   "rms_tracking_error_after_first_waypoint_m",
                                                   "max_tracking_error_m",
                                                   "rms_heading_error_rad",
                                                   "command_total_variation_x",
                                                   "command_total_variation_y",
                                                   "command_total_variation_z",
                                                   "command_total_variation_psi",
                                                   "max_tilt_rad",
                                                   "adaptive_gain",
                                                   "kappa_final_1",
                                                   "kappa_final_2",
                                                   "kappa_final_3",
                                                   "alpha_final_1",
                                                   "alpha_final_2",
                                                   "alpha_final_3",
                                                   "adaptive_gains_at_cap",
                                                   "min_clearance_m",
                                                   "steps"};
  return columns;
}

const std::vector<std::string>& waypoint_columns() {
  static const std::vector<std::string> columns = {"x", "y", "z", "psi"};
  return columns;
}

namespace {

void put_final_gains(std::string& line, const RunMetrics& m) {
  // κ and the super-twisting's α are different gains in different units: each has its columns,
  // as metrics.json has kappa_final or alpha_final.
  for (const bool alpha : {false, true}) {
    const bool mine = (m.adaptive_gain == "alpha") == alpha;
    for (std::size_t i = 0; i < 3; ++i)
      put(line, mine && i < m.adaptive_gain_final.size() ? m.adaptive_gain_final[i] : std::nan(""));
  }
}

}  // namespace

std::string summary_csv(const std::vector<SummaryRow>& rows) {
  std::string out = csv_header(summary_columns());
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
    put_final_gains(line, m);
    line += "," + std::to_string(m.adaptive_gains_at_cap);
    put(line, m.min_clearance_m);
    line += "," + std::to_string(m.steps);
    out += line + "\n";
  }
  return out;
}

}  // namespace wayguide::app
