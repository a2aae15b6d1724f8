#include "wayguide/app/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "wayguide/app/interrupt.hpp"
#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/csv.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide::app {

using config::ConfigError;
using config::csv_field;
using config::csv_number;
using config::csv_quoted;
using config::ensure_writable_directory;
using config::format_number;
using config::is_digits;
using config::load_yaml_file;
using config::parse_yaml_text;
using config::remove_stale_temporaries;
using config::split_csv_line;
using config::write_file_atomically;
using config::WriteGuard;
using config::YamlMap;
using scenario::build_disturbance;
using scenario::GuidanceRegistry;
using scenario::parse_scenario;
using scenario::Scenario;

namespace {

std::string sanitize(const std::string& text) {
  std::string out;
  for (char c : text)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return out;
}

// ---- the trajectory of one run, compact ---------------------------------------------------

class TrajectoryRecorder final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    if (first_) {
      first_ = false;
      if (r.signal_info)
        signals_ = SignalColumns(*r.signal_info, timeseries_signal_columns(), fixed_columns());
    }
    out_ += format_number(r.t);
    const auto put = [this](double v) { out_ += ',' + csv_number(v); };
    for (int i = 0; i < 3; ++i) put(r.state.r_g[i]);
    put(angles123_from_dcm(r.state.D_bg).z());
    for (int i = 0; i < 4; ++i) put(r.reference.eta[i]);
    for (int i = 0; i < 3; ++i) put(r.command.position_g[i]);
    put(r.command.heading);
    // κ and the super-twisting's α: different gains in different units, each in its columns.
    for (std::size_t j = kFirstGainColumn; j < timeseries_signal_columns().size(); ++j)
      put(signals_.known(r.signals, j));
    for (std::size_t j = 0; j < signals_.extra_names().size(); ++j)
      put(signals_.extra(r.signals, j));
    out_ += '\n';
  }
  std::vector<std::string> columns() const {
    std::vector<std::string> c = fixed_columns();
    c.insert(c.end(), timeseries_signal_columns().begin() + kFirstGainColumn,
             timeseries_signal_columns().end());
    c.insert(c.end(), signals_.extra_names().begin(), signals_.extra_names().end());
    return c;
  }
  std::string csv() const { return csv_header(columns()) + out_; }
  std::string units_json() const { return signals_.units_json(columns()); }

 private:
  static const std::vector<std::string>& fixed_columns() {
    static const std::vector<std::string> c = {
        "t",     "r_x",     "r_y",       "r_z",       "alpha3",    "eta_x",      "eta_y",
        "eta_z", "eta_psi", "command_x", "command_y", "command_z", "command_psi"};
    return c;
  }
  // Of timeseries_signal_columns(), this compact file keeps the adaptive gains (κ, α, from
  // kFirstGainColumn) and leaves out the sliding variables; the law's own signals follow them.

  std::string out_;
  bool first_ = true;
  SignalColumns signals_;
};

std::string trajectory_name(const CampaignCombination& c, const CampaignRun& r) {
  return sanitize(c.scenario) + "__" + sanitize(c.setting) + "__" + sanitize(r.method) + "__seed" +
         std::to_string(r.seed) + ".csv";
}

}  // namespace

const std::vector<std::string>& campaign_columns() {
  static const std::vector<std::string> columns = {"run",
                                                   "scenario",
                                                   "setting",
                                                   "parameter",
                                                   "value",
                                                   "guidance",
                                                   "seed",
                                                   "status",
                                                   "waypoints_reached",
                                                   "waypoints_total",
                                                   "completion_time_s",
                                                   "rms_tracking_error_m",
                                                   "rms_tracking_error_after_first_waypoint_m",
                                                   "max_tracking_error_m",
                                                   "max_tracking_error_first_5s_m",
                                                   "rms_heading_error_rad",
                                                   "command_total_variation_x",
                                                   "command_total_variation_y",
                                                   "command_total_variation_z",
                                                   "command_total_variation_psi",
                                                   "max_tilt_rad",
                                                   "rotor_saturation_steps",
                                                   "min_clearance_m",
                                                   "flight_time_s",
                                                   "kappa_final_1",
                                                   "kappa_final_2",
                                                   "kappa_final_3",
                                                   "alpha_final_1",
                                                   "alpha_final_2",
                                                   "alpha_final_3",
                                                   "adaptive_gain",
                                                   "adaptive_gains_at_cap",
                                                   "adaptive_gain_time_at_cap_s",
                                                   "initial_speed_m_s",
                                                   "initial_offset_m",
                                                   "reason",
                                                   "config_hash"};
  return columns;
}

std::size_t campaign_column(const std::string& name) {
  const auto& columns = campaign_columns();
  const auto at = std::find(columns.begin(), columns.end(), name);
  if (at == columns.end()) throw std::logic_error("runs.csv has no column '" + name + "'");
  return static_cast<std::size_t>(at - columns.begin());
}

CampaignRowResult run_campaign_entry(const Campaign& campaign, const CampaignRun& run,
                                     const GuidanceRegistry& registry,
                                     const PreparedScenario* prepared) {
  const CampaignCombination& combo = campaign.combinations.at(run.combination);
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  std::string status;
  TrajectoryRecorder trajectory;
  double initial_speed = std::nan("");
  double initial_offset = std::nan("");
  try {
    const SharedScenario* shared = prepared ? prepared->scenario.get() : combo.resolved.get();
    // A combination made without load_campaign (no parsed scenario) is parsed here.
    Scenario sc = shared ? shared->copy() : parse_scenario(combo.yaml, combo.scenario_file);
    sc.sim.seed = run.seed;
    combo.initial.apply(run.seed, sc.sim);
    initial_speed = sc.sim.initial_velocity.norm();
    initial_offset = sc.sim.initial_position_offset.norm();
    if (prepared && !prepared->error.empty()) throw std::runtime_error(prepared->error);
    // A setting's own measurement replaces the scenario's; without one the scenario's holds.
    if (!combo.measurement.ideal()) sc.measurement = combo.measurement;
    Flight flight(sc, run.method, registry);
    result = flight.fly(run.record_trajectory ? &trajectory : nullptr);
    status = to_string(result.status);
  } catch (const std::exception& e) {
    result = RunResult{};
    result.reason = e.what();
    status = "error";
  }
  const RunMetrics& m = result.metrics;

  CampaignRowResult out;
  out.success = status == "completed";
  out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string& row = out.row;
  row = std::to_string(run.index);
  const auto text = [&row](const std::string& s) { row += ',' + csv_field(s); };
  const auto num = [&row](double v) { row += ',' + csv_number(v); };
  text(combo.scenario);
  text(combo.setting);
  text(combo.parameter);
  text(combo.value);
  text(run.method);
  row += ',' + std::to_string(run.seed);
  text(status);
  row += ',' + std::to_string(m.waypoints_reached) + ',' + std::to_string(m.waypoints_total);
  const bool all_reached = m.waypoints_total > 0 && m.waypoints_reached == m.waypoints_total &&
                           !m.waypoint_reach_time_s.empty();
  num(all_reached ? m.waypoint_reach_time_s.back() : std::nan(""));
  num(m.rms_tracking_error_m);
  num(m.rms_tracking_error_after_first_waypoint_m);
  num(m.max_tracking_error_m);
  num(m.max_tracking_error_first_5s_m);
  num(m.rms_heading_error_rad);
  for (double tv : m.command_total_variation) num(tv);
  num(m.max_tilt_rad);
  row += ',' + std::to_string(m.rotor_saturation_steps);
  num(m.min_clearance_m);
  num(m.flight_time_s);
  // κ and the super-twisting's α are different gains in different units: each has its columns.
  for (const bool alpha : {false, true}) {
    const bool mine = (m.adaptive_gain == "alpha") == alpha;
    for (std::size_t i = 0; i < 3; ++i)
      num(mine && i < m.adaptive_gain_final.size() ? m.adaptive_gain_final[i] : std::nan(""));
  }
  text(m.adaptive_gain);
  row += ',' + (m.adaptive_gain.empty() ? std::string() : std::to_string(m.adaptive_gains_at_cap));
  num(m.adaptive_gain.empty() ? std::nan("") : m.adaptive_gain_time_at_cap_s);
  num(initial_speed);
  num(initial_offset);
  row += ',' + csv_quoted(result.reason);
  row += ',' + run.hash;
  if (run.record_trajectory && status != "error") {
    out.trajectory_csv = trajectory.csv();
    out.trajectory_units = trajectory.units_json();
  }
  return out;
}

namespace {

// What a campaign folder may hold: its own files, and the folders of its report and workers.
bool is_campaign_file(const std::string& name) {
  for (const char* own :
       {"runs.csv", "runs.units.json", "timing.csv", "timing.units.json", "campaign.yaml",
        "manifest.json", "journal.csv", "shard.json", "report.html", "log.txt", "stdout.txt"})
    if (name == own) return true;
  return false;
}

bool is_trajectory_file(const std::string& name) {
  const auto ends = [&name](const std::string& tail) {
    return name.size() > tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends(".csv") || ends(".units.json");
}

}  // namespace

void prepare_campaign_folder(const std::filesystem::path& dir, bool resume,
                             const std::vector<std::filesystem::path>& keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> owned;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path name = entry.path().filename();
    if (is_leftover_of_a_writer(name)) continue;
    const std::string s = name.string();
    // A folder that holds what is kept (the shards a merge reads, as the SLURM and GNU parallel
    // recipes keep them in DIR/shards) is the user's, neither foreign nor cleared.
    if (entry.is_directory()) {
      const fs::path inside = fs::weakly_canonical(entry.path(), ec);
      const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
        const fs::path whole = fs::weakly_canonical(k, ec);
        const auto mismatch =
            std::mismatch(inside.begin(), inside.end(), whole.begin(), whole.end());
        return mismatch.first == inside.end();
      });
      if (holds_kept) continue;
    }
    if (entry.is_directory() && (s == "report" || s == ".workers")) {
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_directory() && s == "trajectories") {
      for (const fs::directory_entry& inner : fs::directory_iterator(entry.path())) {
        const std::string f = inner.path().filename().string();
        if (!(inner.is_regular_file() && is_trajectory_file(f)) &&
            !is_leftover_of_a_writer(inner.path().filename()))
          throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" +
                            (name / f).string() +
                            "', which a campaign does not write: choose another folder (-o)");
      }
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_regular_file() && is_campaign_file(s)) {
      owned.push_back(entry.path());
      continue;
    }
    throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" + s +
                      "', which is not a campaign's result: choose another folder (-o)");
  }
  if (resume) return;
  // An earlier campaign's results go before any of this one's are written.
  std::size_t removed = 0;
  for (const fs::path& p : owned) {
    const fs::path whole = fs::weakly_canonical(p, ec);
    const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
      const fs::path rel = fs::weakly_canonical(k, ec).lexically_relative(whole);
      return !rel.empty() && *rel.begin() != "..";
    });
    if (holds_kept) continue;
    removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
    if (ec)
      throw std::runtime_error("campaign: cannot remove '" + p.string() +
                               "' of an earlier campaign: " + ec.message());
  }
  if (removed > 0)
    config::note("campaign: removed an earlier campaign's results from " + dir.string());
}

std::string relocated_campaign_yaml(const std::string& text, const std::string& file,
                                    const std::filesystem::path& from_dir,
                                    const std::filesystem::path& to_dir) {
  namespace fs = std::filesystem;
  if (text.empty()) return text;  // a campaign given as a tree (Python), not read from a file
  YAML::Node root = parse_yaml_text(text, file);
  if (!root.IsMap() || !root["scenarios"] || !root["scenarios"].IsSequence()) return text;
  std::error_code ec;
  const fs::path to = fs::weakly_canonical(fs::absolute(to_dir), ec);
  for (std::size_t i = 0; i < root["scenarios"].size(); ++i) {
    YAML::Node entry = root["scenarios"][i];
    if (!entry.IsScalar()) continue;
    const fs::path p = entry.Scalar();
    if (p.is_absolute()) continue;
    const fs::path target = fs::weakly_canonical(fs::absolute(from_dir / p), ec);
    const fs::path rel = target.lexically_relative(to);
    entry = (rel.empty() ? target : rel).generic_string();
  }
  return "# The campaign as flown; its scenario paths are relative to this folder.\n" +
         YAML::Dump(root) + "\n";
}

std::string campaign_manifest_json(const Campaign& campaign) {
  Manifest m;
  m.command = "campaign";
  for (const CampaignCombination& c : campaign.combinations)
    m.scenarios.push_back({c.scenario, c.scenario_file, c.setting, c.yaml});
  std::set<std::uint64_t> seeds;
  std::vector<std::string> laws;
  for (const CampaignRun& r : campaign.runs) {
    seeds.insert(r.seed);
    if (std::find(laws.begin(), laws.end(), r.method) == laws.end()) laws.push_back(r.method);
  }
  m.seeds.assign(seeds.begin(), seeds.end());
  m.guidance = laws;
  m.extra["campaign"] = campaign.name;
  m.extra["campaign_file"] = campaign.file;
  m.extra["quick"] = campaign.quick;
  m.extra["runs"] = campaign.runs.size();
  return manifest_json(m);
}

CampaignSummary run_campaign(const Campaign& campaign, const GuidanceRegistry& registry,
                             const CampaignOptions& options) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir;
  if (options.check_folder) prepare_campaign_folder(dir, options.resume);
  ensure_writable_directory(dir);
  const bool any_trajectory = options.write_trajectories &&
                              std::any_of(campaign.runs.begin(), campaign.runs.end(),
                                          [](const CampaignRun& r) { return r.record_trajectory; });
  if (any_trajectory) ensure_writable_directory(dir / "trajectories");
  // Temporaries of a campaign that was killed while it wrote (NAME.tmp.PID) are not results.
  std::size_t stale = remove_stale_temporaries(dir);
  if (fs::is_directory(dir / "trajectories"))
    stale += remove_stale_temporaries(dir / "trajectories");
  if (stale > 0)
    config::note("campaign: removed " + std::to_string(stale) + " unfinished temporar" +
                 (stale == 1 ? "y" : "ies") + " of a campaign that was killed");

  const std::size_t n = campaign.runs.size();
  std::vector<std::optional<std::string>> rows(n);
  std::vector<double> wall(n, std::nan(""));
  std::vector<char> success(n, 0);
  const std::size_t columns = campaign_columns().size();
  // A shard's campaign holds some of the runs: rows are found by run index, kept by position.
  std::map<std::size_t, std::size_t> position;
  for (std::size_t i = 0; i < n; ++i) position[campaign.runs[i].index] = i;

  // What a previous attempt finished: runs.csv (+ timing.csv) and the journal of the last one.
  std::size_t reused = 0;
  if (options.resume) {
    std::map<std::size_t, double> timing;
    if (std::ifstream t(dir / "timing.csv"); t) {
      std::string line;
      std::getline(t, line);
      while (std::getline(t, line)) {
        const auto f = split_csv_line(line);
        if (f.size() == 2 && is_digits(f[0]))
          timing[std::stoul(f[0])] = std::strtod(f[1].c_str(), nullptr);
      }
    }
    // Fields are found by their column's name. A file whose header is not this version's
    // columns is not read at all: its rows could not be copied into runs.csv as they are.
    const std::vector<std::string>& names = campaign_columns();
    const std::size_t run_column = campaign_column("run");
    const std::size_t status_column = campaign_column("status");
    const std::size_t hash_column = campaign_column("config_hash");
    const auto take = [&](const std::vector<std::string>& f, const std::string& row, double w) {
      if (f.size() != columns || !is_digits(f[run_column])) return;
      const auto at = position.find(std::stoul(f[run_column]));
      if (at == position.end()) return;  // not a run of this campaign (or shard)
      const std::size_t i = at->second;
      if (f[hash_column] != campaign.runs[i].hash) return;  // another configuration: redo
      if (!rows[i]) ++reused;
      rows[i] = row;
      wall[i] = w;
      success[i] = f[status_column] == "completed";
    };
    for (const char* name : {"runs.csv", "journal.csv"}) {
      const bool is_journal = std::string(name) == "journal.csv";
      std::ifstream in(dir / name);
      std::string line;
      if (!std::getline(in, line)) continue;
      std::vector<std::string> header = split_csv_line(line);
      // The journal's last field is the wall time.
      if (is_journal && !header.empty() && header.back() == "wall_time_s") header.pop_back();
      if (header != names) continue;
      while (std::getline(in, line)) {
        std::vector<std::string> f = split_csv_line(line);
        if (is_journal) {
          // A torn last line has the wrong count.
          if (f.size() != columns + 1) continue;
          const double w = std::strtod(f.back().c_str(), nullptr);
          const std::string row = line.substr(0, line.rfind(','));
          f.pop_back();
          take(f, row, w);
        } else {
          const std::size_t i = f.size() == columns && is_digits(f[run_column])
                                    ? std::stoul(f[run_column])
                                    : SIZE_MAX;
          take(f, line, timing.count(i) ? timing[i] : std::nan(""));
        }
      }
    }
  }

  std::string header;
  for (std::size_t i = 0; i < columns; ++i) header += (i ? "," : "") + campaign_columns()[i];

  // The journal restarts with what was kept, then grows one flushed line per finished run.
  {
    std::string journal = header + ",wall_time_s\n";
    for (std::size_t i = 0; i < n; ++i)
      if (rows[i]) journal += *rows[i] + "," + csv_number(wall[i]) + "\n";
    write_file_atomically(dir / "journal.csv", journal);
  }
  std::FILE* journal = std::fopen((dir / "journal.csv").c_str(), "a");
  if (!journal)
    throw std::runtime_error("cannot append to '" + (dir / "journal.csv").string() + "'");
  // On SIGINT or SIGTERM every finished run is in the journal (whole lines: they are written
  // under the write gate), and --resume goes on from there.
  std::atomic<std::size_t> journaled{reused};
  const InterruptCleanup on_interrupt([&] {
    std::error_code ec;
    if (!fs::exists(dir / "journal.csv", ec))
      return "the campaign's results in '" + dir.string() + "' are complete";
    return std::to_string(journaled.load()) + " of " + std::to_string(n) + " runs are kept in '" +
           (dir / "journal.csv").string() +
           "'; run the same command with --resume to fly the others";
  });

  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < n; ++i)
    if (!rows[i]) pending.push_back(i);

  // Each combination that still has runs to fly is prepared (planned) once, here, before any
  // run: its runs then fly copies of one prepared scenario, on any number of threads.
  std::vector<PreparedScenario> prepared(campaign.combinations.size());
  if (options.prepare) {
    std::vector<char> needed(campaign.combinations.size(), 0);
    for (const std::size_t i : pending) needed[campaign.runs[i].combination] = 1;
    for (std::size_t c = 0; c < prepared.size(); ++c) {
      if (!needed[c]) continue;
      const CampaignCombination& combo = campaign.combinations[c];
      try {
        Scenario sc = combo.resolved ? combo.resolved->copy()
                                     : parse_scenario(combo.yaml, combo.scenario_file);
        options.prepare(sc);
        prepared[c].scenario = std::make_shared<const SharedScenario>(std::move(sc));
      } catch (const std::exception& e) {
        prepared[c].error = e.what();
      }
    }
  }

  // Redrawn in place (a terminal): often; plain lines (a log, `| tee`): every 10 s (auto) or
  // every second (always).
  const bool show = options.progress != CampaignOptions::Progress::Never && options.on_progress;
  const auto interval = options.progress_in_place ? std::chrono::milliseconds(200)
                        : options.progress == CampaignOptions::Progress::Always
                            ? std::chrono::milliseconds(1000)
                            : std::chrono::milliseconds(10000);
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::size_t failed_now = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (rows[i] && !success[i]) ++failed_now;
  std::exception_ptr fatal;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(20);

  const auto report_progress = [&](bool final_report) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left =
        done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(pending.size() - done)
                 : 0.0;
    options.on_progress({reused + done, n, failed_now, elapsed, left, final_report});
  };

  const auto work = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      const std::size_t i = pending[k];
      const CampaignRun& run = campaign.runs[i];
      CampaignRowResult r = run_campaign_entry(
          campaign, run, registry, options.prepare ? &prepared[run.combination] : nullptr);
      std::string trajectory_error;
      if (!r.trajectory_csv.empty() && options.write_trajectories) {
        try {
          const fs::path file =
              dir / "trajectories" / trajectory_name(campaign.combinations[run.combination], run);
          write_file_atomically(file, r.trajectory_csv);
          write_file_atomically(units_path(file), r.trajectory_units);
        } catch (const std::exception& e) {
          trajectory_error = e.what();
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!trajectory_error.empty() && !fatal)
        fatal = std::make_exception_ptr(std::runtime_error(trajectory_error));
      rows[i] = r.row;
      wall[i] = r.wall_time_s;
      success[i] = r.success;
      ++done;
      if (!r.success) ++failed_now;
      const std::string line = r.row + "," + csv_number(r.wall_time_s) + "\n";
      {
        const WriteGuard whole_line;
        std::fputs(line.c_str(), journal);
        std::fflush(journal);
        ++journaled;
      }
      if (show && std::chrono::steady_clock::now() - last_print > interval) {
        last_print = std::chrono::steady_clock::now();
        report_progress(false);
      }
    }
  };

  // Nothing may leave a worker: an exception stops the campaign (the journal keeps what ran).
  const auto worker = [&] {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!fatal) fatal = std::current_exception();
      next = pending.size();
    }
  };

  unsigned threads =
      options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = static_cast<unsigned>(
      std::min<std::size_t>(threads, std::max<std::size_t>(pending.size(), 1)));
  // The calling thread is one of the workers. Where the system cannot start as many threads as
  // asked (a process or memory limit), the campaign goes on with those it could start: the rows
  // do not depend on the number of threads.
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      config::warning("campaign: could start only " + std::to_string(pool.size() + 1) + " of " +
                      std::to_string(threads) + " threads (" + e.what() + "); going on with " +
                      std::to_string(pool.size() + 1));
      break;
    }
  }
  worker();
  for (auto& t : pool) t.join();
  std::fclose(journal);
  if (fatal) std::rethrow_exception(fatal);

  std::string runs_csv = header + "\n";
  std::string timing_csv = "run,wall_time_s\n";
  CampaignSummary summary;
  summary.total = n;
  summary.reused = reused;
  summary.ran = done;
  for (std::size_t i = 0; i < n; ++i) {
    runs_csv += *rows[i] + "\n";
    timing_csv += std::to_string(campaign.runs[i].index) + "," + csv_number(wall[i]) + "\n";
    if (!success[i]) ++summary.failed;
  }
  {
    // The final phase as one: an interrupt waits for it, so the journal goes only when runs.csv,
    // timing.csv and campaign.yaml are all new.
    std::ifstream in(campaign.file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string saved = relocated_campaign_yaml(text.str(), campaign.file,
                                                      fs::path(campaign.file).parent_path(), dir);
    const std::string manifest = campaign_manifest_json(campaign);
    const WriteGuard final_phase;
    write_file_atomically(dir / "runs.csv", runs_csv);
    write_file_atomically(dir / "runs.units.json", units_json(campaign_columns()));
    write_file_atomically(dir / "timing.csv", timing_csv);
    write_file_atomically(dir / "timing.units.json", units_json({"run", "wall_time_s"}));
    write_file_atomically(dir / "campaign.yaml", saved);
    write_file_atomically(dir / "manifest.json", manifest);
    fs::remove(dir / "journal.csv");
  }
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (show) report_progress(true);
  return summary;
}

}  // namespace wayguide::app
