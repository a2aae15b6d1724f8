// The key tables of docs/mpc.md are the MPC parameter structs' field lists: each block between
// `<!-- fields: NAME -->` and `<!-- end fields -->` must be what mpc_field_tables() makes of it.
// WAYGUIDE_UPDATE_DOCS=1 rewrites the blocks instead (then review the diff).
#include <gtest/gtest.h>

#include <string>

#include "docs_block.hpp"
#include "wayguide/mpc/register.hpp"

namespace wayguide::mpc {
namespace {

const std::string kDoc = std::string(WAYGUIDE_SOURCE_DIR) + "/docs/mpc.md";

TEST(MpcFieldTables, DocsTablesAreTheFieldLists) {
  testing::expect_field_tables(kDoc, mpc_field_tables());
}

}  // namespace
}  // namespace wayguide::mpc
