#include "wayguide/estimators/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "channel_signals.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/number_format.hpp"

namespace wayguide::estimators {
namespace {

using detail::kChannelNames;
const char* kUnits[4] = {"m", "m", "m", "rad"};

// The shortest text that reads back to the same double: model.yaml gives the guidance exactly
// the gains identify found.
std::string num(double v) { return std::isfinite(v) ? config::format_number(v) : ".nan"; }

/// A CSV cell: empty where the value is unknown (an unidentified channel's prediction).
std::string cell(double v) { return std::isfinite(v) ? num(v) : ""; }

// Free text (a path, a reason, a warning) as one YAML scalar, quoted by yaml-cpp's emitter, so
// that it reads back as it was: quotes, backslashes, line breaks and control characters included.
std::string quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

// CSV columns follow the result files' scheme (docs/files.md): snake_case names, the fourth channel `psi`, and
// the units in a sidecar NAME.units.json rather than in the header.
const char* kColumnChannels[4] = {"x", "y", "z", "psi"};

std::string units_sidecar(const std::vector<std::pair<std::string, std::string>>& columns) {
  std::string out = "{";
  for (std::size_t i = 0; i < columns.size(); ++i)
    out += std::string(i ? "," : "") + "\n  \"" + columns[i].first + "\": \"" + columns[i].second +
           "\"";
  return out + "\n}\n";
}

std::vector<std::pair<std::string, std::string>> prediction_columns() {
  std::vector<std::pair<std::string, std::string>> columns = {{"t", "s"}};
  for (int c = 0; c < 4; ++c)
    for (const char* what : {"measured_", "predicted_", "setpoint_"})
      columns.emplace_back(what + std::string(kColumnChannels[c]), kUnits[c]);
  return columns;
}

std::vector<std::pair<std::string, std::string>> disturbance_columns() {
  // d̂ = (γ, β), the input disturbance of eqs (6)–(7); its norm takes m and rad together.
  return {{"t", "s"},       {"gamma_x", "m"}, {"gamma_y", "m"},
          {"gamma_z", "m"}, {"beta", "rad"},  {"norm", "m"}};
}

std::string header_of(const std::vector<std::pair<std::string, std::string>>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i].first;
  return out + "\n";
}

std::string prediction_csv(const Prediction& p) {
  std::ostringstream o;
  o << header_of(prediction_columns());
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    o << num(p.t(k));
    for (int c = 0; c < 4; ++c) {
      o << "," << cell(p.measured(k, c)) << "," << cell(p.predicted(k, c)) << ","
        << cell(p.setpoint(k, c));
    }
    o << "\n";
  }
  return o.str();
}

// Every number an output holds, checked before anything is rendered: a non-finite gain,
// standard error, NRMSE or bound is a failed identification, never a ".nan" in model.yaml.
class FiniteCheck {
 public:
  void value(const std::string& channel, const std::string& what, double v) {
    if (std::isfinite(v)) return;
    std::string& list = problems_[channel];
    list += (list.empty() ? "" : ", ") + what + " = " + num_text(v);
  }
  void series(const std::string& channel, const std::string& what, const Eigen::VectorXd& t,
              const Eigen::VectorXd& y) {
    for (Eigen::Index k = 0; k < y.size(); ++k) {
      if (std::isfinite(y(k))) continue;
      value(channel, what + " at t = " + num(k < t.size() ? t(k) : std::nan("")), y(k));
      return;
    }
  }
  void prediction(const Prediction& p, const std::string& part,
                  const std::array<ChannelFit, 4>& channels) {
    for (int c = 0; c < 4; ++c) {
      if (!channels[c].identified) continue;
      series(kChannelNames[c], "measured " + part, p.t, p.measured.col(c));
      series(kChannelNames[c], "predicted " + part, p.t, p.predicted.col(c));
      series(kChannelNames[c], "setpoint " + part, p.t, p.setpoint.col(c));
    }
  }
  void throw_if_any() const {
    if (problems_.empty()) return;
    std::string msg = "non-finite results (no output written):";
    for (const auto& [channel, list] : problems_) msg += " " + channel + ": " + list + ";";
    msg.pop_back();
    throw IdentificationError(msg);
  }

 private:
  static std::string num_text(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }
  std::map<std::string, std::string> problems_;
};

void require_finite(const Identification& fit) {
  FiniteCheck check;
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& ch = fit.channels[c];
    if (!ch.identified) continue;
    const std::string channel = std::string("channel ") + kChannelNames[c];
    for (int i = 0; i < kParameterCount; ++i) {
      if (!ch.estimated[i]) continue;
      check.value(channel, parameter_name(i), ch.value[i]);
      if (fit.has_standard_errors)
        check.value(channel, std::string(parameter_name(i)) + "_std", ch.standard_error[i]);
    }
    check.value(channel, "nrmse_position", ch.validation.nrmse_position);
    check.value(channel, "nrmse_tracking_error", ch.validation.nrmse_tracking_error);
    if (ch.other_flight) {
      check.value(channel, "nrmse_position_other_flight", ch.other_flight->nrmse_position);
      check.value(channel, "nrmse_tracking_error_other_flight",
                  ch.other_flight->nrmse_tracking_error);
    }
    check.value(channel, "rms_output_error", ch.rms_residual);
    check.value(channel, "disturbance_max", ch.disturbance_max);
    check.value(channel, "disturbance_quantile", ch.disturbance_quantile);
    check.value(channel, "disturbance_noise", ch.disturbance_noise);
    check.value(channel, "disturbance_bound", ch.disturbance_bound);
    if (ch.disturbance_sinusoid) {
      const Sinusoid& s = *ch.disturbance_sinusoid;
      for (const double v : {s.offset, s.amplitude, s.angular_frequency, s.phase})
        check.value(channel, "disturbance_sinusoid", v);
    }
    if (ch.disturbance_model) {
      check.value(channel, "disturbance_model offset", ch.disturbance_model->offset);
      for (const Sinusoid& s : ch.disturbance_model->sinusoids) {
        for (const double v : {s.amplitude, s.angular_frequency, s.phase})
          check.value(channel, "disturbance_model sinusoid", v);
      }
    }
    check.series(channel, "d^", fit.disturbance.t, fit.disturbance.d_hat.col(c));
  }
  check.value("model", "rho", fit.disturbance.rho);
  check.value("model", "rho_quantile", fit.disturbance.rho_quantile);
  check.value("model", "rho_max", fit.disturbance.rho_max);
  check.value("model", "step_s", fit.step);
  check.prediction(fit.validation_prediction, "(validation)", fit.channels);
  if (fit.other_flight_prediction)
    check.prediction(*fit.other_flight_prediction, "(other flight)", fit.channels);
  check.throw_if_any();
}

}  // namespace

std::string model_yaml(const Identification& fit, const ReportContext& ctx) {
  require_finite(fit);
  std::ostringstream o;
  o << "# Identified by `wayguide identify` from " << ctx.log << " (" << ctx.format << ").\n"
    << "# Reduced closed-loop model per channel (docs/identification.md):\n"
    << "#   q'' = k (u(t - delay) - q) - c q' + f_v u' + f_a u'' + k_i z   (+ lag on q'')\n"
    << "# stiffness = k (K3,ii; K1,33 for heading), damping = c (K4,ii; K2,33).\n"
    << "# NRMSEs on the validation part (the last " << num(fit.validation_duration_s)
    << " s): rms(q^ - q)/rms(q - mean q) and rms(e^ - e)/rms(e), e = q - u.\n";
  o << "structure: " << to_string(fit.model.structure) << "\n"
    << "delay: " << (fit.model.delay ? "true" : "false") << "\n"
    << "lag: " << (fit.model.lag ? "true" : "false") << "\n"
    << "source: " << quoted(ctx.log) << "\n"
    << "format: " << ctx.format << "\n";
  if (!ctx.other_log.empty()) o << "other_flight: " << quoted(ctx.other_log) << "\n";
  o << "step_s: " << num(fit.step) << "\n"
    << "identification_duration_s: " << num(fit.identification_duration_s) << "\n"
    << "validation_duration_s: " << num(fit.validation_duration_s) << "\n"
    << "channels:\n";
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& ch = fit.channels[c];
    o << "  " << kChannelNames[c] << ":\n";
    if (!ch.identified) {
      // No gains: a guidance reading this model falls back to its nominal gains here.
      o << "    identified: false\n"
        << "    reason: " << quoted(ch.reason) << "\n";
      continue;
    }
    o << "    identified: true\n";
    for (int i = 0; i < kParameterCount; ++i) {
      if (!ch.estimated[i]) continue;
      o << "    " << parameter_name(i) << ": " << num(ch.value[i]) << "\n";
      if (fit.has_standard_errors) {
        o << "    " << parameter_name(i) << "_std: " << num(ch.standard_error[i]) << "\n"
          << "    " << parameter_name(i) << "_std_white: " << num(ch.standard_error_white[i])
          << "\n";
      }
    }
    if (!ch.at_bound.empty()) {
      o << "    at_bound: [";
      for (std::size_t j = 0; j < ch.at_bound.size(); ++j) {
        const BoundHit& h = ch.at_bound[j];
        o << (j ? ", " : "") << "{parameter: " << parameter_name(h.parameter)
          << ", bound: " << (h.upper ? "upper" : "lower") << ", value: " << num(h.bound) << "}";
      }
      o << "]\n";
    }
    const ResidualWhiteness& w = ch.whiteness;
    o << "    residual_whiteness: {white: " << (w.white() ? "true" : "false")
      << ", lag1: " << num(w.lag1) << ", max_abs: " << num(w.max_abs) << ", band: " << num(w.band)
      << ", lags: " << w.lags << ", outside: " << w.outside << ", level: " << num(w.level) << "}\n";
    if (fit.has_standard_errors) o << "    hac_bandwidth_samples: " << ch.hac_bandwidth << "\n";
    o << "    nrmse_position: " << num(ch.validation.nrmse_position) << "\n"
      << "    nrmse_tracking_error: " << num(ch.validation.nrmse_tracking_error) << "\n";
    if (ch.other_flight) {
      o << "    nrmse_position_other_flight: " << num(ch.other_flight->nrmse_position) << "\n"
        << "    nrmse_tracking_error_other_flight: " << num(ch.other_flight->nrmse_tracking_error)
        << "\n";
    }
    o << "    rms_output_error: " << num(ch.rms_residual) << "\n"
      << "    disturbance_max: " << num(ch.disturbance_max) << "\n"
      << "    disturbance_quantile: " << num(ch.disturbance_quantile) << "\n"
      << "    disturbance_noise: " << num(ch.disturbance_noise) << "\n"
      << "    disturbance_bound: " << num(ch.disturbance_bound) << "\n";
    if (ch.disturbance_sinusoid) {
      const Sinusoid& s = *ch.disturbance_sinusoid;
      o << "    disturbance_sinusoid: {offset: " << num(s.offset)
        << ", amplitude: " << num(s.amplitude)
        << ", angular_frequency: " << num(s.angular_frequency) << ", phase: " << num(s.phase)
        << "}\n";
    }
    if (ch.disturbance_model) {
      const DisturbanceModel& dm = *ch.disturbance_model;
      o << "    disturbance_model:  # fitted with the gains: offset + sum of amplitude sin(w t + "
           "phase)\n"
        << "      offset: " << num(dm.offset) << "\n"
        << "      time_origin: " << num(dm.time_origin)
        << "  # s, the log's time at which the sinusoids have their phase\n"
        << "      sinusoids:\n";
      for (const Sinusoid& s : dm.sinusoids) {
        o << "        - {amplitude: " << num(s.amplitude)
          << ", angular_frequency: " << num(s.angular_frequency) << ", phase: " << num(s.phase)
          << "}\n";
      }
      if (dm.without_failed.empty()) {
        o << "      stiffness_without: " << num(dm.stiffness_without)
          << "  # the gains fitted alone, without it\n"
          << "      damping_without: " << num(dm.damping_without) << "\n";
      } else {
        o << "      without: " << quoted(dm.without_failed)
          << "  # the gains fitted alone, without it\n";
      }
    }
  }
  const DisturbanceEstimate& d = fit.disturbance;
  o << "identified_channels: [";
  bool first = true;
  for (const ChannelFit& ch : fit.channels) {
    if (!ch.identified) continue;
    o << (first ? "" : ", ") << ch.name;
    first = false;
  }
  o << "]  # rho bounds these\n";
  o << "rho: " << num(d.rho) << "\n"
    << "rho_max: " << num(d.rho_max) << "\n"
    << "rho_quantile: " << num(d.rho_quantile) << "\n"
    << "rho_quantile_level: " << num(d.quantile_level) << "\n"
    << "rho_confidence: " << num(d.confidence) << "\n"
    << "rho_bound_level: " << num(d.bound_level) << "\n"
    << "disturbance_cutoff_hz: " << num(fit.disturbance_cutoff_hz) << "\n";
  if (!fit.warnings.empty()) {
    o << "warnings:\n";
    for (const auto& w : fit.warnings) o << "  - " << quoted(w) << "\n";
  }
  return o.str();
}

std::map<std::string, std::string> render_outputs(const Identification& fit,
                                                  const ReportContext& ctx) {
  std::map<std::string, std::string> out;
  out["model.yaml"] = model_yaml(fit, ctx);
  out["validation.csv"] = prediction_csv(fit.validation_prediction);
  out["validation.units.json"] = units_sidecar(prediction_columns());
  if (fit.other_flight_prediction) {
    out["other_flight.csv"] = prediction_csv(*fit.other_flight_prediction);
    out["other_flight.units.json"] = units_sidecar(prediction_columns());
  }
  {
    std::ostringstream o;
    o << header_of(disturbance_columns());
    out["disturbance.units.json"] = units_sidecar(disturbance_columns());
    const auto& d = fit.disturbance;
    for (Eigen::Index k = 0; k < d.t.size(); ++k) {
      o << num(d.t(k));
      for (int c = 0; c < 4; ++c)
        o << "," << (fit.channels[c].identified ? num(d.d_hat(k, c)) : std::string());
      o << "," << num(d.d_hat.row(k).norm()) << "\n";
    }
    out["disturbance.csv"] = o.str();
  }
  return out;
}

std::map<std::string, std::string> selection_outputs(const StructureSelection& selection) {
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"structure", ""},         {"disturbance_sinusoids", "1"}, {"chosen", "1"},
      {"fitted", "1"},           {"identified_channels", "1"},   {"parameters", "1"},
      {"criterion", "1"},        {"nrmse_tracking_x", "1"},      {"nrmse_tracking_y", "1"},
      {"nrmse_tracking_z", "1"}, {"nrmse_tracking_psi", "1"},    {"reason", ""}};
  std::ostringstream o;
  o << header_of(columns);
  for (std::size_t i = 0; i < selection.candidates.size(); ++i) {
    const StructureCandidate& c = selection.candidates[i];
    o << describe(c.model) << "," << c.disturbance_sinusoids << ","
      << (i == selection.chosen ? 1 : 0) << "," << (c.fitted ? 1 : 0) << ","
      << c.identified_channels << "," << c.parameters << "," << cell(c.criterion);
    for (double e : c.nrmse_tracking_error) o << "," << cell(e);
    // Free text in an unquoted cell: its commas and quotes become semicolons and apostrophes,
    // so that every CSV reader splits the row alike.
    std::string reason = c.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    std::replace(reason.begin(), reason.end(), '"', '\'');
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    o << "," << reason << "\n";
  }
  return {{"structures.csv", o.str()}, {"structures.units.json", units_sidecar(columns)}};
}

void write_outputs(const std::string& dir, const std::map<std::string, std::string>& outputs) {
  // All files or none: a reader never sees half a model file, nor a model beside an older report.
  config::write_files_together(dir, outputs);
}

}  // namespace wayguide::estimators
