#pragma once
/// @file
/// How `wayguide campaign -j N --parallel processes` starts its workers: the command runs itself
/// on each shard (app::run_campaign_in_processes says what a worker must fly; this says how).

#include <filesystem>
#include <string>
#include <vector>

#include "wayguide/app/campaign_shards.hpp"

namespace wayguide::cli {

/// A launcher that starts `program campaign FILE SELECTION... --shard K/N -j 1 --parallel threads
/// --progress never -o DIR [--resume] [--no-trajectories]` without a shell and waits for it.
/// `selection` holds the options that choose the runs (e.g. --quick).
app::WorkerLauncher campaign_worker_launcher(std::filesystem::path program,
                                             std::vector<std::string> selection);

}  // namespace wayguide::cli
