#pragma once
/// @file
/// Running a scenario with one or more guidance laws and writing the results (`wayguide run`).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wayguide/app/results.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::app {

/// The context a scenario gives its guidance builders.
scenario::GuidanceContext guidance_context(const scenario::Scenario& scenario);

/// One flight, assembled from a resolved scenario (as RotorPy's Environment): the vehicle and
/// its inner loops (`scenario.sim`), the disturbance (`scenario.disturbances`), what the
/// guidance sees (`scenario.measurement`: ideal, or noisy and delayed) and the guidance law with
/// its `guidance.<name>` parameters. `wayguide run` and campaigns both fly through it; a
/// campaign resolves each scenario/setting combination once and assembles one Flight per run.
class Flight {
 public:
  /// Builds every part; throws ConfigError naming file, line and key for a bad law or parameter.
  /// `scenario` must outlive the Flight.
  Flight(const scenario::Scenario& scenario, const std::string& guidance,
         const scenario::GuidanceRegistry& registry);

  /// The guidance law as built (before the flight, e.g. to check it).
  const Guidance& guidance() const { return *guidance_; }

  /// Flies once from t = 0; `observer`, when given, sees every step.
  RunResult fly(StepObserver* observer = nullptr);

 private:
  const scenario::Scenario& scenario_;
  std::unique_ptr<Guidance> guidance_;
  std::unique_ptr<Disturbance> disturbance_;
  /// None when the measurement is ideal: the flight then takes the simulator's path without a
  /// measurement model, bit for bit as it always has.
  std::optional<NoisyDelayedMeasurement> measurement_;
};

/// Builds the law `guidance` for `scenario` from its guidance.<name> mapping (possibly absent);
/// throws ConfigError naming file, line and key.
std::unique_ptr<Guidance> build_guidance(const scenario::Scenario& scenario,
                                         const std::string& guidance,
                                         const scenario::GuidanceRegistry& registry);

/// Flight(scenario, guidance, registry).fly(observer).
RunResult run_guidance(const scenario::Scenario& scenario, const std::string& guidance,
                       const scenario::GuidanceRegistry& registry,
                       StepObserver* observer = nullptr);

/// What a run reports after each law it has flown (RunOptions::on_progress).
struct FlightProgress {
  std::size_t index = 0;  ///< 1 for the first law
  std::size_t count = 0;  ///< laws in the run
  std::string guidance;
  MissionStatus status = MissionStatus::Completed;
  std::size_t waypoints_reached = 0;
  std::size_t waypoints_total = 0;
  double rms_tracking_error_m = 0.0;
  double wall_time_s = 0.0;
};

struct RunOptions {
  std::filesystem::path out_dir = "results/paper";
  bool write_timeseries = true;
  /// Write every N-th step of the time series (and the last); 1 writes every step.
  std::size_t log_every = 1;
  bool reproducible = false;  ///< no wall-clock fields in the files
  /// Called after each law is flown and its files are written (`wayguide run` prints a line on
  /// stderr); none: nothing is reported.
  std::function<void(const FlightProgress&)> on_progress;
  /// Draws the figures into `dir`, the staging folder, once every result file is in it and before
  /// it takes out_dir's place, so that the folder appears whole, figures included; `shown_as`
  /// is out_dir, the folder's name in messages. `wayguide run` runs tools/plot_run.py
  /// (cli::make_figures); none: no figures.
  std::function<void(const std::filesystem::path& dir, const std::filesystem::path& shown_as)>
      draw_figures;
};

/// Runs every named law on the scenario and writes DIR/<law>/{timeseries.csv,metrics.json},
/// DIR/waypoints.csv, DIR/obstacles.json (a scenario with an environment), DIR/summary.{md,csv}
/// and what options.draw_figures draws (DIR/figures/, DIR/report.html), as one unit
/// (io/result_folder.hpp): into a fresh folder beside DIR that takes DIR's place when every file
/// is written. Throws for bad input before anything runs, ConfigError when DIR holds files that
/// are not a run's results, and std::runtime_error (saying that DIR is as it was) when a file
/// cannot be written.
std::vector<SummaryRow> run_and_write(const scenario::Scenario& scenario,
                                      const std::vector<std::string>& guidance,
                                      const scenario::GuidanceRegistry& registry,
                                      const RunOptions& options);

/// The first entry of `dir` that `wayguide run` does not write, or an empty path when `dir`
/// holds only a run's results (DIR/<law>/{metrics.json,timeseries.csv}, DIR/summary.{md,csv},
/// DIR/waypoints.csv, DIR/obstacles.json, DIR/report.html, DIR/figures/, and temporaries of a killed writer).
std::filesystem::path foreign_to_run_results(const std::filesystem::path& dir);

}  // namespace wayguide::app
