#include "commands.hpp"

#ifdef WAYGUIDE_HAS_MPC
#include "wayguide/mpc/register.hpp"
#endif

namespace wayguide::cli {

scenario::GuidanceRegistry make_registry() {
  scenario::GuidanceRegistry registry = scenario::GuidanceRegistry::with_core_laws();
#ifdef WAYGUIDE_HAS_MPC
  mpc::register_mpc_guidance(registry);
#endif
  return registry;
}

}  // namespace wayguide::cli
