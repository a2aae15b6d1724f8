// `wayguide run [SCENARIO] [--guidance a,b] [--out DIR]`: fly a scenario with each named law.
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "wayguide/io/run.hpp"

namespace wayguide::cli {
namespace {

struct RunArgs {
  std::string scenario;
  std::vector<std::string> guidance;
  std::string out = "results/paper";
  bool no_plots = false;
  bool no_timeseries = false;
  std::size_t log_every = 1;
  bool reproducible = false;
  bool list = false;
};

void run(const RunArgs& args) {
  const io::GuidanceRegistry registry = make_registry();
  if (args.list) {
    for (const auto& name : registry.names())
      std::cout << name << "\t" << registry.description(name) << "\n";
    return;
  }
  io::Scenario scenario =
      args.scenario.empty() ? io::paper_scenario() : io::load_scenario(args.scenario);
  prepare_scenario(scenario);
  for (const auto& w : scenario.warnings) std::cerr << "warning: " << w << "\n";
  const std::vector<std::string> names =
      args.guidance.empty() ? scenario.guidance_names : args.guidance;
  io::RunOptions options;
  options.out_dir = args.out;
  options.plots = !args.no_plots;
  options.write_timeseries = !args.no_timeseries;
  options.log_every = args.log_every;
  options.reproducible = args.reproducible;
  std::cerr << "scenario '" << scenario.name << "' (" << scenario.file << "), "
            << scenario.sim.waypoints.size() << " waypoints, writing to " << args.out << "\n";
  io::run_and_write(scenario, names, registry, options);
  std::cerr << "wrote " << args.out << "/summary.md\n";
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Fly a scenario with each named guidance law and write time series, metrics, "
      "summary tables and figures (default: the paper's scenario, agsmc and unsupervised)");
  cmd->add_option("scenario", args->scenario,
                  "Scenario YAML file (default: the built-in paper scenario)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-g,--guidance", args->guidance,
                  "Guidance laws to fly, comma-separated (default: the scenario's guidance.laws)")
      ->delimiter(',');
  cmd->add_option("-o,--out", args->out, "Output folder")->capture_default_str();
  cmd->add_flag("--no-plots", args->no_plots, "Do not run tools/plot_run.py on the results");
  cmd->add_flag("--no-timeseries", args->no_timeseries, "Write metrics only");
  cmd->add_option("--log-every", args->log_every,
                  "Write every N-th step of timeseries.csv (and the last one); streamed to disk")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--reproducible", args->reproducible,
                "Leave wall-clock fields out of the files, so two runs compare byte for byte");
  cmd->add_flag("--list-guidance", args->list, "List the guidance laws this build has and exit");
  cmd->callback([args] { run(*args); });
}

}  // namespace wayguide::cli
