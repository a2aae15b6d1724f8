#pragma once
/// @file
/// Campaigns past one process: shards and worker processes (docs/campaigns.md §7).
///
/// Shard K of N flies the runs whose index i has i mod N = K − 1, into its own folder, resumable
/// as any campaign; its `shard.json` names the campaign (a hash of every run's configuration),
/// the shard and its runs. merge_campaign_shards() checks that the shards belong to one campaign
/// and that every run is there, and writes a runs.csv byte-identical to a single run's. Worker
/// processes are shards of one campaign flown side by side on this machine and merged, so each
/// flight has a process (and its solver libraries) of its own.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "wayguide/app/campaign.hpp"
#include "wayguide/config/subprocess.hpp"

namespace wayguide::app {

/// Shard `index` of `count` (1 ≤ index ≤ count).
struct ShardSpec {
  std::size_t index = 1;
  std::size_t count = 1;
};

/// Reads "K/N" with 1 ≤ K ≤ N; throws std::invalid_argument naming the text otherwise.
ShardSpec parse_shard(const std::string& text);

/// Whether run index `run` belongs to `shard`.
inline bool in_shard(std::size_t run, const ShardSpec& shard) {
  return run % shard.count == shard.index - 1;
}

/// 16 hex digits over the campaign's name, its mode and every run's index and configuration
/// hash: shards of one campaign agree, shards of different campaigns (or modes) do not.
std::string campaign_hash(const Campaign& campaign);

/// The campaign with only the runs of `shard` (their indices unchanged).
Campaign campaign_shard(const Campaign& campaign, const ShardSpec& shard);

/// Flies `shard` of `campaign` into options.out_dir (resumable with options.resume) and writes
/// its `shard.json` there first.
CampaignSummary run_campaign_shard(const Campaign& campaign, const ShardSpec& shard,
                                   const scenario::GuidanceRegistry& registry,
                                   const CampaignOptions& options);

struct MergeSummary {
  std::size_t total = 0;   ///< runs of the campaign
  std::size_t shards = 0;  ///< shards merged
  std::size_t ran = 0;     ///< flown by the shards' last attempts
  std::size_t reused = 0;  ///< kept from earlier attempts by --resume
  std::size_t failed = 0;  ///< status other than completed
};

/// Merges the shard folders `dirs` into `out`: runs.csv (byte-identical to a single run's),
/// timing.csv, campaign.yaml and trajectories/. Checks everything before writing anything and
/// throws std::runtime_error when a folder is not a finished shard, when shards of different
/// campaigns or shard counts are mixed, when a shard is given twice, or when runs are missing
/// (naming them).
MergeSummary merge_campaign_shards(const std::vector<std::filesystem::path>& dirs,
                                   const std::filesystem::path& out);

/// One worker process's share of a campaign: shard `index`/`count` of `campaign_file`, flown on
/// one thread without progress of its own into `out_dir`; `resume` keeps the rows already there.
struct WorkerJob {
  std::string campaign_file;
  std::size_t index = 1;
  std::size_t count = 1;
  std::filesystem::path out_dir;
  bool resume = false;
  bool write_trajectories = true;
};

/// Starts the worker for `job`, its stderr and stdout in the files of `spawn`, waits for it and
/// returns its exit status (as config::run_program does); throws when it cannot start. The
/// command gives one that starts itself (`wayguide campaign FILE --shard K/N ...`).
using WorkerLauncher = std::function<int(const WorkerJob& job, const config::SpawnOptions& spawn)>;

/// Flies `campaign` in `processes` child processes, each flying one shard (WorkerJob), started by
/// `launch` (from as many threads at once) into DIR/.workers/shard-k-of-N (their stderr in
/// log.txt there), then merges them into options.out_dir and removes DIR/.workers.
/// options.resume resumes the workers' folders, seeded with DIR's runs.csv, timing.csv and
/// journal.csv of an earlier attempt. Results are byte-identical to run_campaign's for any number
/// of processes. options.on_progress is called as run_campaign calls it, with the finished runs
/// counted from the workers' journals (each worker itself reports nothing), and once more at the
/// end. Throws std::runtime_error naming a worker that fails, with the end of its log.
CampaignSummary run_campaign_in_processes(const Campaign& campaign, unsigned processes,
                                          const CampaignOptions& options,
                                          const WorkerLauncher& launch);

}  // namespace wayguide::app
