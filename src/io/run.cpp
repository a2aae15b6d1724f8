#include "wayguide/io/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <variant>

#include "wayguide/io/atomic_file.hpp"
#include "wayguide/io/manifest.hpp"
#include "wayguide/io/result_folder.hpp"
#include "wayguide/io/subprocess.hpp"

namespace wayguide::io {

GuidanceContext guidance_context(const Scenario& scenario) {
  GuidanceContext ctx;
  ctx.model = scenario.guidance_model;
  ctx.step = scenario.sim.step;
  ctx.environment = scenario.sim.environment;
  ctx.vehicle_mass = scenario.sim.vehicle.mass;
  ctx.gravity = scenario.sim.vehicle.gravity;
  const RotorParams& rotor = scenario.sim.vehicle.rotor;
  ctx.max_total_thrust = 4.0 * rotor.thrust_coefficient * rotor.max_speed * rotor.max_speed;
  ctx.rho_hat = scenario.rho_hat;
  ctx.channel_rho_hat = scenario.channel_rho_hat;
  return ctx;
}

namespace {

std::unique_ptr<Guidance> build_guidance(const Scenario& scenario, const std::string& name,
                                         const GuidanceRegistry& registry) {
  // A non-const handle: on a const Node a missing key is an invalid node that throws when read.
  YAML::Node all = scenario.guidance_params;
  YAML::Node params = all ? all[name] : YAML::Node();
  YamlMap map(params, scenario.file, "guidance." + name);
  return registry.build(name, map, guidance_context(scenario));
}

bool is_run_file(const std::filesystem::directory_entry& entry,
                 std::initializer_list<const char*> names) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() &&
         std::any_of(names.begin(), names.end(), [&name](const char* n) { return name == n; });
}

}  // namespace

nlohmann::json environment_json(const Environment& env) {
  const auto vec = [](const Vector3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  if (env.bounds) j["bounds"] = {{"min", vec(env.bounds->first)}, {"max", vec(env.bounds->second)}};
  j["vehicle_radius"] = env.vehicle_radius;
  j["safety_clearance"] = env.safety_clearance;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const Obstacle& o : env.obstacles) {
    if (const auto* b = std::get_if<BoxObstacle>(&o)) {
      obstacles.push_back(
          {{"type", "box"}, {"min", vec(b->min_corner)}, {"max", vec(b->max_corner)}});
    } else if (const auto* c = std::get_if<CylinderObstacle>(&o)) {
      obstacles.push_back({{"type", "cylinder"},
                           {"center", {c->center_xy.x(), c->center_xy.y()}},
                           {"radius", c->radius},
                           {"z_min", c->z_min},
                           {"z_max", c->z_max}});
    } else if (const auto* s = std::get_if<SphereObstacle>(&o)) {
      obstacles.push_back({{"type", "sphere"}, {"center", vec(s->center)}, {"radius", s->radius}});
    }
  }
  j["obstacles"] = obstacles;
  return j;
}

std::filesystem::path foreign_to_run_results(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    fs::path name = entry.path().filename();
    if (is_leftover_of_a_writer(name)) continue;
    if (entry.is_directory()) {
      if (name == "figures") continue;  // tools/plot_run.py's
      for (const fs::directory_entry& inner : fs::directory_iterator(entry.path())) {
        if (is_leftover_of_a_writer(inner.path().filename())) continue;
        if (!is_run_file(inner, {"metrics.json", "timeseries.csv", "timeseries.units.json"}))
          return name / inner.path().filename();
      }
      continue;
    }
    if (!is_run_file(entry,
                     {"summary.md", "summary.csv", "summary.units.json", "waypoints.csv",
                      "waypoints.units.json", "obstacles.json", "report.html", "manifest.json"}))
      return name;
  }
  return {};
}

RunResult run_guidance(const Scenario& scenario, const std::string& guidance,
                       const GuidanceRegistry& registry, StepObserver* observer) {
  std::unique_ptr<Guidance> g = build_guidance(scenario, guidance, registry);
  std::unique_ptr<Disturbance> d = build_disturbance(scenario);
  // No measurement model at all when it is ideal: the default flight takes the same path as
  // always, bit for bit.
  NoisyDelayedMeasurement measurement(scenario.measurement);
  return simulate(scenario.sim, *g, *d, observer,
                  scenario.measurement.ideal() ? nullptr : &measurement);
}

std::vector<SummaryRow> run_and_write(const Scenario& scenario,
                                      const std::vector<std::string>& guidance,
                                      const GuidanceRegistry& registry, const RunOptions& options) {
  if (guidance.empty()) throw ConfigError("no guidance law to run");
  if (options.log_every == 0) throw ConfigError("--log-every must be >= 1, got 0");
  // Everything that can be wrong with the input is found before the first flight.
  for (const std::string& name : guidance) (void)build_guidance(scenario, name, registry);
  // The outputs are written into a fresh folder beside the target and put in its place when all
  // of them are whole, so that the folder never mixes two runs' files.
  ResultFolder folder(options.out_dir, foreign_to_run_results, "wayguide run");
  const std::filesystem::path out = folder.dir();
  std::vector<SummaryRow> rows;
  try {
    for (const std::string& name : guidance) {
      std::error_code ec;
      std::filesystem::create_directories(out / name, ec);
      if (ec)
        throw std::runtime_error("cannot create the folder '" + (out / name).string() +
                                 "': " + ec.message());
    }
    std::size_t index = 0;
    for (const std::string& name : guidance) {
      ++index;
      const std::filesystem::path dir = out / name;
      // Streamed to disk as it is flown: memory stays bounded however long the flight.
      std::optional<TimeseriesFileWriter> series;
      if (options.write_timeseries) series.emplace(dir / "timeseries.csv", options.log_every);
      const RunResult result = run_guidance(scenario, name, registry, series ? &*series : nullptr);
      if (series) {
        series->finish();
        write_file_atomically(dir / "timeseries.units.json", series->units_json());
      }
      write_file_atomically(
          dir / "metrics.json",
          metrics_json(scenario.name, name, scenario.sim.seed, result, options.reproducible)
                  .dump(2) +
              "\n");
      if (options.progress) {
        std::cerr << fmt::format(
            "[{}/{}] {:<14} {:<10} {}/{} waypoints, RMS error {:.4f} m, {:.2f} s\n", index,
            guidance.size(), name, to_string(result.status), result.metrics.waypoints_reached,
            result.metrics.waypoints_total, result.metrics.rms_tracking_error_m,
            result.metrics.wall_time_s);
      }
      rows.push_back({name, result});
    }
    std::string waypoints = csv_header(waypoint_columns());
    for (const Waypoint& w : scenario.sim.waypoints)
      waypoints += fmt::format("{},{},{},{}\n", w.position_g.x(), w.position_g.y(),
                               w.position_g.z(), w.heading);
    write_file_atomically(out / "waypoints.csv", waypoints);
    if (!scenario.sim.environment.empty())
      write_file_atomically(out / "obstacles.json",
                            environment_json(scenario.sim.environment).dump(2) + "\n");
    write_file_atomically(out / "summary.md", summary_markdown(scenario.name, rows));
    write_file_atomically(out / "waypoints.units.json", units_json(waypoint_columns()));
    write_file_atomically(out / "summary.csv", summary_csv(rows));
    write_file_atomically(out / "summary.units.json", units_json(summary_columns()));
    Manifest manifest;
    manifest.command = "run";
    manifest.scenarios.push_back({scenario.name, scenario.file, "", scenario.yaml});
    manifest.seeds = {scenario.sim.seed};
    manifest.guidance = guidance;
    write_file_atomically(out / "manifest.json", manifest_json(manifest));
    if (options.plots) make_figures(out, options.out_dir, options.quiet);
    folder.commit();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "; " + folder.state_after_failure());
  }
  return rows;
}

namespace {

// Runs tools/<script> FOLDER [--shown-as SHOWN]; false, with a warning, when it cannot.
bool run_plotting_script(const std::string& name, const std::filesystem::path& folder,
                         const std::filesystem::path& shown_as, bool quiet) {
  const std::filesystem::path script = helper_script(name);
  if (!std::filesystem::exists("/usr/bin/python3") || script.empty()) {
    std::cerr << "warning: no figures: /usr/bin/python3 or tools/" << name << " is missing\n";
    return false;
  }
  // An argument vector, never a shell command line: no path can be read as shell syntax.
  std::vector<std::string> argv = {"/usr/bin/python3", script.string(), folder.string()};
  if (!shown_as.empty()) argv.insert(argv.end(), {"--shown-as", shown_as.string()});
  if (quiet) argv.emplace_back("--quiet");
  int rc = 0;
  try {
    rc = run_program(argv);
  } catch (const std::exception& e) {
    std::cerr << "warning: no figures: " << e.what() << "\n";
    return false;
  }
  if (rc != 0) {
    std::cerr << "warning: the plotting script " << script << " failed (exit " << rc
              << "); the CSV and JSON results are complete\n";
    return false;
  }
  return true;
}

}  // namespace

bool make_figures(const std::filesystem::path& results_dir, const std::filesystem::path& shown_as,
                  bool quiet) {
  return run_plotting_script("plot_run.py", results_dir, shown_as, quiet);
}

bool make_campaign_report(const std::filesystem::path& campaign_dir, bool quiet) {
  return run_plotting_script("campaign_report.py", campaign_dir, {}, quiet);
}

}  // namespace wayguide::io
