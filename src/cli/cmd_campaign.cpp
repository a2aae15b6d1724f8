// `wayguide campaign FILE [-j N] [--out DIR] [--quick] [--resume] [--shard K/N]`: fly every
// combination of a campaign file's scenarios, settings, guidance laws and seeds; one CSV row per
// run. `wayguide campaign merge DIR... -o DIR` joins the shards of one campaign.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "campaign_workers.hpp"
#include "commands.hpp"
#include "helper_scripts.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/campaign_shards.hpp"
#include "wayguide/config/messages.hpp"

namespace wayguide::cli {
namespace {

struct CampaignArgs {
  std::string file;
  CommonOptions common;
  unsigned jobs = 0;
  bool quick = false;
  bool resume = false;
  bool no_trajectories = false;
  bool dry_run = false;
  std::string shard;
  std::string parallel = "auto";
};

struct MergeArgs {
  std::vector<std::string> dirs;
  CommonOptions common;
};

// Threads share one process, and with it the MPC's process-wide solver lock: worker processes
// give each MPC flight its own.
bool use_processes(const CampaignArgs& args, const app::Campaign& campaign,
                   const scenario::GuidanceRegistry& registry, unsigned threads) {
  if (args.parallel == "threads" || threads <= 1) return false;
  if (args.parallel == "processes") return true;
  return std::any_of(campaign.runs.begin(), campaign.runs.end(), [&](const app::CampaignRun& r) {
    return registry.process_serialized(r.method);
  });
}

// The campaign's progress on stderr: on a terminal one line redrawn in place, elsewhere (a log,
// `| tee`) plain lines.
std::function<void(const app::CampaignProgress&)> progress_printer(const std::string& name,
                                                                   bool tty) {
  return [name, tty](const app::CampaignProgress& p) {
    std::cerr << fmt::format(
        "{}campaign '{}': {}/{} runs, {} failed, {:.1f} s elapsed, ~{:.0f} s left{}",
        tty ? "\r\033[K" : "", name, p.done, p.total, p.failed, p.elapsed_s, p.left_s,
        p.final || !tty ? "\n" : "");
    std::cerr.flush();
  };
}

// --dry-run's estimate on stderr: the total CPU time, the wall time on `workers` at once, and
// each law's measured cost per simulated second (or why it could not be sampled).
void print_estimate(const app::CampaignEstimate& e, std::size_t runs, std::size_t all_runs,
                    unsigned workers) {
  // A shard flies its share of the runs: the estimate scales with it.
  const double share =
      all_runs > 0 ? static_cast<double>(runs) / static_cast<double>(all_runs) : 0.0;
  const double cpu = e.cpu_s * share;
  const double wall = cpu / std::max(1.0, std::min<double>(workers, static_cast<double>(runs)));
  const auto duration = [](double s) {
    return s < 120.0    ? fmt::format("{:.0f} s", s)
           : s < 7200.0 ? fmt::format("{:.0f} min", s / 60.0)
                        : fmt::format("{:.1f} h", s / 3600.0);
  };
  std::cerr << fmt::format(
      "estimate: {}{} of CPU, {}{} on {} at once (each law's first run flown "
      "for 2 s of simulated time; CPU per simulated second:",
      e.upper_bound ? "at most " : "about ", duration(cpu), e.upper_bound ? "at most " : "about ",
      duration(wall), workers);
  for (const app::CampaignEstimate::Law& law : e.laws) {
    if (std::isfinite(law.cpu_per_simulated_s))
      std::cerr << fmt::format(" {} {:.3g} ms", law.name, 1e3 * law.cpu_per_simulated_s);
    else std::cerr << fmt::format(" {} not sampled: {}", law.name, config::printable(law.error));
  }
  std::cerr << ")\n";
}

int run(const CampaignArgs& args, const Plugins& plugins) {
  if (args.file.empty())
    throw CLI::RequiredError("file (a campaign YAML file, or the command `merge`)");
  std::optional<app::ShardSpec> shard;
  if (!args.shard.empty()) shard = app::parse_shard(args.shard);
  if (shard && args.parallel == "processes")
    throw std::invalid_argument(
        "--shard flies one share of the runs in this process: give it -j N threads, or run "
        "several shards");
  const scenario::GuidanceRegistry& registry = plugins.guidance;
  const app::Campaign campaign = app::load_campaign(args.file, args.quick, registry);
  app::CampaignOptions options;
  options.out_dir = args.common.out.empty()
                        ? std::filesystem::path("results") /
                              folder_name(campaign.name + (args.quick ? "-quick" : "") +
                                          (shard ? "-shard-" + std::to_string(shard->index) +
                                                       "-of-" + std::to_string(shard->count)
                                                 : ""))
                        : std::filesystem::path(args.common.out);
  options.threads = args.jobs == 0 ? std::max(1u, std::thread::hardware_concurrency()) : args.jobs;
  options.resume = args.resume;
  options.write_trajectories = !args.no_trajectories;
  options.progress = !args.common.show_progress()       ? app::CampaignOptions::Progress::Never
                     : args.common.progress == "always" ? app::CampaignOptions::Progress::Always
                                                        : app::CampaignOptions::Progress::Auto;
  options.progress_in_place = ::isatty(STDERR_FILENO) != 0;
  options.on_progress =
      progress_printer(config::printable(campaign.name), options.progress_in_place);
  options.prepare = [&plugins](scenario::Scenario& sc) { plugins.prepare(sc); };
  const bool processes = !shard && use_processes(args, campaign, registry, options.threads);
  std::size_t runs = campaign.runs.size();
  if (shard)
    runs = static_cast<std::size_t>(
        std::count_if(campaign.runs.begin(), campaign.runs.end(),
                      [&](const app::CampaignRun& r) { return app::in_shard(r.index, *shard); }));
  std::ostringstream head;
  head << "campaign '" << campaign.name << "'" << (args.quick ? " (quick)" : "");
  if (shard)
    head << ", shard " << shard->index << "/" << shard->count << " (hash "
         << app::campaign_hash(campaign) << "): " << runs << " of " << campaign.runs.size();
  else head << ": " << runs;
  head << " runs (" << campaign.combinations.size() << " scenario/setting combinations), "
       << options.threads
       << (processes ? (options.threads == 1 ? " worker process" : " worker processes")
                     : (options.threads == 1 ? " thread" : " threads"))
       << ", writing to " << options.out_dir.string() << "\n";
  if (!args.common.quiet) std::cerr << config::printable(head.str());
  if (args.dry_run) {
    for (const auto& c : campaign.combinations)
      std::cout << c.scenario << "\t" << c.setting << "\n";
    if (!args.common.quiet)
      print_estimate(app::estimate_campaign(campaign, registry), runs, campaign.runs.size(),
                     options.threads);
    return 0;
  }
  app::CampaignSummary s;
  if (shard) {
    s = app::run_campaign_shard(campaign, *shard, registry, options);
  } else if (processes) {
    std::vector<std::string> selection;
    if (args.quick) selection.emplace_back("--quick");
    s = app::run_campaign_in_processes(
        campaign, options.threads, options,
        campaign_worker_launcher(std::filesystem::read_symlink("/proc/self/exe"), selection));
  } else {
    s = app::run_campaign(campaign, registry, options);
  }
  report_written(args.common, options.out_dir);
  // The result (stdout): what was flown and where its rows are.
  if (!args.common.quiet)
    std::cout << "done: " << s.total << " runs (" << s.ran << " flown, " << s.reused
              << " kept from before), " << s.failed << " not completed, " << s.wall_time_s << " s; "
              << (options.out_dir / "runs.csv").string() << "\n";
  // A shard holds a share of the runs: its tables would mislead; the merged folder gets them.
  if (!shard && !args.common.no_plots) {
    make_campaign_report(options.out_dir, args.common.quiet);
  }
  return 0;
}

int merge(const MergeArgs& args) {
  std::vector<std::filesystem::path> dirs(args.dirs.begin(), args.dirs.end());
  const app::MergeSummary s = app::merge_campaign_shards(dirs, args.common.out);
  report_written(args.common, args.common.out);
  if (!args.common.quiet)
    std::cout << "merged " << s.shards << " shard" << (s.shards == 1 ? "" : "s") << ": " << s.total
              << " runs, " << s.failed << " not completed; "
              << (std::filesystem::path(args.common.out) / "runs.csv").string() << "\n";
  if (!args.common.no_plots) make_campaign_report(args.common.out, args.common.quiet);
  return 0;
}

}  // namespace

void add_campaign_command(CLI::App& app, const Plugins& plugins) {
  auto args = std::make_shared<CampaignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Fly every combination of a campaign file's scenarios, settings, guidance laws and seeds on "
      "a "
      "pool of threads; write DIR/runs.csv (one row per run, identical for any -j), DIR/timing.csv "
      "and DIR/trajectories/, then the tables, figures (DIR/report/) and DIR/report.html of "
      "tools/campaign_report.py (not for a shard)");
  cmd->add_option("file", args->file, "Campaign YAML file (experiments/<name>/campaign.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-j,--jobs", args->jobs,
                  "Threads, or worker processes (see --parallel) (default: the number of cores)");
  cmd->add_option("--shard", args->shard,
                  "Fly shard K of N (K/N): the runs whose index i has i mod N = K-1; join the "
                  "shards' folders with `wayguide campaign merge`");
  cmd->add_option("--parallel", args->parallel,
                  "How -j N flies: threads, processes (N child processes, each with its own "
                  "solver libraries, merged at the end), or auto (processes when a law holds a "
                  "process-wide lock, as the MPC's Ipopt does)")
      ->check(CLI::IsMember({"auto", "threads", "processes"}))
      ->capture_default_str();
  // --no-plots: no tables, figures or report.html (tools/campaign_report.py DIR draws them later).
  add_common_options(cmd, args->common, "results/<campaign name>", true);
  cmd->add_flag("--quick", args->quick,
                "Quick mode: the file's quick section (few seeds, short flights)");
  cmd->add_flag(
      "--resume", args->resume,
      "Keep the finished runs already in the output folder whose configuration is unchanged");
  cmd->add_flag("--no-trajectories", args->no_trajectories, "Do not write DIR/trajectories/");
  cmd->add_flag("--dry-run", args->dry_run,
                "Check the file, list its combinations and estimate its time from a 2 s sample "
                "of each law; fly nothing else");
  auto margs = std::make_shared<MergeArgs>();
  CLI::App* merge_cmd = cmd->add_subcommand(
      "merge",
      "Join the shard folders of one campaign (`wayguide campaign FILE --shard K/N -o DIR`) into "
      "one: checks that they belong to one campaign and that every run is there (naming those "
      "missing), and writes OUT/runs.csv byte-identical to a single run's, timing.csv, "
      "campaign.yaml and trajectories/");
  merge_cmd->add_option("dirs", margs->dirs, "The shards' folders")->required();
  add_common_options(merge_cmd, margs->common, "", true);
  merge_cmd->get_option("--out")->required();
  merge_cmd->callback([margs] { merge(*margs); });
  cmd->callback([args, merge_cmd, &plugins] {
    if (!merge_cmd->parsed()) run(*args, plugins);
  });
}

}  // namespace wayguide::cli

WAYGUIDE_COMMAND(campaign, wayguide::cli::add_campaign_command);
