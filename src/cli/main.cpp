// wayguide: robust waypoint guidance of multirotors: fly, compare, identify, plan.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "wayguide/io/interrupt.hpp"
#include "wayguide/version.hpp"

int main(int argc, char** argv) {
  // Before any other thread starts: SIGINT and SIGTERM then end a command cleanly (exit 130/143).
  wayguide::io::install_interrupt_handling();
  CLI::App app{
      "wayguide: waypoint guidance of multirotor aerial vehicles (AGSMC and baselines).\n"
      "Run `wayguide <command> --help` for the options of a command."};
  app.set_version_flag("--version", std::string("wayguide ") + wayguide::version_string() + " (" +
                                        wayguide::build_commit() + ")");
  app.require_subcommand(1);
  wayguide::cli::add_run_command(app);
#ifdef WAYGUIDE_HAS_CAMPAIGN
  wayguide::cli::add_campaign_command(app);
#endif
#ifdef WAYGUIDE_HAS_ESTIMATORS
  wayguide::cli::add_identify_command(app);
#endif
#ifdef WAYGUIDE_HAS_PLANNERS
  wayguide::cli::add_plan_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "wayguide: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
