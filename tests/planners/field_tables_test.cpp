// The key table of docs/planning.md is the planning options' field list: each block between
// `<!-- fields: NAME -->` and `<!-- end fields -->` must be what planning_field_tables() makes of
// it. WAYGUIDE_UPDATE_DOCS=1 rewrites the blocks instead (then review the diff).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "docs_block.hpp"
#include "wayguide/planners/scenario_planning.hpp"

namespace wayguide::planners {
namespace {

const std::string kDoc = std::string(WAYGUIDE_SOURCE_DIR) + "/docs/planning.md";

TEST(PlanningFieldTables, DocsTablesAreTheFieldLists) {
  std::set<std::string> known;
  for (const auto& [name, rows] : planning_field_tables()) {
    testing::expect_generated_block(kDoc, "<!-- fields: " + name + " -->\n", "<!-- end fields -->",
                                    config::field_table_markdown(rows));
    known.insert(name);
  }
  // Every block in the file is one the code knows.
  const std::string doc = testing::read_file(kDoc);
  for (std::size_t at = doc.find("<!-- fields: "); at != std::string::npos;
       at = doc.find("<!-- fields: ", at + 1)) {
    const std::size_t close = doc.find(" -->", at);
    EXPECT_EQ(known.count(doc.substr(at + 13, close - at - 13)), 1u) << doc.substr(at, 40);
  }
}

}  // namespace
}  // namespace wayguide::planners
