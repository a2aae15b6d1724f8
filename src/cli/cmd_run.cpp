// `wayguide run [SCENARIO] [--guidance a,b] [--set key.path=value] [--out DIR]`: fly a scenario
// with each named law.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "helper_scripts.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/config/yaml_path.hpp"

namespace wayguide::cli {
namespace {

struct RunArgs {
  std::string scenario;
  std::vector<std::string> guidance;
  std::vector<std::string> set;
  CommonOptions common;
  bool no_timeseries = false;
  std::size_t log_every = 1;
  bool reproducible = false;
  bool list = false;
};

// A copy of a YAML tree without the marks of the text it was parsed from (every node then has
// yaml-cpp's default mark, line 1): an error in a value given on the command line is then
// recognised, and named by its --set, not by a line of the scenario file it never was on.
YAML::Node without_marks(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& item : node) out.push_back(without_marks(item));
      return out;
    }
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : node) out[kv.first.Scalar()] = without_marks(kv.second);
      return out;
    }
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

// The scenario file's tree (or the built-in paper scenario's) with every --set applied, then
// read and validated as one: a bad value is the scenario's error, naming the key.
scenario::Scenario scenario_with_overrides(const RunArgs& args) {
  const std::string file = args.scenario.empty() ? scenario::paper_scenario().file : args.scenario;
  // A --set that may change the limits or the lists: the file is read whole, then checked.
  const bool lists_may_change =
      std::any_of(args.set.begin(), args.set.end(), [](const std::string& assignment) {
        return scenario::changes_bounded_lists(assignment.substr(0, assignment.find('=')));
      });
  YAML::Node root = args.scenario.empty()
                        ? config::parse_yaml_text(scenario::paper_scenario().yaml, file)
                        : scenario::load_scenario_tree(args.scenario, lists_may_change);
  if (args.set.empty()) {
    scenario::Scenario sc = scenario::parse_scenario_node(root, file);
    if (args.scenario.empty()) sc.directory = ".";
    return sc;
  }
  for (const std::string& assignment : args.set) {
    const std::size_t eq = assignment.find('=');
    const std::string where = "--set " + config::shortened(assignment);
    if (eq == std::string::npos || eq == 0)
      throw config::ConfigError(where + ": expected key.path=value (a YAML value)");
    // An empty value would read as YAML null, which the readers take as "not given": the key
    // would keep its default without a word.
    if (assignment.find_first_not_of(" \t", eq + 1) == std::string::npos)
      throw config::ConfigError(where +
                                ": the value is empty (to set an empty list or mapping, "
                                "write [] or {}; to keep the default, leave the key out)");
    const std::string path = assignment.substr(0, eq);
    const YAML::Node value = config::parse_yaml_text(assignment.substr(eq + 1), where);
    config::set_yaml_path(root, path, without_marks(value), where);
  }
  try {
    scenario::Scenario sc = scenario::parse_scenario_node(root, file);
    if (args.scenario.empty()) sc.directory = ".";
    return sc;
  } catch (const config::ConfigError& e) {
    // A value set here has no line in the file (yaml-cpp gives it line 1): the message names
    // the --set it came from instead.
    const std::string message = e.what();
    const std::string first_line = file + ":1: ";
    for (const std::string& assignment : args.set) {
      const std::string path = assignment.substr(0, assignment.find('='));
      if (message.compare(0, first_line.size(), first_line) == 0 &&
          message.compare(first_line.size(), path.size(), path) == 0)
        throw config::ConfigError("--set " + assignment + ": " + message.substr(first_line.size()));
    }
    std::string given;
    for (const std::string& s : args.set) given += (given.empty() ? "" : ", ") + s;
    throw config::ConfigError(message + " (with --set " + given + ")");
  }
}

// The line of one flown law on stderr.
void print_flight_progress(const app::FlightProgress& p) {
  std::cerr << fmt::format("[{}/{}] {:<14} {:<10} {}/{} waypoints, RMS error {:.4f} m, {:.2f} s\n",
                           p.index, p.count, p.guidance, to_string(p.status), p.waypoints_reached,
                           p.waypoints_total, p.rms_tracking_error_m, p.wall_time_s);
}

int run(const RunArgs& args, const Plugins& plugins) {
  const scenario::GuidanceRegistry& registry = plugins.guidance;
  if (args.list) {
    for (const auto& name : registry.names())
      std::cout << name << "\t" << registry.description(name) << "\n";
    return kExitOk;
  }
  scenario::Scenario scenario = scenario_with_overrides(args);
  plugins.prepare(scenario);
  for (const auto& w : scenario.warnings) std::cerr << "warning: " << config::printable(w) << "\n";
  const std::vector<std::string> names =
      args.guidance.empty() ? scenario.guidance_names : args.guidance;
  const std::string out =
      args.common.out.empty() ? "results/" + folder_name(scenario.name) : args.common.out;
  app::RunOptions options;
  options.out_dir = out;
  options.write_timeseries = !args.no_timeseries;
  options.log_every = args.log_every;
  options.reproducible = args.reproducible;
  if (args.common.show_progress()) options.on_progress = print_flight_progress;
  // Drawn in the staging folder, before it takes the output folder's place.
  if (!args.common.no_plots)
    options.draw_figures = [quiet = args.common.quiet](const std::filesystem::path& dir,
                                                       const std::filesystem::path& shown_as) {
      make_figures(dir, shown_as, quiet);
    };
  if (!args.common.quiet)
    std::cerr << "scenario '" << config::shortened(scenario.name) << "' (" << scenario.file << "), "
              << scenario.sim.waypoints.size() << " waypoints, writing to " << out << "\n";
  const std::vector<app::SummaryRow> rows = app::run_and_write(scenario, names, registry, options);
  report_written(args.common, out);
  // The results go to stdout: one line per law (stderr has the progress and diagnostics).
  std::size_t failed = 0;
  for (const app::SummaryRow& row : rows) {
    if (row.result.status != MissionStatus::Completed) ++failed;
    if (!args.common.quiet)
      std::cout << row.guidance << "\t" << to_string(row.result.status) << "\t"
                << row.result.metrics.waypoints_reached << "/" << row.result.metrics.waypoints_total
                << " waypoints\t" << config::format_number(row.result.metrics.rms_tracking_error_m)
                << " m RMS\n";
  }
  if (!args.common.quiet) std::cerr << "wrote " << out << "/summary.md\n";
  if (failed > 0) {
    std::cerr << "wayguide: " << failed << " of " << rows.size() << " flights did not complete ("
              << out << "/summary.md says why)\n";
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app, const Plugins& plugins) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Fly a scenario with each named guidance law and write time series, metrics, "
      "summary tables and figures (default: the paper's scenario, agsmc and unsupervised)");
  cmd->add_option("scenario", args->scenario,
                  "Scenario YAML file (default: the built-in paper scenario)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-g,--guidance", args->guidance,
                  "Guidance laws to fly, comma-separated (default: the scenario's guidance.laws; "
                  "--list-guidance describes each)")
      ->delimiter(',')
      ->check(CLI::IsMember(plugins.guidance.names()));
  cmd->add_option("--set", args->set,
                  "Override a scenario key before it is checked: key.path=value, the value read "
                  "as YAML (e.g. --set reference.pole=2 --set waypoints.list.0=[1,0,1,0]); "
                  "repeatable; the manifest records the scenario as flown");
  add_common_options(cmd, args->common, "results/<scenario name>", true);
  cmd->add_flag("--no-timeseries", args->no_timeseries, "Write metrics only");
  cmd->add_option("--log-every", args->log_every,
                  "Write every N-th step of timeseries.csv (and the last one); streamed to disk")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            // CLI11's PositiveNumber would print its range up to the largest double.
            const bool digits =
                !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
            if (digits && text.find_first_not_of('0') != std::string::npos) return {};
            return "must be a whole number of steps, 1 or more, got " + text;
          },
          "N >= 1", "at least one step"))
      ->capture_default_str();
  cmd->add_flag("--reproducible", args->reproducible,
                "Leave wall-clock fields out of the files, so two runs compare byte for byte");
  cmd->add_flag("--list-guidance", args->list, "List the guidance laws this build has and exit");
  cmd->callback([args, &plugins] {
    const int rc = run(*args, plugins);
    if (rc != kExitOk) throw CLI::RuntimeError(rc);
  });
}

}  // namespace wayguide::cli

WAYGUIDE_COMMAND(run, wayguide::cli::add_run_command);
