#include "wayguide/app/campaign_shards.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "wayguide/app/folder_lock.hpp"
#include "wayguide/app/manifest.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/csv.hpp"
#include "wayguide/config/hash.hpp"
#include "worker_progress.hpp"

namespace wayguide::app {

using config::fnv1a_hex;

using config::ensure_writable_directory;
using config::SpawnOptions;
using config::write_file_atomically;
using scenario::GuidanceRegistry;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifest = "shard.json";
constexpr const char* kFormat = "wayguide-campaign-shard-1";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// Until every worker has exited (at once without a receiver: the caller then only joins the
// waiters): the campaign's progress, read from the workers' journals, as
// run_campaign reports its own (the same intervals), not reported when nothing has changed.
// `progress` was polled before the workers started: what it counted then is kept from an
// earlier attempt (--resume) and is left out of the time estimate.
void report_worker_progress(WorkerProgress& progress, const std::atomic<bool>* exited,
                            std::size_t n, std::size_t total, const CampaignOptions& options,
                            std::chrono::steady_clock::time_point start) {
  const auto all_exited = [&] {
    return std::all_of(exited, exited + n, [](const std::atomic<bool>& e) { return e.load(); });
  };
  if (!options.reports_progress()) return;
  const auto interval = options.progress_interval();
  const std::size_t kept = progress.done();
  bool first = true;
  std::size_t last_done = kept;
  auto next_report = std::chrono::steady_clock::now() + interval;
  while (!all_exited()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() < next_report) continue;
    next_report += interval;
    std::vector<bool> ended(n);
    for (std::size_t k = 0; k < n; ++k) ended[k] = exited[k].load();
    progress.poll(ended);
    const std::size_t done = progress.done();
    if (!first && done == last_done) continue;
    first = false;
    last_done = done;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t flown = done - std::min(done, kept);
    const double left = flown > 0 ? elapsed / static_cast<double>(flown) *
                                        static_cast<double>(total - std::min(total, done))
                                  : 0.0;
    options.on_progress({std::min(done, total), total, progress.failed(), elapsed, left, false});
  }
}

std::string run_label(const Campaign& c, const CampaignRun& r) {
  const CampaignCombination& combo = c.combinations.at(r.combination);
  return fmt::format("{} / {} / {} / seed {}", combo.scenario, combo.setting, r.method, r.seed);
}

// A count in a manifest: a whole number no larger than a campaign can have (a float, a negative
// number or 1e300 would reach a conversion past its range, or a loop over the count).
std::size_t manifest_count(const json& object, const char* key) {
  const json& v = object.at(key);
  constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 40;
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > kMaxCount) {
    throw std::runtime_error(
        std::string("'") + key + "' must be a whole number from 0 to 2^40, got " +
        (v.is_primitive() ? v.dump().substr(0, 40) : std::string("a list or object")));
  }
  return static_cast<std::size_t>(v.get<std::uint64_t>());
}

std::string shard_text(std::size_t k, std::size_t n) { return fmt::format("{}/{}", k, n); }

json manifest(const Campaign& campaign, const ShardSpec& shard) {
  json runs = json::array();
  for (const CampaignRun& r : campaign.runs)
    if (in_shard(r.index, shard))
      runs.push_back({{"run", r.index}, {"label", run_label(campaign, r)}, {"hash", r.hash}});
  return json{{"format", kFormat},
              {"campaign", campaign.name},
              {"quick", campaign.quick},
              {"campaign_hash", campaign_hash(campaign)},
              {"shard", shard.index},
              {"shards", shard.count},
              {"runs_total", campaign.runs.size()},
              {"finished", false},
              {"runs", runs}};
}

// A shard folder as merge reads it.
struct ShardFolder {
  fs::path dir;
  json manifest;
  ShardSpec spec;
  std::string hash;
  std::size_t total = 0;
};

ShardFolder read_shard_folder(const fs::path& dir) {
  ShardFolder s;
  s.dir = dir;
  const fs::path file = dir / kManifest;
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such folder");
  if (!fs::exists(file))
    throw std::runtime_error(dir.string() + ": no " + kManifest +
                             ": not a shard's folder (a campaign flown as shard K of N writes "
                             "one)");
  try {
    s.manifest = json::parse(read_text(file));
    if (s.manifest.at("format").get<std::string>() != kFormat)
      throw std::runtime_error("unknown format '" + s.manifest.at("format").get<std::string>() +
                               "'");
    s.spec.index = manifest_count(s.manifest, "shard");
    s.spec.count = manifest_count(s.manifest, "shards");
    s.hash = s.manifest.at("campaign_hash").get<std::string>();
    s.total = manifest_count(s.manifest, "runs_total");
    if (s.spec.count == 0 || s.spec.index == 0 || s.spec.index > s.spec.count)
      throw std::runtime_error("shard " + shard_text(s.spec.index, s.spec.count));
    (void)s.manifest.at("runs").size();
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not a valid shard manifest: " + e.what());
  }
  return s;
}

std::string list_some(const std::vector<std::string>& items, std::size_t max_items = 10) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < max_items; ++i) out += (i ? "; " : "") + items[i];
  if (items.size() > max_items) out += fmt::format("; and {} more", items.size() - max_items);
  return out;
}

std::string log_tail(const fs::path& file, std::size_t max_lines = 10) {
  const std::vector<std::string> lines = lines_of(read_text(file));
  std::string out;
  for (std::size_t i = lines.size() > max_lines ? lines.size() - max_lines : 0; i < lines.size();
       ++i)
    out += "\n  " + lines[i];
  return out;
}

}  // namespace

ShardSpec parse_shard(const std::string& text) {
  const auto bad = [&text] {
    return std::invalid_argument("shard '" + text +
                                 "': expected K/N with whole numbers 1 <= K <= N, e.g. 2/8");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  const std::string k = text.substr(0, slash);
  const std::string n = text.substr(slash + 1);
  const auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!whole(k) || !whole(n)) throw bad();
  ShardSpec spec{std::stoul(k), std::stoul(n)};
  if (spec.index < 1 || spec.index > spec.count) throw bad();
  return spec;
}

std::string campaign_hash(const Campaign& campaign) {
  std::string text = campaign.name + "\n" + (campaign.quick ? "quick" : "full") + "\n";
  for (const CampaignRun& r : campaign.runs) text += std::to_string(r.index) + ":" + r.hash + "\n";
  return fnv1a_hex(text);
}

Campaign campaign_shard(const Campaign& campaign, const ShardSpec& shard) {
  Campaign out = campaign;
  out.runs.clear();
  for (const CampaignRun& r : campaign.runs)
    if (in_shard(r.index, shard)) out.runs.push_back(r);
  return out;
}

CampaignSummary run_campaign_shard(const Campaign& campaign, const ShardSpec& shard,
                                   const GuidanceRegistry& registry,
                                   const CampaignOptions& options) {
  const FolderLock folder_lock(options.out_dir, "wayguide campaign --shard");
  prepare_campaign_folder(options.out_dir, options.resume);
  ensure_writable_directory(options.out_dir);
  json m = manifest(campaign, shard);
  write_file_atomically(options.out_dir / kManifest, m.dump(1) + "\n");
  CampaignOptions in_folder = options;
  in_folder.check_folder = false;
  const CampaignSummary s = run_campaign(campaign_shard(campaign, shard), registry, in_folder);
  m["finished"] = true;
  m["flown"] = s.ran;
  m["kept"] = s.reused;
  write_file_atomically(options.out_dir / kManifest, m.dump(1) + "\n");
  return s;
}

namespace {

// The shards by their index, after checking that they are shards of one campaign, split one
// way, none given twice.
std::map<std::size_t, const ShardFolder*> shards_by_index(const std::vector<ShardFolder>& shards) {
  const ShardFolder& first = shards.front();
  std::map<std::size_t, const ShardFolder*> by_index;
  for (const ShardFolder& s : shards) {
    if (s.hash != first.hash)
      throw std::runtime_error(fmt::format(
          "merge: {} is a shard of another campaign ('{}', hash {}) than {} ('{}', hash {}): a "
          "changed campaign file, scenario, build's laws or quick mode",
          s.dir.string(), s.manifest.value("campaign", ""), s.hash, first.dir.string(),
          first.manifest.value("campaign", ""), first.hash));
    if (s.spec.count != first.spec.count)
      throw std::runtime_error(
          fmt::format("merge: {} is shard {} but {} is shard {}: one "
                      "campaign split two ways",
                      s.dir.string(), shard_text(s.spec.index, s.spec.count), first.dir.string(),
                      shard_text(first.spec.index, first.spec.count)));
    if (const auto it = by_index.find(s.spec.index); it != by_index.end())
      throw std::runtime_error(fmt::format("merge: shard {} is given twice: {} and {}",
                                           shard_text(s.spec.index, s.spec.count),
                                           it->second->dir.string(), s.dir.string()));
    by_index[s.spec.index] = &s;
  }
  return by_index;
}

// The merged folder's files, once every run is there: runs.csv and timing.csv (given), the
// campaign file and the manifest of the first shard that has them (the manifest's run count,
// laws and seeds made the whole campaign's: a shard's list only its own), and every trajectory.
struct MergedCampaign {
  std::string runs_csv;
  std::string timing_csv;
  std::size_t runs = 0;
  std::vector<std::string> laws;  ///< in the order they first fly
  std::set<std::uint64_t> seeds;
};

void write_merged_folder(const std::vector<ShardFolder>& shards, const MergedCampaign& merged,
                         const fs::path& out) {
  const FolderLock folder_lock(out, "wayguide campaign merge");
  {
    std::vector<fs::path> inputs;
    inputs.reserve(shards.size());
    for (const ShardFolder& s : shards) inputs.push_back(s.dir);
    prepare_campaign_folder(out, false, inputs);
  }
  ensure_writable_directory(out);
  write_file_atomically(out / "runs.csv", merged.runs_csv);
  write_file_atomically(out / "runs.units.json", units_json(campaign_columns()));
  write_file_atomically(out / "timing.csv", merged.timing_csv);
  write_file_atomically(out / "timing.units.json", units_json({"run", "wall_time_s"}));
  for (const ShardFolder& s : shards) {
    // Its scenario paths were relative to the shard's folder: now to the merged one.
    if (fs::exists(s.dir / "campaign.yaml") && !fs::exists(out / "campaign.yaml"))
      write_file_atomically(
          out / "campaign.yaml",
          relocated_campaign_yaml(read_text(s.dir / "campaign.yaml"),
                                  (s.dir / "campaign.yaml").string(), s.dir, out));
    if (fs::exists(s.dir / "manifest.json") && !fs::exists(out / "manifest.json")) {
      nlohmann::ordered_json manifest =
          nlohmann::ordered_json::parse(read_text(s.dir / "manifest.json"));
      manifest["command"] = "campaign merge";
      manifest["command_line"] = process_command_line();
      manifest["seeds"] = merged.seeds;
      manifest["guidance"] = merged.laws;
      manifest["runs"] = merged.runs;
      std::vector<std::string> folders;
      folders.reserve(shards.size());
      for (const ShardFolder& f : shards) folders.push_back(f.dir.string());
      manifest["shards"] = folders;
      write_file_atomically(out / "manifest.json", manifest.dump(2) + "\n");
    }
    if (fs::is_directory(s.dir / "trajectories")) {
      ensure_writable_directory(out / "trajectories");
      for (const fs::directory_entry& e : fs::directory_iterator(s.dir / "trajectories"))
        if (e.is_regular_file())
          write_file_atomically(out / "trajectories" / e.path().filename(), read_text(e.path()));
    }
  }
}

}  // namespace

MergeSummary merge_campaign_shards(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw std::runtime_error("merge: no shard folders given");
  std::vector<ShardFolder> shards;
  shards.reserve(dirs.size());
  for (const fs::path& d : dirs) shards.push_back(read_shard_folder(d));
  const ShardFolder& first = shards.front();
  const std::map<std::size_t, const ShardFolder*> by_index = shards_by_index(shards);

  const std::size_t total = first.total;
  const std::size_t count = first.spec.count;
  std::vector<std::optional<std::string>> rows(total);
  std::vector<std::string> wall(total);
  std::vector<std::string> missing;
  std::vector<std::string> absent_shards;
  std::string header;
  MergeSummary summary;
  summary.total = total;
  summary.shards = shards.size();

  for (std::size_t k = 1; k <= count; ++k) {
    const auto it = by_index.find(k);
    if (it == by_index.end()) {
      std::size_t runs = 0;
      for (std::size_t i = k - 1; i < total; i += count) ++runs;
      absent_shards.push_back(fmt::format("{} ({} runs)", shard_text(k, count), runs));
      continue;
    }
    const ShardFolder& s = *it->second;
    std::map<std::size_t, std::pair<std::string, std::string>> planned;  // run → label, hash
    for (const json& r : s.manifest.at("runs"))
      planned[manifest_count(r, "run")] = {r.at("label").get<std::string>(),
                                           r.at("hash").get<std::string>()};
    summary.ran += s.manifest.contains("flown") ? manifest_count(s.manifest, "flown") : 0;
    summary.reused += s.manifest.contains("kept") ? manifest_count(s.manifest, "kept") : 0;

    const fs::path csv = s.dir / "runs.csv";
    const std::vector<std::string> lines =
        fs::exists(csv) ? lines_of(read_text(csv)) : std::vector<std::string>{};
    if (!lines.empty()) {
      if (header.empty()) header = lines.front();
      else if (lines.front() != header)
        throw std::runtime_error(csv.string() + ": other columns than " + first.dir.string());
    }
    for (std::size_t l = 1; l < lines.size(); ++l) {
      const std::string& line = lines[l];
      const std::size_t comma = line.find(',');
      const std::string idx = line.substr(0, comma);
      if (comma == std::string::npos || idx.empty() ||
          idx.find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error(fmt::format("{}:{}: not a campaign row", csv.string(), l + 1));
      const std::size_t i = std::stoul(idx);
      const auto p = planned.find(i);
      const std::string hash = line.substr(line.rfind(',') + 1);
      if (i >= total || p == planned.end() || !in_shard(i, s.spec))
        throw std::runtime_error(fmt::format("{}:{}: run {} is not a run of shard {}", csv.string(),
                                             l + 1, i, shard_text(s.spec.index, count)));
      if (hash != p->second.second)
        throw std::runtime_error(fmt::format(
            "{}:{}: run {} ({}) was flown with another configuration (hash {}, planned {})",
            csv.string(), l + 1, i, p->second.first, hash, p->second.second));
      rows[i] = line;
    }
    for (const auto& [i, what] : planned)
      if (i >= total || !rows[i])
        missing.push_back(fmt::format("run {} ({}, shard {} in {})", i, what.first,
                                      shard_text(k, count), s.dir.string()));
    if (fs::exists(s.dir / "timing.csv")) {
      const std::vector<std::string> t = lines_of(read_text(s.dir / "timing.csv"));
      for (std::size_t l = 1; l < t.size(); ++l) {
        const std::size_t comma = t[l].find(',');
        const std::string idx = t[l].substr(0, comma);
        if (comma == std::string::npos || idx.empty() ||
            idx.find_first_not_of("0123456789") != std::string::npos)
          continue;
        const std::size_t i = std::stoul(idx);
        if (i < total && in_shard(i, s.spec)) wall[i] = t[l].substr(comma + 1);
      }
    }
  }
  if (!absent_shards.empty() || !missing.empty()) {
    std::string msg = "merge: the campaign '" + first.manifest.value("campaign", "") + "' (" +
                      std::to_string(total) + " runs) is incomplete:";
    if (!absent_shards.empty()) msg += "\n  no folder for shard " + list_some(absent_shards, 20);
    if (!missing.empty())
      msg += fmt::format("\n  {} runs missing (an unfinished shard: resume it): {}", missing.size(),
                         list_some(missing));
    throw std::runtime_error(msg);
  }

  MergedCampaign merged;
  merged.runs = total;
  merged.runs_csv = header + "\n";
  merged.timing_csv = "run,wall_time_s\n";
  for (std::size_t i = 0; i < total; ++i) {
    merged.runs_csv += *rows[i] + "\n";
    merged.timing_csv += std::to_string(i) + "," + wall[i] + "\n";
  }
  // A run failed unless its status column says it completed.
  const std::size_t status_column = campaign_column("status");
  const std::size_t law_column = campaign_column("guidance");
  const std::size_t seed_column = campaign_column("seed");
  for (std::size_t i = 0; i < total; ++i) {
    const std::vector<std::string> fields = config::split_csv_line(*rows[i]);
    if (fields.size() <= status_column || fields[status_column] != "completed") ++summary.failed;
    if (law_column < fields.size() &&
        std::find(merged.laws.begin(), merged.laws.end(), fields[law_column]) == merged.laws.end())
      merged.laws.push_back(fields[law_column]);
    if (seed_column < fields.size() && config::is_digits(fields[seed_column]))
      merged.seeds.insert(std::strtoull(fields[seed_column].c_str(), nullptr, 10));
  }
  write_merged_folder(shards, merged, out);
  return summary;
}

CampaignSummary run_campaign_in_processes(const Campaign& campaign, unsigned processes,
                                          const CampaignOptions& options,
                                          const WorkerLauncher& launch) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = std::max<std::size_t>(
      1, std::min<std::size_t>(processes, std::max<std::size_t>(campaign.runs.size(), 1)));
  const fs::path out = options.out_dir;
  const FolderLock folder_lock(out, "wayguide campaign");
  prepare_campaign_folder(out, options.resume);
  const fs::path workers = out / ".workers";
  ensure_writable_directory(workers);

  std::vector<fs::path> dirs;
  std::vector<WorkerJob> jobs;
  for (std::size_t k = 1; k <= n; ++k) {
    const fs::path dir = workers / fmt::format("shard-{}-of-{}", k, n);
    ensure_writable_directory(dir);
    if (options.resume && !fs::exists(dir / "runs.csv") && !fs::exists(dir / "journal.csv")) {
      // A worker keeps the rows of its own shard among these (see run_campaign's --resume).
      for (const char* name : {"runs.csv", "timing.csv", "journal.csv"})
        if (fs::exists(out / name)) write_file_atomically(dir / name, read_text(out / name));
    }
    WorkerJob job;
    job.campaign_file = campaign.file;
    job.index = k;
    job.count = n;
    job.out_dir = dir;
    job.resume = options.resume;
    job.write_trajectories = options.write_trajectories;
    dirs.push_back(dir);
    jobs.push_back(std::move(job));
  }

  // One thread per child, each only waiting for it; this thread reports the workers' progress
  // from their journals meanwhile.
  std::vector<int> status(n, 0);
  std::vector<std::string> errors(n);
  std::unique_ptr<std::atomic<bool>[]> exited(new std::atomic<bool>[n]);
  for (std::size_t k = 0; k < n; ++k) exited[k] = false;
  WorkerProgress progress(dirs);
  progress.poll(std::vector<bool>(n, false));
  {
    std::vector<std::thread> waiters;
    for (std::size_t k = 0; k < n; ++k)
      waiters.emplace_back([&, k] {
        try {
          SpawnOptions spawn;
          spawn.stderr_file = dirs[k] / "log.txt";
          spawn.stdout_file = dirs[k] / "stdout.txt";
          status[k] = launch(jobs[k], spawn);
        } catch (const std::exception& e) {
          errors[k] = e.what();
          status[k] = -1;
        }
        exited[k] = true;
      });
    report_worker_progress(progress, exited.get(), n, campaign.runs.size(), options, start);
    for (std::thread& t : waiters) t.join();
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!errors[k].empty())
      throw std::runtime_error(
          fmt::format("worker {}: cannot start: {}", shard_text(k + 1, n), errors[k]));
    if (status[k] != 0)
      throw std::runtime_error(fmt::format(
          "worker {} (shard {} of the campaign) ended with status {}; its folder {} is kept, and "
          "resuming the campaign flies only what it lacks; the end of its log:{}",
          shard_text(k + 1, n), shard_text(k + 1, n), status[k], dirs[k].string(),
          log_tail(dirs[k] / "log.txt")));
  }

  const MergeSummary m = merge_campaign_shards(dirs, out);
  fs::remove(out / "journal.csv");
  fs::remove_all(workers);
  CampaignSummary s;
  s.total = m.total;
  s.ran = m.ran;
  s.reused = m.reused;
  s.failed = m.failed;
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.reports_progress())
    options.on_progress({s.total, s.total, s.failed, s.wall_time_s, 0.0, true});
  return s;
}

}  // namespace wayguide::app
