#include "commands.hpp"

#ifdef WAYGUIDE_HAS_MPC
#include "wayguide/mpc/register.hpp"
#endif

namespace wayguide::cli {

io::GuidanceRegistry make_registry() {
  io::GuidanceRegistry registry = io::GuidanceRegistry::with_core_laws();
#ifdef WAYGUIDE_HAS_MPC
  mpc::register_mpc_guidance(registry);
#endif
  return registry;
}

}  // namespace wayguide::cli
