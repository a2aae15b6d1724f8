#pragma once
/// @file
/// Campaigns: every combination of scenarios × settings (disturbances, mismatches, sweeps) ×
/// guidance laws × seeds, flown on a pool of threads, one CSV row per run (docs/campaigns.md).
///
/// Each run's scenario is the scenario file's YAML tree with the setting's overrides applied
/// (dotted paths such as `reference.pole` or `disturbances.0.force.amplitude`) and its seed set,
/// then parsed by scenario::parse_scenario_node, so every override passes the scenario's validation.
/// A run's result depends only on that tree, the law and the seed: runs.csv is byte-identical
/// whatever the number of threads and whatever order runs finish in. Wall-clock times, which are
/// not reproducible, go to timing.csv.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/measurement.hpp"
#include "wayguide/sim/random.hpp"

namespace wayguide::app {

/// A random 3-vector drawn per run: uniform in a box [−a, a] per axis, on a sphere of radius r
/// (a uniform direction at that length), or in a ball of radius r (uniform in volume).
struct RandomVector {
  enum class Shape { None, Box, Sphere, Ball };
  Shape shape = Shape::None;
  Eigen::Vector3d half_width = Eigen::Vector3d::Zero();  ///< a of the box
  double radius = 0.0;                                   ///< r of the sphere or ball
  /// The longest vector it can draw.
  double max_norm() const;
  Eigen::Vector3d draw(SeededRandom& rng) const;
  std::string text() const;  ///< for the configuration hash
};

/// A setting's `initial_conditions:`: each run draws these from its own seed (one stream per
/// quantity) and adds them to the scenario's simulation.initial_* values.
struct InitialConditionDraws {
  RandomVector velocity;         ///< m/s, ground frame
  RandomVector position_offset;  ///< m, ground frame
  RandomVector attitude;         ///< 1-2-3 angles, rad
  RandomVector rates;            ///< rad/s, body frame
  bool any() const;
  std::string text() const;
  /// Adds this run's draws to `sim` (deterministic in `seed`).
  void apply(std::uint64_t seed, SimulationConfig& sim) const;
};

/// The most runs (scenarios × settings × methods × seeds) a campaign may have unless its
/// `limits.max_runs` allows more; checked before any run is made.
constexpr std::uint64_t kDefaultMaxCampaignRuns = 1000000;

/// One flight of a campaign.
struct CampaignRun {
  std::size_t index = 0;        ///< position in the campaign's fixed order (rows sort by it)
  std::size_t combination = 0;  ///< index into Campaign::combinations
  std::string method;           ///< guidance law name
  std::uint64_t seed = 1;
  bool record_trajectory = false;
  std::string hash;  ///< 16 hex digits of the run's configuration (for --resume)
};

/// A scenario parsed once and shared by the runs of one combination; each run flies a copy.
class SharedScenario {
 public:
  explicit SharedScenario(scenario::Scenario sc) : scenario_(std::move(sc)) {}
  const scenario::Scenario& get() const { return scenario_; }
  /// A copy with YAML trees of its own: laws and disturbances are built from the copy's trees,
  /// and yaml-cpp writes into a tree even to look a missing key up, so runs on several threads
  /// never read one tree. Thread-safe.
  scenario::Scenario copy() const;

 private:
  scenario::Scenario scenario_;
  mutable std::mutex mutex_;
};

/// A scenario with one setting applied: what every run of it shares except law and seed.
struct CampaignCombination {
  std::string scenario;           ///< the scenario's name
  std::string scenario_file;      ///< path as resolved from the campaign file
  std::string setting;            ///< the setting's name ("paper", "amplitude=2", ...)
  std::string parameter;          ///< the swept parameter's name, empty when not a sweep
  std::string value;              ///< the swept value as written, empty when not a sweep
  std::string yaml;               ///< the scenario after the overrides, as YAML text
  MeasurementParams measurement;  ///< what the guidance sees
  InitialConditionDraws initial;  ///< random initial conditions, drawn per run
  /// `yaml` as parsed and validated when the campaign was read (once, not per run).
  std::shared_ptr<const SharedScenario> resolved;
};

struct Campaign {
  std::string name;
  std::string description;
  std::string file;
  bool quick = false;
  std::vector<CampaignCombination> combinations;
  std::vector<CampaignRun> runs;
};

/// Reads a campaign file; `quick` applies its `quick:` section (few seeds, short flights).
/// Throws ConfigError naming the file, line and key for anything malformed, and for any
/// combination whose scenario does not parse or whose guidance law does not build.
Campaign load_campaign(const std::string& file, bool quick,
                       const scenario::GuidanceRegistry& registry);
Campaign parse_campaign(const YAML::Node& root, const std::string& file, bool quick,
                        const scenario::GuidanceRegistry& registry);

/// The columns of runs.csv, in order.
const std::vector<std::string>& campaign_columns();
/// The position of column `name` in campaign_columns(); throws std::logic_error for a name that
/// is not one (a programming error, not bad input).
std::size_t campaign_column(const std::string& name);

/// What one run produced: its runs.csv line (no newline) and its wall time.
struct CampaignRowResult {
  std::string row;
  double wall_time_s = 0.0;
  bool success = false;
  std::string trajectory_csv;    ///< only when the run records its trajectory
  std::string trajectory_units;  ///< its units sidecar (NAME.units.json)
};

/// A combination's scenario after CampaignOptions::prepare (planning, once per combination), or
/// why preparing it failed (its runs then have status "error" and this reason).
struct PreparedScenario {
  std::shared_ptr<const SharedScenario> scenario;
  std::string error;
};

/// Flies one run through scenario::Flight, on a copy of its combination's scenario (`prepared`, or
/// the combination's own when null) with the run's seed, initial draws and the setting's
/// measurement. Never throws for what happens in flight or for an unexpected error inside the
/// run: the row then has status "error" and the reason.
CampaignRowResult run_campaign_entry(const Campaign& campaign, const CampaignRun& run,
                                     const scenario::GuidanceRegistry& registry,
                                     const PreparedScenario* prepared = nullptr);

/// Where a campaign stands (CampaignOptions::on_progress).
struct CampaignProgress {
  std::size_t done = 0;    ///< finished runs, those kept from before (--resume) included
  std::size_t total = 0;   ///< the campaign's (or shard's) runs
  std::size_t failed = 0;  ///< finished runs whose status is not completed
  double elapsed_s = 0.0;
  double left_s = 0.0;  ///< estimated from the runs flown so far (0 before the first)
  bool final = false;   ///< the last report, once every file is written
};

struct CampaignOptions {
  std::filesystem::path out_dir = "results/campaign";
  unsigned threads = 1;
  bool resume = false;  ///< keep finished runs of DIR whose configuration hash matches
  /// How often on_progress is called while runs finish: every 0.2 s where progress_in_place,
  /// else every 10 s (Auto) or every second (Always); Never: not at all. Once more at the end.
  enum class Progress { Auto, Always, Never } progress = Progress::Auto;
  /// The reports redraw one line in place (a terminal): they may come often.
  bool progress_in_place = false;
  /// Receives the reports, one call at a time, from the threads that fly the runs; none: nothing
  /// is reported. `wayguide campaign` prints "campaign 'NAME': k/n runs, ..." on stderr.
  std::function<void(const CampaignProgress&)> on_progress;
  /// Whether on_progress is called at all (a receiver, and progress not Never).
  bool reports_progress() const { return progress != Progress::Never && on_progress != nullptr; }
  /// How often, while runs finish (see progress).
  std::chrono::milliseconds progress_interval() const {
    return progress_in_place              ? std::chrono::milliseconds(200)
           : progress == Progress::Always ? std::chrono::milliseconds(1000)
                                          : std::chrono::milliseconds(10000);
  }
  bool write_trajectories = true;
  /// Run once per combination before its runs fly (the planners' planning of places).
  std::function<void(scenario::Scenario&)> prepare;
  /// Check the folder first (prepare_campaign_folder): off where the caller did it already.
  bool check_folder = true;
};

/// Before a campaign writes into `dir`: refuses (ConfigError naming the entry) a folder that
/// holds anything a campaign does not write, and, unless `resume`, removes an earlier campaign's
/// results (runs.csv, timing.csv, trajectories/, report/, manifest.json, ...), so that a folder
/// never mixes two campaigns. An absent folder is fine. Entries that hold a folder of `keep`
/// (the shards a merge reads) stay.
void prepare_campaign_folder(const std::filesystem::path& dir, bool resume,
                             const std::vector<std::filesystem::path>& keep = {});

/// The campaign file's text with its `scenarios:` paths made relative to `to_dir` instead of
/// `from_dir` (absolute paths stay): the campaign.yaml saved in a result folder runs from there.
std::string relocated_campaign_yaml(const std::string& text, const std::string& file,
                                    const std::filesystem::path& from_dir,
                                    const std::filesystem::path& to_dir);

/// manifest.json of a campaign folder: the combinations' scenarios as flown, the seeds and laws.
std::string campaign_manifest_json(const Campaign& campaign);

struct CampaignSummary {
  std::size_t total = 0;
  std::size_t reused = 0;  ///< finished runs kept by --resume
  std::size_t ran = 0;
  std::size_t failed = 0;  ///< status other than completed, among all rows
  double wall_time_s = 0.0;
};

/// Runs the campaign and writes DIR/runs.csv (sorted by run index, atomically), DIR/timing.csv,
/// DIR/campaign.yaml (a copy whose scenario paths hold from DIR), DIR/manifest.json and
/// DIR/trajectories/, each CSV with its units sidecar. Each finished run is appended and flushed
/// to DIR/journal.csv, so that an interrupted campaign resumes (`resume`) without redoing it.
CampaignSummary run_campaign(const Campaign& campaign, const scenario::GuidanceRegistry& registry,
                             const CampaignOptions& options);

/// What a campaign would cost (`campaign --dry-run`), measured, not guessed: each law's first run
/// flown for up to `sample_s` of simulated time (its thread's CPU time per simulated second),
/// then every run's planned length (simulation.duration; for a run that ends after its last
/// waypoint, its time_limit, so the total is then an upper bound) at its law's rate.
struct CampaignEstimate {
  struct Law {
    std::string name;
    double cpu_per_simulated_s = 0.0;  ///< s of CPU per s of flight (NaN: the sample failed)
    std::size_t runs = 0;
    std::string error;  ///< why the sample could not fly, when it could not
  };
  std::vector<Law> laws;     ///< in the order they first fly
  double cpu_s = 0.0;        ///< the runs' total, s of CPU (the laws that could be sampled)
  bool upper_bound = false;  ///< some run was counted at its time limit
};
CampaignEstimate estimate_campaign(const Campaign& campaign,
                                   const scenario::GuidanceRegistry& registry,
                                   double sample_s = 2.0);

}  // namespace wayguide::app
