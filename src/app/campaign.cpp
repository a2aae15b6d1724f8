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

#include "wayguide/app/folder_lock.hpp"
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

using config::csv_number;
using config::ensure_writable_directory;
using config::is_digits;
using config::remove_stale_temporaries;
using config::split_csv_line;
using config::write_file_atomically;
using config::WriteGuard;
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

std::string trajectory_name(const CampaignCombination& c, const CampaignRun& r) {
  return sanitize(c.scenario) + "__" + sanitize(c.setting) + "__" + sanitize(r.method) + "__seed" +
         std::to_string(r.seed) + ".csv";
}

}  // namespace

CampaignSummary run_campaign(const Campaign& campaign, const GuidanceRegistry& registry,
                             const CampaignOptions& options) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir;
  const FolderLock folder_lock(dir, "wayguide campaign");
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
  const bool show = options.reports_progress();
  const auto interval = options.progress_interval();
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
