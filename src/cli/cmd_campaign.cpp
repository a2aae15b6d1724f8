// `wayguide campaign FILE [-j N] [--out DIR] [--quick] [--resume]`: fly every combination of a
// campaign file's scenarios, settings, guidance laws and seeds; one CSV row per run.
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "wayguide/io/campaign.hpp"

namespace wayguide::cli {
namespace {

struct CampaignArgs {
  std::string file;
  std::string out;
  unsigned jobs = 0;
  bool quick = false;
  bool resume = false;
  bool no_trajectories = false;
  bool dry_run = false;
  std::string progress = "auto";
};

int run(const CampaignArgs& args) {
  const io::GuidanceRegistry registry = make_registry();
  const io::Campaign campaign = io::load_campaign(args.file, args.quick, registry);
  io::CampaignOptions options;
  options.out_dir = args.out.empty() ? std::filesystem::path("results") /
                                           (campaign.name + (args.quick ? "-quick" : ""))
                                     : std::filesystem::path(args.out);
  options.threads = args.jobs == 0 ? std::max(1u, std::thread::hardware_concurrency()) : args.jobs;
  options.resume = args.resume;
  options.write_trajectories = !args.no_trajectories;
  options.progress = args.progress == "always"  ? io::CampaignOptions::Progress::Always
                     : args.progress == "never" ? io::CampaignOptions::Progress::Never
                                                : io::CampaignOptions::Progress::Auto;
  options.prepare = [](io::Scenario& sc) { prepare_scenario(sc); };
  std::cerr << "campaign '" << campaign.name << "'" << (args.quick ? " (quick)" : "") << ": "
            << campaign.runs.size() << " runs (" << campaign.combinations.size()
            << " scenario/setting combinations), " << options.threads << " thread"
            << (options.threads == 1 ? "" : "s") << ", writing to " << options.out_dir.string()
            << "\n";
  if (args.dry_run) {
    for (const auto& c : campaign.combinations)
      std::cout << c.scenario << "\t" << c.setting << "\n";
    return 0;
  }
  const io::CampaignSummary s = io::run_campaign(campaign, registry, options);
  std::cerr << "done: " << s.total << " runs (" << s.ran << " flown, " << s.reused
            << " kept from before), " << s.failed << " not completed, " << s.wall_time_s << " s; "
            << (options.out_dir / "runs.csv").string() << "\n";
  return 0;
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  auto args = std::make_shared<CampaignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Fly every combination of a campaign file's scenarios, settings, guidance laws and seeds on "
      "a "
      "pool of threads; write DIR/runs.csv (one row per run, identical for any -j), DIR/timing.csv "
      "and DIR/trajectories/. Tables and figures: tools/campaign_report.py DIR");
  cmd->add_option("file", args->file, "Campaign YAML file (experiments/<name>/campaign.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-j,--jobs", args->jobs, "Threads (default: the number of cores)");
  cmd->add_option("-o,--out", args->out, "Output folder (default: results/<campaign name>)");
  cmd->add_flag("--quick", args->quick,
                "Quick mode: the file's quick section (few seeds, short flights)");
  cmd->add_flag(
      "--resume", args->resume,
      "Keep the finished runs already in the output folder whose configuration is unchanged");
  cmd->add_flag("--no-trajectories", args->no_trajectories, "Do not write DIR/trajectories/");
  cmd->add_flag("--dry-run", args->dry_run,
                "Check the file and list its combinations; fly nothing");
  cmd->add_option("--progress", args->progress,
                  "Progress line on stderr: auto (when a terminal), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace wayguide::cli
