#include "wayguide/estimators/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace wayguide::estimators {
namespace {

const char* kChannelNames[4] = {"x", "y", "z", "heading"};
const char* kUnits[4] = {"m", "m", "m", "rad"};

std::string num(double v) {
  if (!std::isfinite(v)) return ".nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

struct Series {
  std::string label;
  const Eigen::VectorXd* x;
  Eigen::VectorXd y;
  const char* colour;
};

/// A line plot as SVG: enough to look at a fit without a plotting tool.
std::string svg_plot(const std::string& title, const std::string& y_label,
                     const std::vector<Series>& series) {
  const double W = 800, H = 300, L = 70, R = 20, T = 30, B = 40;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series) {
    if (s.x->size() == 0) continue;
    x0 = std::min(x0, s.x->minCoeff());
    x1 = std::max(x1, s.x->maxCoeff());
    y0 = std::min(y0, s.y.minCoeff());
    y1 = std::max(y1, s.y.maxCoeff());
  }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\">" << title << "</text>\n"
    << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
    << H - T - B << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double xv = x0 + (x1 - x0) * i / 4.0, yv = y0 + (y1 - y0) * i / 4.0;
    o << "<text x=\"" << px(xv) << "\" y=\"" << H - B + 15 << "\" text-anchor=\"middle\">"
      << num(std::round((xv - x0) * 10) / 10) << "</text>\n";
    o << "<text x=\"" << L - 5 << "\" y=\"" << py(yv) + 4 << "\" text-anchor=\"end\">"
      << num(std::round(yv * 1000) / 1000) << "</text>\n";
  }
  o << "<text x=\"" << W / 2 << "\" y=\"" << H - 5 << "\" text-anchor=\"middle\">t - " << num(x0)
    << " [s]</text>\n"
    << "<text x=\"14\" y=\"" << H / 2 << "\" transform=\"rotate(-90 14 " << H / 2
    << ")\" text-anchor=\"middle\">" << y_label << "</text>\n";
  int legend = 0;
  for (const auto& s : series) {
    o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.2\" points=\"";
    const Eigen::Index stride = std::max<Eigen::Index>(1, s.x->size() / 2000);
    for (Eigen::Index k = 0; k < s.x->size(); k += stride) {
      o << px((*s.x)(k)) << "," << py(s.y(k)) << " ";
    }
    o << "\"/>\n<text x=\"" << L + 10 + 150 * legend << "\" y=\"" << T + 15 << "\" fill=\""
      << s.colour << "\">" << s.label << "</text>\n";
    ++legend;
  }
  o << "</svg>\n";
  return o.str();
}

std::string prediction_csv(const Prediction& p) {
  std::ostringstream o;
  o << "t[s]";
  for (int c = 0; c < 4; ++c) {
    const std::string n = kChannelNames[c], u = kUnits[c];
    o << "," << n << "_measured[" << u << "]," << n << "_predicted[" << u << "]," << n
      << "_setpoint[" << u << "]";
  }
  o << "\n";
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    o << num(p.t(k));
    for (int c = 0; c < 4; ++c) {
      o << "," << num(p.measured(k, c)) << "," << num(p.predicted(k, c)) << ","
        << num(p.setpoint(k, c));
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
  void prediction(const Prediction& p, const std::string& part) {
    for (int c = 0; c < 4; ++c) {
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
    check.series(channel, "d^", fit.disturbance.t, fit.disturbance.d_hat.col(c));
  }
  check.value("model", "rho", fit.disturbance.rho);
  check.value("model", "rho_quantile", fit.disturbance.rho_quantile);
  check.value("model", "rho_max", fit.disturbance.rho_max);
  check.value("model", "step_s", fit.step);
  check.prediction(fit.validation_prediction, "(validation)");
  if (fit.other_flight_prediction) check.prediction(*fit.other_flight_prediction, "(other flight)");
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
    for (int i = 0; i < kParameterCount; ++i) {
      if (!ch.estimated[i]) continue;
      o << "    " << parameter_name(i) << ": " << num(ch.value[i]) << "\n";
      if (fit.has_standard_errors)
        o << "    " << parameter_name(i) << "_std: " << num(ch.standard_error[i]) << "\n";
    }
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
  }
  const DisturbanceEstimate& d = fit.disturbance;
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
  if (fit.other_flight_prediction)
    out["other_flight.csv"] = prediction_csv(*fit.other_flight_prediction);
  {
    std::ostringstream o;
    o << "t[s],gamma_x[m],gamma_y[m],gamma_z[m],beta[rad],norm[-]\n";
    const auto& d = fit.disturbance;
    for (Eigen::Index k = 0; k < d.t.size(); ++k) {
      o << num(d.t(k));
      for (int c = 0; c < 4; ++c) o << "," << num(d.d_hat(k, c));
      o << "," << num(d.d_hat.row(k).norm()) << "\n";
    }
    out["disturbance.csv"] = o.str();
  }
  const Prediction& p = fit.validation_prediction;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kChannelNames[c], u = kUnits[c];
    out["figures/position_" + n + ".svg"] =
        svg_plot(n + ": measured and predicted (validation, NRMSE " +
                     num(std::round(fit.channels[c].validation.nrmse_position * 1000) / 1000) + ")",
                 n + " [" + u + "]",
                 {{"setpoint", &p.t, p.setpoint.col(c), "#999999"},
                  {"measured", &p.t, p.measured.col(c), "#1f77b4"},
                  {"predicted", &p.t, p.predicted.col(c), "#d62728"}});
    out["figures/tracking_error_" + n + ".svg"] = svg_plot(
        n + ": tracking error e = q - u, measured and predicted (NRMSE " +
            num(std::round(fit.channels[c].validation.nrmse_tracking_error * 1000) / 1000) + ")",
        "e [" + u + "]",
        {{"measured", &p.t, p.measured.col(c) - p.setpoint.col(c), "#1f77b4"},
         {"predicted", &p.t, p.predicted.col(c) - p.setpoint.col(c), "#d62728"}});
  }
  const auto& d = fit.disturbance;
  out["figures/disturbance.svg"] =
      svg_plot("input-referred disturbance d^(t), rho^ = " + num(std::round(d.rho * 1000) / 1000),
               "d^ [m, rad]",
               {{"gamma_x", &d.t, d.d_hat.col(0), "#1f77b4"},
                {"gamma_y", &d.t, d.d_hat.col(1), "#2ca02c"},
                {"gamma_z", &d.t, d.d_hat.col(2), "#ff7f0e"},
                {"beta", &d.t, d.d_hat.col(3), "#9467bd"}});
  return out;
}

void write_outputs(const std::string& dir, const std::map<std::string, std::string>& outputs) {
  namespace fs = std::filesystem;
  for (const auto& [name, text] : outputs) {
    const fs::path path = fs::path(dir) / name;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw std::runtime_error(path.parent_path().string() + ": " + ec.message());
    // Write beside and rename, so that a reader never sees half a model file.
    const fs::path tmp = path.string() + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary);
      if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
      f << text;
      if (!f) throw std::runtime_error(tmp.string() + ": write failed");
    }
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": " + ec.message());
  }
}

}  // namespace wayguide::estimators
