// `wayguide identify LOG [--format ...] [--model ...] [--validate OTHER_LOG] --out DIR`:
// identify the reduced closed-loop model (eqs 6–7) and the disturbance bound ρ̂ from a flight log
// and write DIR/model.yaml, which a scenario can take as `guidance_model: {from_file: ...}`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "helper_scripts.hpp"
#include "wayguide/app/folder_lock.hpp"
#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/log_formats.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/report.hpp"
#include "wayguide/estimators/ulog.hpp"

namespace wayguide::cli {
namespace {

namespace est = wayguide::estimators;

struct IdentifyArgs {
  std::string log;
  std::string format;
  std::string mapping_file;
  std::vector<std::string> map;
  std::string model = "auto";
  bool delay = false;
  bool lag = false;
  std::string validate;
  std::string rho_from;
  CommonOptions common;
  std::vector<double> window;
  bool no_motion_detect = false;
  double validation_fraction = 0.3;
  double step = 0.0;
  double segment = 4.0;
  double robust_scale = 0.05;
  double cutoff = 4.0;
  double quantile = 0.95;
  double confidence = 0.90;
  double disturbance_cutoff = 1.0;
  bool sinusoid = false;
  std::string disturbance_sinusoids = "auto";
  int jobs = 0;  ///< 0: the number of cores
  bool list_topics = false;
  std::vector<double> validate_window;
  double max_log_mb = static_cast<double>(est::kDefaultMaxLogBytes) / (1024.0 * 1024.0);
};

est::FlightRecord read(const std::string& file, const IdentifyArgs& a, const std::string& format) {
  const est::LogFormatRegistry formats = est::log_formats();
  const est::LogFormat* f = formats.find(format);
  if (!f) throw std::invalid_argument("unknown log format '" + format + "'");
  std::optional<est::ColumnMapping> mapping;
  if (!a.mapping_file.empty() || !a.map.empty()) {
    est::ColumnMapping m = f->base_mapping ? f->base_mapping(file) : est::ColumnMapping{};
    if (!a.mapping_file.empty()) {
      std::ifstream in(a.mapping_file);
      if (!in) throw std::runtime_error(a.mapping_file + ": cannot open the column mapping");
      std::stringstream ss;
      ss << in.rdbuf();
      m = est::parse_column_mapping(ss.str(), a.mapping_file, m);
    }
    for (const auto& kv : a.map) est::apply_mapping_override(m, kv);
    mapping = m;
  }
  if (!(a.max_log_mb >= 0.0 && a.max_log_mb <= 1e12))
    throw std::invalid_argument("--max-log-mb must be between 0 and 1e12");
  try {
    return formats.read(file, format, mapping,
                        static_cast<std::uintmax_t>(a.max_log_mb * 1024.0 * 1024.0));
  } catch (const est::LogTooLargeError& e) {
    throw est::LogTooLargeError(std::string(e.what()) + " (raise it with --max-log-mb)");
  }
}

// DIR/figures/ from the files just written (tools/plot_identify.py); a warning when it cannot.
/// "3.1 ± 0.2", or "3.1 (no standard error)" where none was computed.
std::string with_error(double value, double error) {
  std::ostringstream o;
  o << value;
  if (std::isfinite(error)) o << " ± " << error;
  return o.str();
}

void print_channel(std::ostream& out, const est::ChannelFit& ch, bool has_errors) {
  if (!ch.identified) {
    out << "  " << ch.name << ": not identified (nominal gains in the guidance): " << ch.reason
        << "\n";
    return;
  }
  out << "  " << ch.name << ":";
  const char* sep = " ";
  for (int i = 0; i < est::kParameterCount; ++i) {
    if (!ch.estimated[static_cast<std::size_t>(i)]) continue;
    out << sep << est::parameter_name(i) << " "
        << (has_errors ? with_error(ch.value[i], ch.standard_error[i])
                       : with_error(ch.value[i], std::nan("")));
    for (const auto& h : ch.at_bound)
      if (h.parameter == i) out << " (at its " << (h.upper ? "upper" : "lower") << " bound)";
    sep = ", ";
  }
  out << "; NRMSE position " << ch.validation.nrmse_position << ", tracking error "
      << ch.validation.nrmse_tracking_error;
  if (!ch.whiteness.white()) out << "; residuals not white (lag-1 " << ch.whiteness.lag1 << ")";
  out << "\n";
  if (ch.disturbance_model) {
    out << "     disturbance fitted with the gains: offset " << ch.disturbance_model->offset;
    for (const est::Sinusoid& s : ch.disturbance_model->sinusoids)
      out << ", " << s.amplitude << " at " << s.angular_frequency << " rad/s";
    if (ch.disturbance_model->without_failed.empty()) {
      out << " (the gains alone: stiffness " << ch.disturbance_model->stiffness_without
          << ", damping " << ch.disturbance_model->damping_without << ")\n";
    } else {
      out << " (the gains alone: " << ch.disturbance_model->without_failed << ")\n";
    }
  }
}

/// `--list-topics`: what a ULog holds, one topic a line (name, instance, samples, rate, fields).
int list_topics(const IdentifyArgs& a) {
  const est::UlogFile ulog = est::read_ulog(a.log);
  std::cout << a.log << ": " << ulog.topics.size() << " subscriptions\n";
  for (const est::UlogTopic& topic : ulog.topics) {
    std::cout << topic.name;
    if (topic.multi_id != 0) std::cout << "[" << topic.multi_id << "]";
    std::cout << "  " << topic.size() << " samples";
    if (topic.size() > 1) {
      const std::vector<double> t = topic.column("timestamp");
      const double span = (t.back() - t.front()) * 1e-6;
      if (span > 0.0) std::cout << ", " << static_cast<double>(t.size() - 1) / span << " Hz";
    }
    const std::vector<std::string> fields = topic.field_names();
    std::cout << ", " << fields.size() << " fields:";
    for (const auto& f : fields) std::cout << " " << f;
    std::cout << "\n";
  }
  const bool usable = ulog.topic("vehicle_local_position") != nullptr;
  std::cout << (usable ? "identify reads vehicle_local_position and the first of "
                         "vehicle_local_position_setpoint, trajectory_setpoint, "
                         "position_setpoint_triplet\n"
                       : "no vehicle_local_position: identify cannot read this log\n");
  return 0;
}

// The files `wayguide identify` writes into its folder (figures/ holds only its figures).
bool is_identify_file(const std::string& name) {
  for (const char* own :
       {"model.yaml", "validation.csv", "validation.units.json", "other_flight.csv",
        "other_flight.units.json", "disturbance.csv", "disturbance.units.json", "manifest.json",
        "report.html", "structures.csv", "structures.units.json"})
    if (name == own) return true;
  return false;
}

// The first entry of `dir` that identify does not write (empty when every one is an
// identification's result): the folder's check, before anything is fitted.
std::filesystem::path foreign_to_identify(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    fs::path name = entry.path().filename();
    if (app::is_leftover_of_a_writer(name)) continue;
    if (entry.is_directory() && name == "figures") continue;
    if (entry.is_regular_file() && is_identify_file(name.string())) continue;
    return name;
  }
  return {};
}

void print_selection(std::ostream& out, const est::StructureSelection& sel) {
  out << "structures (validation tracking-error NRMSE x y z heading; criterion (BIC), smaller is "
         "better):\n";
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const est::StructureCandidate& c = sel.candidates[i];
    out << (i == sel.chosen ? "  * " : "    ") << est::describe(c) << ": ";
    if (!c.fitted) {
      out << "no model (" << c.reason << ")\n";
      continue;
    }
    for (double e : c.nrmse_tracking_error) {
      if (std::isfinite(e)) out << fmt::format("{:.3f} ", e);
      else out << "- ";
    }
    out << fmt::format("; {} channels, {} parameters, criterion {:.1f}\n", c.identified_channels,
                       c.parameters, c.criterion);
  }
}

// The log's trimming from the command line: step, motion detection, validation part, --window.
est::PreprocessOptions preprocess_options(const IdentifyArgs& a) {
  est::PreprocessOptions pre;
  pre.step = a.step;
  pre.detect_motion = !a.no_motion_detect;
  pre.validation_fraction = a.validation_fraction;
  if (!a.window.empty()) {
    if (a.window.size() != 2) throw std::invalid_argument("--window takes T0,T1");
    pre.t_begin = a.window[0];
    pre.t_end = a.window[1];
  }
  return pre;
}

// The fit's options from the command line; `automatic` (--model auto) leaves the structure to
// the selection, which tries delay and lag itself.
est::IdentifyOptions identify_options(const IdentifyArgs& a, bool automatic) {
  if (automatic && (a.delay || a.lag)) {
    throw std::invalid_argument(std::string(a.delay ? "--delay" : "--lag") +
                                " chooses within a named --model; --model auto tries every "
                                "structure with and without delay and lag");
  }
  est::IdentifyOptions opt;
  if (!automatic) {
    opt.model.structure = est::parse_model_structure(a.model);
    opt.model.delay = a.delay;
    opt.model.lag = a.lag;
  }
  opt.shooting_segment_s = a.segment;
  opt.robust_loss_scale = a.robust_scale;
  opt.smoothing_cutoff_hz = a.cutoff;
  opt.rho_quantile_level = a.quantile;
  opt.rho_confidence = a.confidence;
  opt.disturbance_cutoff_hz = a.disturbance_cutoff;
  opt.fit_disturbance_sinusoid = a.sinusoid;
  if (a.disturbance_sinusoids == "auto") {
    opt.max_disturbance_sinusoids = est::kDefaultMaxDisturbanceSinusoids;
  } else {
    opt.disturbance_sinusoids = std::stoi(a.disturbance_sinusoids);  // checked by the option
  }
  opt.verbose = a.common.verbose;
  opt.jobs =
      a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  return opt;
}

// Another flight trimmed as the log was, but whole unless `window` (the option `flag`, T0,T1)
// says otherwise, resampled at the fit's `step`.
est::PreprocessOptions whole_flight_options(const est::PreprocessOptions& pre,
                                            const std::vector<double>& window, const char* flag,
                                            double step) {
  est::PreprocessOptions whole = pre;
  whole.t_begin = -std::numeric_limits<double>::infinity();
  whole.t_end = std::numeric_limits<double>::infinity();
  if (!window.empty()) {
    if (window.size() != 2) throw std::invalid_argument(std::string(flag) + " takes T0,T1");
    whole.t_begin = window[0];
    whole.t_end = window[1];
  }
  whole.step = step;
  return whole;
}

// The identified model on stdout (the selection first, when --model auto chose it); with
// --verbose each channel's solver report on stderr.
void print_fit(const IdentifyArgs& a, const est::Identification& fit,
               const est::StructureSelection* selection) {
  if (selection) print_selection(std::cout, *selection);
  std::cout << "identified " << est::describe(fit.model) << " model from " << a.log << " ("
            << fit.identification_duration_s << " s, validation " << fit.validation_duration_s
            << " s)\n";
  for (const auto& ch : fit.channels) print_channel(std::cout, ch, fit.has_standard_errors);
  if (a.common.verbose) {
    for (const auto& ch : fit.channels)
      if (ch.identified) std::cerr << "solver, channel " << ch.name << ":\n" << ch.solver_report;
  }
  const est::DisturbanceEstimate& d = fit.disturbance;
  std::cout << "  rho " << d.rho << " (per channel:";
  for (const auto& ch : fit.channels) {
    if (!ch.identified) continue;
    std::cout << " " << ch.name << " " << ch.disturbance_bound << " (noise sigma "
              << ch.disturbance_noise << ")";
  }
  std::cout << "; " << d.quantile_level << "-quantile bounds at confidence " << d.confidence
            << "; raw max |d^| " << d.rho_max << ")\n";
}

int identify(const IdentifyArgs& a, bool& writing) {
  if (a.list_topics) return list_topics(a);
  // One identify (or other command) at a time into the folder: a second is refused at once.
  const app::FolderLock folder_lock(a.common.out, "wayguide identify");
  if (const std::filesystem::path entry = foreign_to_identify(a.common.out); !entry.empty()) {
    throw config::ConfigError("identify: the output folder '" + a.common.out + "' holds '" +
                              entry.string() +
                              "', which is not an identification's result: choose another "
                              "folder (-o)");
  }
  const std::string format =
      a.format.empty() ? est::log_formats().guess(a.log, est::kDefaultLogFormat) : a.format;
  const est::PreprocessOptions pre = preprocess_options(a);
  const bool automatic = a.model == "auto";
  const est::IdentifyOptions opt = identify_options(a, automatic);
  est::set_solver_logging(a.common.verbose);

  const est::FlightRecord raw = read(a.log, a, format);
  const auto [id_part, val_part] = est::preprocess(raw, pre);
  est::StructureSelection selection;
  bool selected = false;
  est::Identification fit =
      est::identify_as_asked(id_part, val_part, opt, automatic, selection, selected);
  if (!a.validate.empty()) {
    const est::FlightRecord other = read(a.validate, a, format);
    // The other flight is trimmed as the log was: its own window, then (with motion detection)
    // the part where its setpoint moves, so take-off and landing are not scored.
    est::evaluate_other_flight(
        fit, est::preprocess_whole(other, whole_flight_options(pre, a.validate_window,
                                                               "--validate-window", fit.step)));
  }
  if (!a.rho_from.empty()) {
    const est::PreprocessOptions whole = whole_flight_options(pre, a.window, "--window", fit.step);
    est::estimate_disturbance(fit, est::preprocess_whole(read(a.rho_from, a, format), whole),
                              opt.rho_quantile_level, opt.fit_disturbance_sinusoid);
    fit.warnings.push_back("rho and d^ measured on " + a.rho_from + " with these gains");
  }
  est::ReportContext ctx{a.log, format, a.validate};
  auto outputs = est::render_outputs(fit, ctx);
  {
    app::Manifest manifest;
    manifest.command = "identify";
    manifest.extra["log"] = a.log;
    manifest.extra["format"] = format;
    manifest.extra["model"] = a.model;
    manifest.extra["structure"] = est::describe(fit.model);
    if (!a.validate.empty()) manifest.extra["validate"] = a.validate;
    if (!a.rho_from.empty()) manifest.extra["rho_from"] = a.rho_from;
    outputs["manifest.json"] = app::manifest_json(manifest);
  }
  if (selected) outputs.merge(est::selection_outputs(selection));
  const std::string out = a.common.out;
  // The folder is replaced as one unit (app::ResultFolder): the files and figures go into a
  // staging folder beside it, renamed into place when all are written. A full disk, a failure or
  // an interrupt leaves the earlier identification as it was, figures included.
  writing = true;
  app::ResultFolder folder(out, foreign_to_identify, "wayguide identify");
  try {
    config::write_files_together(folder.dir(), outputs);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "; " + folder.state_after_failure());
  }
  // Warnings are diagnostics (stderr, even with --quiet); the identified model is the result
  // (stdout).
  for (const auto& w : fit.warnings) std::cerr << "warning: " << config::printable(w) << "\n";
  if (!a.common.quiet) {
    print_fit(a, fit, selected ? &selection : nullptr);
    std::cerr << "wrote " << out << "/model.yaml\n";
  }
  if (!a.common.no_plots)
    run_plotting_script("plot_identify.py", {path_argument(folder.dir())},
                        "model.yaml and the CSV files", a.common.quiet);
  folder.commit();
  report_written(a.common, out);
  return 0;
}

}  // namespace

void add_identify_command(CLI::App& app, const Plugins& /*plugins*/) {
  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify the reduced closed-loop model (eqs 6-7) and the disturbance bound "
      "from a flight log; writes DIR/model.yaml for guidance_model.from_file");
  cmd->add_option("log", a->log, "Flight log")->required()->check(CLI::ExistingFile);
  const est::LogFormatRegistry formats = est::log_formats();
  std::string guessed;
  for (const std::string& name : formats.names())
    for (const std::string& ext : formats.find(name)->extensions)
      guessed += name + " for " + ext + ", ";
  cmd->add_option(
         "-f,--format", a->format,
         formats.names_text() + " (default: " + guessed + "else " + est::kDefaultLogFormat + ")")
      ->check(CLI::IsMember(formats.names()));
  cmd->add_option("--mapping", a->mapping_file,
                  "Column mapping (YAML: time, position, velocity, heading, setpoint, ..., "
                  "angles_in_degrees, z_down; 'preset: acsl' starts from a preset)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--map", a->map,
                  "Mapping override key=value (vectors as a:b:c), e.g. --map time=t "
                  "--map position=px:py:pz --map z_down=true");
  cmd->add_option("-m,--model", a->model,
                  "auto | paper | feedforward | feedforward-integral (auto: each of the three, "
                  "with and without delay and lag, chosen by validation error; structures.csv)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "paper", "feedforward", "feedforward-integral"}));
  cmd->add_flag("--delay", a->delay, "Also fit an input delay (with a named --model)");
  cmd->add_flag("--lag", a->lag,
                "Also fit a first-order lag on the acceleration (with a named --model)");
  cmd->add_option("--validate", a->validate,
                  "Another flight of the same vehicle to score the model on (*_other_flight)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rho-from", a->rho_from,
                  "Measure d^ and rho on this (disturbed) flight with the gains fitted on LOG")
      ->check(CLI::ExistingFile);
  cmd->add_option("--validate-window", a->validate_window,
                  "Time window T0,T1 of the --validate flight, s (default: all of it, trimmed to "
                  "where its setpoint moves unless --no-motion-detect)")
      ->delimiter(',');
  cmd->add_flag("--list-topics", a->list_topics,
                "List the topics of a ULog (samples, rate, fields) and exit; no --out needed");
  cmd->add_option("--window", a->window, "Time window T0,T1 of the log to use, s")->delimiter(',');
  cmd->add_flag("--no-motion-detect", a->no_motion_detect,
                "Keep the whole log, not only the part where the setpoint moves");
  cmd->add_option("--validation-fraction", a->validation_fraction,
                  "Last fraction of the log held out for validation")
      ->capture_default_str();
  cmd->add_option("--step", a->step, "Resampling step, s (default: the log's median step)");
  cmd->add_option("--segment", a->segment, "Shooting segment length, s")->capture_default_str();
  cmd->add_option("--robust-scale", a->robust_scale,
                  "Huber threshold on a segment's RMS output error, m or rad")
      ->capture_default_str();
  cmd->add_option("--cutoff", a->cutoff, "Smoothing cutoff before differentiation, Hz")
      ->capture_default_str();
  cmd->add_option("--quantile", a->quantile,
                  "Quantile p of each |d^_i| that its bound (and rho) stands for")
      ->capture_default_str();
  cmd->add_option("--confidence", a->confidence, "Confidence of the upper bound on that quantile")
      ->capture_default_str();
  cmd->add_option("--disturbance-cutoff", a->disturbance_cutoff,
                  "Smoothing cutoff of the signals d^ is computed from, Hz")
      ->capture_default_str();
  cmd->add_flag("--sinusoid", a->sinusoid, "Fit a sinusoid to each channel of d^(t)");
  cmd->add_option("--disturbance-sinusoids", a->disturbance_sinusoids,
                  "Fit the gains together with a disturbance of an offset and N sinusoids (for a "
                  "closed-loop log whose guidance rejects a periodic disturbance); auto: N from "
                  "0 to " +
                      std::to_string(est::kDefaultMaxDisturbanceSinusoids) +
                      ", chosen with the structure on the validation part")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(0, est::kMaxDisturbanceSinusoids))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", a->jobs,
                  "Threads --model auto fits its candidate structures on (default: the number of "
                  "cores); the model is the same at any count")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-log-mb", a->max_log_mb,
                  "Largest log file to read, MiB (a larger one is refused before it is read)")
      ->capture_default_str();
  // --no-plots: no figures (tools/plot_identify.py DIR draws DIR/figures/ later); --verbose also
  // prints the solver's reports and its log (Ceres, glog).
  add_common_options(cmd, a->common, "results/<log file name>-identified", true);
  cmd->callback([a] {
    if (a->common.out.empty())
      a->common.out =
          "results/" + folder_name(std::filesystem::path(a->log).stem().string()) + "-identified";
    bool writing = false;
    try {
      identify(*a, writing);
    } catch (const std::exception& e) {
      // Everything is rendered before anything is written, so a failed fit writes nothing; a
      // failure while writing says itself which files it changed.
      std::cerr << "identify: failed" << (writing ? "" : ", no model written") << ": "
                << config::printable(e.what()) << "\n";
      // A log or an option that cannot be used is bad input (2); a fit that fails is 1.
      const bool bad_input = dynamic_cast<const est::LogError*>(&e) != nullptr ||
                             dynamic_cast<const std::invalid_argument*>(&e) != nullptr ||
                             dynamic_cast<const config::ConfigError*>(&e) != nullptr;
      throw CLI::RuntimeError(bad_input ? kExitUsage : kExitFailed);
    }
  });
}

}  // namespace wayguide::cli

WAYGUIDE_COMMAND(identify, wayguide::cli::add_identify_command);
