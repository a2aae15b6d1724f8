// wayguide: robust waypoint guidance of multirotors: fly, compare, identify, plan.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wayguide/app/interrupt.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/yaml_util.hpp"
#ifdef WAYGUIDE_HAS_ESTIMATORS
#include "wayguide/estimators/flight_record.hpp"
#endif
#include "wayguide/version.hpp"

int main(int argc, char** argv) {
  // Before any other thread starts: SIGINT and SIGTERM then end a command cleanly (exit 130/143).
  wayguide::app::install_interrupt_handling();
  CLI::App app{
      "wayguide: waypoint guidance of multirotor aerial vehicles (AGSMC and baselines).\n"
      "Run `wayguide <command> --help` for the options of a command.",
      "wayguide"};
  // Every error of the command line as every other error: "wayguide: error: ...".
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    return "wayguide: error: " + CLI::FailureMessage::simple(a, e);
  });
  app.set_version_flag("--version", std::string("wayguide ") + wayguide::version_string() + " (" +
                                        wayguide::build_commit() + ")");
  app.require_subcommand(1);
  // Descriptions wrapped at 100 columns; the commands, added below, inherit the formatter.
  app.formatter(wayguide::cli::wrapping_help_formatter(100));
  // The plug-ins outlive the parse: the commands' callbacks run inside it.
  const wayguide::cli::Plugins plugins = wayguide::cli::make_plugins();
  wayguide::cli::add_commands(app, plugins);
  // One table of exit codes for every command (README.md): 0 done, 1 failed, 2 bad command line
  // or bad input, 130/143 stopped by a signal (src/app/interrupt.cpp ends the process itself).
  using wayguide::cli::kExitFailed;
  using wayguide::cli::kExitOk;
  using wayguide::cli::kExitUsage;
  // Hidden (no group): prints the bash completion script, generated from the option lists above.
  app.add_flag_callback(
         "--bash-completion",
         [&app] {
           std::cout << wayguide::cli::bash_completion(app);
           throw CLI::Success();
         },
         "Print a bash completion script")
      ->group("");
  try {
    // A misspelt command or option, named with the closest one before CLI11 reads the rest.
    const std::string unknown =
        wayguide::cli::unknown_name_error(app, std::vector<std::string>(argv + 1, argv + argc));
    if (!unknown.empty()) {
      std::cerr << "wayguide: error: " << wayguide::config::printable(unknown)
                << "\nRun with --help for more information.\n";
      return kExitUsage;
    }
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own status, its message already printed
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help, the version, or what is wrong
    return rc == 0 ? kExitOk : kExitUsage;
  } catch (const wayguide::config::ConfigError& e) {
    std::cerr << "wayguide: error: " << wayguide::config::printable(e.what()) << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "wayguide: error: " << wayguide::config::printable(e.what()) << "\n";
    return kExitUsage;
#ifdef WAYGUIDE_HAS_ESTIMATORS
  } catch (const wayguide::estimators::LogError& e) {
    std::cerr << "wayguide: error: " << wayguide::config::printable(e.what()) << "\n";
    return kExitUsage;
#endif
  } catch (const std::exception& e) {
    std::cerr << "wayguide: error: " << wayguide::config::printable(e.what()) << "\n";
    return kExitFailed;
  }
  return kExitOk;
}
