#include "wayguide/app/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <initializer_list>
#include <optional>
#include <variant>

#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/scenario/environment_json.hpp"

namespace wayguide::app {

using scenario::environment_json;

using config::ConfigError;
using config::write_file_atomically;
using config::YamlMap;
using scenario::build_disturbance;
using scenario::GuidanceContext;
using scenario::GuidanceRegistry;
using scenario::Scenario;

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
  ctx.inner_loop = scenario.sim.inner_loop;
  ctx.rotor_time_constant = rotor.time_constant;
  return ctx;
}

std::unique_ptr<Guidance> build_guidance(const Scenario& scenario, const std::string& name,
                                         const GuidanceRegistry& registry) {
  // The law's own mapping, found without operator[] on the shared tree: a non-const lookup of a
  // missing key writes into the tree, and campaigns build laws from one tree on many threads.
  YAML::Node params;
  const YAML::Node& all = scenario.guidance_params;
  if (all && all.IsMap())
    for (const auto& item : all)
      if (item.first.IsScalar() && item.first.Scalar() == name) params.reset(item.second);
  YamlMap map(params, scenario.file, "guidance." + name);
  return registry.build(name, map, guidance_context(scenario));
}

Flight::Flight(const Scenario& scenario, const std::string& guidance,
               const GuidanceRegistry& registry)
    : scenario_(scenario),
      guidance_(build_guidance(scenario, guidance, registry)),
      disturbance_(build_disturbance(scenario)) {
  if (!scenario.measurement.ideal()) measurement_.emplace(scenario.measurement);
}

RunResult Flight::fly(StepObserver* observer) {
  return simulate(scenario_.sim, *guidance_, *disturbance_, observer,
                  measurement_ ? &*measurement_ : nullptr);
}

namespace {

bool is_run_file(const std::filesystem::directory_entry& entry,
                 std::initializer_list<const char*> names) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() &&
         std::any_of(names.begin(), names.end(), [&name](const char* n) { return name == n; });
}

}  // namespace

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
  return Flight(scenario, guidance, registry).fly(observer);
}

std::vector<SummaryRow> run_and_write(const Scenario& scenario,
                                      const std::vector<std::string>& guidance,
                                      const GuidanceRegistry& registry, const RunOptions& options) {
  if (guidance.empty()) throw ConfigError("no guidance law to run");
  if (options.log_every == 0) throw ConfigError("log_every must be >= 1, got 0");
  // Everything that can be wrong with the input is found before the first flight.
  for (const std::string& name : guidance) (void)build_guidance(scenario, name, registry);
  // The outputs are written into a fresh folder beside the target and put in its place when all
  // of them are whole, so that the folder never mixes two runs' files.
  ResultFolder folder(options.out_dir, foreign_to_run_results, "wayguide run");
  const std::filesystem::path out = folder.dir();
  std::vector<SummaryRow> rows;
  try {
    for (const std::string& name : guidance) {
      // Under the gate: an interrupt's clean-up removes the staging folder whole, never while
      // a folder is being made in it (which would make it again, or leave part of it).
      const config::WriteGuard guard;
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
      if (options.on_progress) {
        const RunMetrics& m = result.metrics;
        options.on_progress({index, guidance.size(), name, result.status, m.waypoints_reached,
                             m.waypoints_total, m.rms_tracking_error_m, m.wall_time_s});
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
    if (options.draw_figures) options.draw_figures(out, options.out_dir);
    folder.commit();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "; " + folder.state_after_failure());
  }
  return rows;
}

}  // namespace wayguide::app
