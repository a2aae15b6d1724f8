// The key table of docs/planning.md is the planning options' field list: each block between
// `<!-- fields: NAME -->` and `<!-- end fields -->` must be what planning_field_tables() makes of
// it. WAYGUIDE_UPDATE_DOCS=1 rewrites the blocks instead (then review the diff).
#include <gtest/gtest.h>

#include <string>

#include "docs_block.hpp"
#include "wayguide/planners/scenario_planning.hpp"

namespace wayguide::planners {
namespace {

const std::string kDoc = std::string(WAYGUIDE_SOURCE_DIR) + "/docs/planning.md";

TEST(PlanningFieldTables, DocsTablesAreTheFieldLists) {
  testing::expect_field_tables(kDoc, planning_field_tables());
}

}  // namespace
}  // namespace wayguide::planners
