// The C++ half of the `wayguide` Python package (_wayguide): scenarios, flights, campaigns,
// identification and planning through the library's own code paths, and guidance laws written in
// Python. The Python half (python/wayguide/__init__.py) turns what this returns into Flight
// objects, numpy arrays and DataFrames.
//
// Threads and the GIL: every flight, campaign, fit and plan runs with the GIL released. A
// guidance law written in Python re-acquires it around each call into Python, so campaigns fly
// such a law on several threads (one law object per run), and a Python exception inside the law
// ends the flight as a C++ exception that carries the Python message and traceback.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "python_guidance.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/yaml_path.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/math/rotation.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "yaml_bridge.hpp"

#ifdef WAYGUIDE_HAS_ESTIMATORS
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/log_formats.hpp"
#include "wayguide/estimators/log_readers.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/report.hpp"
#endif
#ifdef WAYGUIDE_HAS_PLANNERS
#include "wayguide/planners/scenario_planning.hpp"
#include "wayguide/version.hpp"
#endif

namespace py = pybind11;

namespace wayguide::python {
namespace {

#include "paper_scenario.inc"  // kPaperScenarioYaml: experiments/paper/scenario.yaml

// ---- scenarios ---------------------------------------------------------------------------------

/// A scenario with the text it was read from and the set() calls made on it since. Every set()
/// loads the text again, applies the overrides in order and parses the tree: the same dotted
/// paths and the same validation as a campaign's overrides, and the untouched parts keep their
/// line numbers for messages.
struct ScenarioHandle {
  std::string text;
  std::vector<std::pair<std::string, YAML::Node>> overrides;
  scenario::Scenario scenario;
  bool built_in = false;

  YAML::Node tree() const {
    YAML::Node root = YAML::Load(text);
    for (const auto& [path, value] : overrides)
      config::set_yaml_path(root, path, YAML::Clone(value), scenario.file);
    return root;
  }
};

ScenarioHandle load_scenario_handle(const std::string& file) {
  ScenarioHandle h;
  h.scenario = scenario::load_scenario(file);  // the command's own path, with its messages
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  h.text = text.str();
  return h;
}

ScenarioHandle paper_scenario_handle() {
  ScenarioHandle h;
  h.text = kPaperScenarioYaml;
  h.scenario = scenario::paper_scenario();
  h.built_in = true;
  return h;
}

void set_in_scenario(ScenarioHandle& h, const std::string& path, const py::handle& value) {
  ScenarioHandle edited = h;
  edited.overrides.emplace_back(path, to_yaml(value, path));
  scenario::Scenario parsed = scenario::parse_scenario_node(edited.tree(), h.scenario.file);
  if (h.built_in) parsed.directory = ".";
  h.overrides = std::move(edited.overrides);
  h.scenario = std::move(parsed);
}

py::object get_in_scenario(const ScenarioHandle& h, const std::string& path) {
  YAML::Node node = h.tree();
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (node.IsSequence()) {
      std::size_t index = 0;
      const char* end = key.data() + key.size();
      auto [p, ec] = std::from_chars(key.data(), end, index);
      if (ec != std::errc() || p != end || index >= node.size())
        throw py::key_error(path + ": '" + key + "' is not an index of the list");
      node.reset(node[index]);
    } else if (node.IsMap() && node[key]) {
      node.reset(node[key]);
    } else {
      throw py::key_error(path + ": '" + key + "' is not in the scenario file");
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return from_yaml(node);
}

std::string scenario_yaml(const ScenarioHandle& h) {
  YAML::Emitter out;
  out << h.tree();
  return std::string(out.c_str()) + "\n";
}

Eigen::MatrixXd waypoint_matrix(const std::vector<Waypoint>& waypoints) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(waypoints.size()), 4);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    m.row(row) << waypoints[i].position_g.transpose(), waypoints[i].heading;
  }
  return m;
}

// ---- flights -----------------------------------------------------------------------------------

/// timeseries.csv as columns, read back from the recorder's own text (so the arrays hold the
/// file's numbers exactly; an empty cell is NaN).
std::pair<std::vector<std::string>, std::vector<std::vector<double>>> parse_columns(
    const std::string& csv) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  std::size_t pos = csv.find('\n');
  {
    const std::string header = csv.substr(0, pos);
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = header.find(',', start);
      names.push_back(header.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  columns.resize(names.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  while (pos != std::string::npos && pos + 1 < csv.size()) {
    const std::size_t begin = pos + 1;
    const std::size_t line_end = csv.find('\n', begin);
    const char* p = csv.data() + begin;
    const char* end = csv.data() + (line_end == std::string::npos ? csv.size() : line_end);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const char* cell_end = std::find(p, end, ',');
      double v = nan;
      if (cell_end != p) std::from_chars(p, cell_end, v);
      columns[c].push_back(v);
      p = cell_end == end ? end : cell_end + 1;
    }
    pos = line_end;
  }
  return {names, columns};
}

py::dict run_flight(const ScenarioHandle& handle, const py::object& guidance, bool timeseries,
                    bool reproducible) {
  scenario::GuidanceRegistry registry = cli::make_registry();
  std::string name;
  if (py::isinstance<py::str>(guidance)) {
    name = guidance.cast<std::string>();
  } else {
    name = guidance.attr("_wayguide_name")().cast<std::string>();
    // One law object, flown once: the builder hands it over (its parameters are its own, so
    // the scenario may not give any).
    auto taken = std::make_shared<std::unique_ptr<Guidance>>(python_guidance(guidance, name));
    registry.add(
        name, "a guidance law written in Python",
        [taken](config::YamlMap&, const scenario::GuidanceContext&) -> std::unique_ptr<Guidance> {
          if (!*taken) throw config::ConfigError("the Python guidance law was already used");
          return std::move(*taken);
        });
  }
  scenario::Scenario scenario = handle.scenario;
  std::string metrics;
  std::string csv;
  std::string status;
  {
    py::gil_scoped_release release;
    cli::prepare_scenario(scenario);
    app::TimeseriesRecorder recorder;
    const RunResult result =
        app::run_guidance(scenario, name, registry, timeseries ? &recorder : nullptr);
    metrics =
        app::metrics_json(scenario.name, name, scenario.sim.seed, result, reproducible).dump();
    status = to_string(result.status);
    if (timeseries) csv = recorder.csv();
  }
  py::dict out;
  out["guidance"] = name;
  out["status"] = status;
  out["metrics_json"] = metrics;
  if (timeseries) {
    auto [names, columns] = parse_columns(csv);
    py::dict series;
    for (std::size_t c = 0; c < names.size(); ++c) {
      py::array_t<double> a(static_cast<py::ssize_t>(columns[c].size()));
      std::copy(columns[c].begin(), columns[c].end(), a.mutable_data());
      series[py::str(names[c])] = a;
    }
    out["timeseries"] = series;
    out["columns"] = names;
  }
  return out;
}

// ---- campaigns ---------------------------------------------------------------------------------

py::dict run_campaign(const py::object& source, unsigned jobs, bool quick,
                      const std::string& out_dir, const py::dict& laws, bool trajectories) {
  scenario::GuidanceRegistry registry = cli::make_registry();
  for (const auto& item : laws) {
    const std::string name = py::str(item.first).cast<std::string>();
    registry.add(name, "a guidance law written in Python",
                 python_builder(py::reinterpret_borrow<py::object>(item.second), name));
  }
  std::optional<std::string> file;
  YAML::Node tree;
  if (py::isinstance<py::dict>(source)) tree = to_yaml(source, "campaign");
  else file = py::str(source).cast<std::string>();

  app::CampaignSummary summary;
  std::size_t combinations = 0;
  {
    py::gil_scoped_release release;
    const app::Campaign campaign = file ? app::load_campaign(*file, quick, registry)
                                        : app::parse_campaign(tree, "<dict>", quick, registry);
    combinations = campaign.combinations.size();
    app::CampaignOptions options;
    options.out_dir = out_dir;
    options.threads = std::max(1u, jobs);
    options.progress = app::CampaignOptions::Progress::Never;
    options.write_trajectories = trajectories;
    options.prepare = [](scenario::Scenario& sc) { cli::prepare_scenario(sc); };
    summary = app::run_campaign(campaign, registry, options);
  }
  py::dict out;
  out["total"] = summary.total;
  out["ran"] = summary.ran;
  out["failed"] = summary.failed;
  out["wall_time_s"] = summary.wall_time_s;
  out["combinations"] = combinations;
  return out;
}

// ---- identification and planning ---------------------------------------------------------------

#ifdef WAYGUIDE_HAS_ESTIMATORS
py::object identify(const std::string& log, const std::string& format_in, const std::string& model,
                    bool delay, bool lag, const std::optional<std::pair<double, double>>& window,
                    bool detect_motion, const std::string& validate, const std::string& out_dir,
                    int disturbance_sinusoids, double disturbance_cutoff_hz) {
  namespace est = wayguide::estimators;
  // Ceres' log (glog, written to fd 2) stays off a notebook's cells, as the command keeps it off
  // the terminal without --verbose.
  est::set_solver_logging(false);
  std::string yaml;
  {
    py::gil_scoped_release release;
    std::string format = format_in;
    if (format.empty()) format = est::log_formats().guess(log, est::kDefaultLogFormat);
    est::PreprocessOptions pre;
    pre.detect_motion = detect_motion;
    if (window) {
      pre.t_begin = window->first;
      pre.t_end = window->second;
    }
    const bool automatic = model == "auto";
    if (automatic && (delay || lag)) {
      throw std::invalid_argument(
          "delay and lag choose within a named model; model='auto' tries every structure with "
          "and without them");
    }
    est::IdentifyOptions opt;
    if (!automatic) {
      opt.model.structure = est::parse_model_structure(model);
      opt.model.delay = delay;
      opt.model.lag = lag;
    }
    // -1: the lines chosen with the structure, as the command's default.
    if (disturbance_sinusoids < 0)
      opt.max_disturbance_sinusoids = est::kDefaultMaxDisturbanceSinusoids;
    else opt.disturbance_sinusoids = disturbance_sinusoids;
    opt.disturbance_cutoff_hz = disturbance_cutoff_hz;
    const est::FlightRecord raw = est::read_flight_log(log, format, std::nullopt);
    const auto [id_part, val_part] = est::preprocess(raw, pre);
    est::StructureSelection selection;
    bool selected = false;
    est::Identification fit =
        est::identify_as_asked(id_part, val_part, opt, automatic, selection, selected);
    if (!validate.empty()) {
      est::PreprocessOptions whole = pre;
      whole.t_begin = -std::numeric_limits<double>::infinity();
      whole.t_end = std::numeric_limits<double>::infinity();
      whole.step = fit.step;
      est::evaluate_other_flight(
          fit, est::preprocess_whole(est::read_flight_log(validate, format, std::nullopt), whole));
    }
    const est::ReportContext context{log, format, validate};
    if (!out_dir.empty()) {
      auto outputs = est::render_outputs(fit, context);
      if (selected) outputs.merge(est::selection_outputs(selection));
      est::write_outputs(out_dir, outputs);
    }
    yaml = est::model_yaml(fit, context);
  }
  return from_yaml(YAML::Load(yaml));
}
#endif

#ifdef WAYGUIDE_HAS_PLANNERS
Eigen::MatrixXd plan(const ScenarioHandle& handle) {
  scenario::Scenario scenario = handle.scenario;
  py::gil_scoped_release release;
  if (!planners::has_places(scenario))
    throw config::ConfigError(scenario.file + ": the scenario has no `places:` to plan");
  const planners::PlanResult result = planners::plan_scenario(scenario);
  return waypoint_matrix(result.waypoints());
}
#endif

}  // namespace
}  // namespace wayguide::python

PYBIND11_MODULE(_wayguide, m) {
  using namespace wayguide;
  using namespace wayguide::python;
  m.doc() = "wayguide's C++ core; use the `wayguide` package";
  m.attr("__version__") = version_string();
  m.attr("__commit__") = build_commit();

  static py::exception<config::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<PythonGuidanceError> guidance_error(m, "GuidanceError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      config_error(e.what());
    } catch (const PythonGuidanceError& e) {
      guidance_error(e.what());
    }
  });

  py::class_<ScenarioHandle>(m, "Scenario",
                             "A scenario file, parsed and validated; set() edits it by dotted path")
      .def("set", &set_in_scenario, py::arg("path"), py::arg("value"),
           "Sets the value at a dotted path (map keys, list indices), as a campaign's `set:` "
           "does, and validates the scenario again; raises ConfigError (and changes nothing) "
           "when the result is not a valid scenario")
      .def("get", &get_in_scenario, py::arg("path"), "The value at a dotted path of the file")
      .def("copy", [](const ScenarioHandle& h) { return h; })
      .def("__copy__", [](const ScenarioHandle& h) { return h; })
      .def("__deepcopy__", [](const ScenarioHandle& h, const py::dict&) { return h; })
      .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario.name; })
      .def_property_readonly("file", [](const ScenarioHandle& h) { return h.scenario.file; })
      .def_property_readonly("seed", [](const ScenarioHandle& h) { return h.scenario.sim.seed; })
      .def_property_readonly("step", [](const ScenarioHandle& h) { return h.scenario.sim.step; })
      .def_property_readonly("guidance_laws",
                             [](const ScenarioHandle& h) { return h.scenario.guidance_names; })
      .def_property_readonly(
          "waypoints",
          [](const ScenarioHandle& h) { return waypoint_matrix(h.scenario.sim.waypoints); },
          "The waypoints as an (n, 4) array: x, y, z [m], heading [rad]")
      .def_property_readonly("yaml", &scenario_yaml, "The scenario (with every set()) as YAML")
      .def("__repr__", [](const ScenarioHandle& h) {
        return "<wayguide.Scenario '" + h.scenario.name + "' from " + h.scenario.file + ">";
      });

  m.def(
      "load_scenario",
      [](const py::object& path) {
        const std::string file = py::str(path).cast<std::string>();
        py::gil_scoped_release release;
        return load_scenario_handle(file);
      },
      py::arg("path"));
  m.def("paper_scenario", &paper_scenario_handle,
        "The paper's scenario, built in (experiments/paper/scenario.yaml)");

  py::class_<StateView>(m, "State", "The measured vehicle state a guidance law sees")
      .def_readonly("position", &StateView::position, "r_g, m")
      .def_readonly("velocity", &StateView::velocity, "v_g, m/s")
      .def_readonly("attitude", &StateView::attitude, "1-2-3 angles (alpha1, alpha2, alpha3), rad")
      .def_readonly("rates", &StateView::rates, "body rates w_b, rad/s")
      .def_readonly("heading", &StateView::heading, "psi, rad")
      .def_readonly("heading_rate", &StateView::heading_rate, "psi dot, rad/s");
  py::class_<ReferenceView>(m, "Reference", "The filtered reference eta and its derivatives")
      .def_readonly("position", &ReferenceView::position, "eta 1:3, m")
      .def_readonly("velocity", &ReferenceView::velocity, "eta dot 1:3, m/s")
      .def_readonly("acceleration", &ReferenceView::acceleration, "eta ddot 1:3, m/s^2")
      .def_readonly("heading", &ReferenceView::heading, "eta 4, rad")
      .def_readonly("heading_rate", &ReferenceView::heading_rate, "rad/s")
      .def_readonly("heading_acceleration", &ReferenceView::heading_acceleration, "rad/s^2")
      .def_readonly("target", &ReferenceView::target, "the active waypoint (x, y, z, psi)")
      .def_readonly("waypoint", &ReferenceView::waypoint, "index of the active waypoint");

  m.def("_run", &run_flight, py::arg("scenario"), py::arg("guidance"), py::arg("timeseries"),
        py::arg("reproducible"));
  m.def("_campaign", &run_campaign, py::arg("source"), py::arg("jobs"), py::arg("quick"),
        py::arg("out"), py::arg("laws"), py::arg("trajectories"));
  m.def("guidance_laws", [] {
    const scenario::GuidanceRegistry registry = cli::make_registry();
    py::dict out;
    for (const std::string& name : registry.names())
      out[py::str(name)] = registry.description(name);
    return out;
  });
  m.def("_timeseries_columns", [] { return app::timeseries_columns(); });
#ifdef WAYGUIDE_HAS_ESTIMATORS
  m.def("_identify", &identify, py::arg("log"), py::arg("format"), py::arg("model"),
        py::arg("delay"), py::arg("lag"), py::arg("window"), py::arg("detect_motion"),
        py::arg("validate"), py::arg("out"), py::arg("disturbance_sinusoids"),
        py::arg("disturbance_cutoff"));
#endif
#ifdef WAYGUIDE_HAS_PLANNERS
  m.def("_plan", &plan, py::arg("scenario"));
#endif
}
