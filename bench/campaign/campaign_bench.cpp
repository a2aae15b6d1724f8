// Campaign throughput: 1,000 flights of the paper scenario (40 s each) with the AGSMC, on 1 and 2
// threads, through the whole campaign path (YAML parse per run, build, fly, CSV row, journal).
// Reports flights per second as the counter `flights_per_s`. And an MPC campaign (mpc and
// mpc-do, 8 flights of 10 s) on one thread and on two worker processes, median of three runs each,
// with the speed-up as `flights_per_s` side by side; it stops with an error if the two runs.csv
// differ.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign_workers.hpp"
#include "commands.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/campaign_shards.hpp"

namespace {

namespace fs = std::filesystem;

void BM_CampaignPaperAgsmc(benchmark::State& state) {
  const auto threads = static_cast<unsigned>(state.range(0));
  const auto flights = static_cast<std::uint64_t>(state.range(1));
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_bench_campaign_" + std::to_string(threads));
  fs::create_directories(dir);
  std::ofstream(dir / "campaign.yaml")
      << "name: throughput\nscenarios: [" << WAYGUIDE_REPO_DIR
      << "/experiments/paper/scenario.yaml]\n"
      << "methods: [agsmc]\nseeds: {first: 1, count: " << flights << "}\n"
      << "settings:\n  - name: random_phase\n    set:\n      disturbances: [{type: sum_of_sines, "
         "random_phases: true, force: [{amplitude: 0.2, angular_frequency: 1}], torque: "
         "[{amplitude: 0.01, angular_frequency: 2}]}]\n";
  const auto registry = wayguide::cli::make_registry();
  const auto campaign =
      wayguide::app::load_campaign((dir / "campaign.yaml").string(), false, registry);
  wayguide::app::CampaignOptions options;
  options.out_dir = dir / "out";
  options.threads = threads;
  options.progress = wayguide::app::CampaignOptions::Progress::Never;
  options.write_trajectories = false;
  for (auto _ : state) {
    const auto summary = wayguide::app::run_campaign(campaign, registry, options);
    benchmark::DoNotOptimize(summary.failed);
  }
  state.counters["flights_per_s"] =
      benchmark::Counter(static_cast<double>(flights) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}

BENCHMARK(BM_CampaignPaperAgsmc)
    ->ArgsProduct({{1, 2}, {1000}})
    ->ArgNames({"threads", "flights"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_CampaignMpcWorkers(benchmark::State& state) {
  const auto jobs = static_cast<unsigned>(state.range(0));
  const auto registry = wayguide::cli::make_registry();
  if (!registry.contains("mpc")) {
    state.SkipWithError("this build has no MPC (WAYGUIDE_WITH_MPC)");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / "wayguide_bench_campaign_mpc";
  fs::create_directories(dir);
  std::ofstream(dir / "campaign.yaml")
      << "name: mpc_workers\nscenarios: [" << WAYGUIDE_REPO_DIR
      << "/experiments/paper/scenario.yaml]\n"
      << "methods: [mpc, mpc-do]\nseeds: {first: 1, count: 4}\n"
      << "settings:\n  - name: random_phase\n    set:\n      simulation.duration: 10\n"
         "      disturbances: [{type: sum_of_sines, random_phases: true, force: [{amplitude: 0.2, "
         "angular_frequency: 1}], torque: [{amplitude: 0.01, angular_frequency: 2}]}]\n";
  const auto campaign =
      wayguide::app::load_campaign((dir / "campaign.yaml").string(), false, registry);
  wayguide::app::CampaignOptions options;
  options.out_dir = dir / ("j" + std::to_string(jobs));
  options.threads = 1;
  options.progress = wayguide::app::CampaignOptions::Progress::Never;
  options.write_trajectories = false;
  for (auto _ : state) {
    const auto summary = jobs == 1
                             ? wayguide::app::run_campaign(campaign, registry, options)
                             : wayguide::app::run_campaign_in_processes(
                                   campaign, jobs, options,
                                   wayguide::cli::campaign_worker_launcher(WAYGUIDE_BINARY, {}));
    benchmark::DoNotOptimize(summary.failed);
  }
  if (jobs > 1 && fs::exists(dir / "j1" / "runs.csv") &&
      read_text(dir / "j1" / "runs.csv") != read_text(options.out_dir / "runs.csv"))
    state.SkipWithError("runs.csv differs between -j 1 and worker processes");
  state.counters["flights_per_s"] = benchmark::Counter(
      static_cast<double>(campaign.runs.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK(BM_CampaignMpcWorkers)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("jobs")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
