#include "commands.hpp"

namespace wayguide::cli {

void prepare_scenario(io::Scenario& scenario) {
  if (scenario.extra && scenario.extra["places"])
    throw io::ConfigError(scenario.file +
                          ": the scenario gives places to plan, but this build has no planners "
                          "(configure with -DWAYGUIDE_WITH_PLANNERS=ON and install libompl-dev)");
}

}  // namespace wayguide::cli
