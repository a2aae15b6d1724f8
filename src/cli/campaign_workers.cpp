#include "campaign_workers.hpp"

#include <utility>

#include "wayguide/config/subprocess.hpp"

namespace wayguide::cli {

app::WorkerLauncher campaign_worker_launcher(std::filesystem::path program,
                                             std::vector<std::string> selection) {
  return [program = std::move(program), selection = std::move(selection)](
             const app::WorkerJob& job, const config::SpawnOptions& spawn) {
    std::vector<std::string> argv = {program.string(), "campaign", job.campaign_file};
    argv.insert(argv.end(), selection.begin(), selection.end());
    const std::string shard = std::to_string(job.index) + "/" + std::to_string(job.count);
    for (const std::string& a :
         {std::string("--shard"), shard, std::string("-j"), std::string("1"),
          std::string("--parallel"), std::string("threads"), std::string("--progress"),
          std::string("never"), std::string("-o"), job.out_dir.string()})
      argv.push_back(a);
    if (job.resume) argv.emplace_back("--resume");
    if (!job.write_trajectories) argv.emplace_back("--no-trajectories");
    return config::run_program(argv, spawn);
  };
}

}  // namespace wayguide::cli
