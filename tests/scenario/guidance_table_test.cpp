// The table of guidance laws in docs/campaigns.md is the registry's: every law this build has,
// with its one-line description and the signals it declares, between `<!-- guidance laws -->` and `<!-- end guidance laws -->`.
// A new law's registration line puts it in the command's choices and list; this test then asks
// for its row. WAYGUIDE_UPDATE_DOCS=1 rewrites the block instead (then review the diff).
#include <gtest/gtest.h>

#include <string>

#include "commands.hpp"
#include "docs_block.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::scenario {
namespace {

const std::string kDoc = std::string(WAYGUIDE_SOURCE_DIR) + "/docs/campaigns.md";
const std::string kOpen = "<!-- guidance laws -->\n";
const std::string kClose = "<!-- end guidance laws -->";

// A table cell: a '|' in the text would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// The signals a law logs (Guidance::signals()), as built for the paper scenario.
std::string signals(const GuidanceRegistry& registry, const std::string& name) {
  Scenario sc = paper_scenario();
  YAML::Node params = sc.guidance_params[name];  // non-const: absent reads as empty
  config::YamlMap map(params, sc.file, "guidance." + name);
  std::string out;
  const std::unique_ptr<Guidance> law = registry.build(name, map, app::guidance_context(sc));
  for (const SignalInfo& s : law->signals())
    out += (out.empty() ? "`" : ", `") + s.name + "` (" + s.unit + ")";
  return out.empty() ? "–" : out;
}

std::string table(const GuidanceRegistry& registry, bool with_signals = true) {
  std::string out = "| law | what it is (`wayguide run --list-guidance`) |";
  out += with_signals ? " signals it logs (timeseries.csv) |\n| --- | --- | --- |\n"
                      : "\n| --- | --- |\n";
  for (const std::string& name : registry.names()) {
    out += "| `" + name + "` | " + cell(registry.description(name)) + " |";
    out += with_signals ? " " + cell(signals(registry, name)) + " |\n" : "\n";
  }
  return out;
}

TEST(GuidanceTable, DocsListEveryRegisteredLawWithItsDescription) {
#if !defined(WAYGUIDE_HAS_MPC)
  GTEST_SKIP() << "the docs list the laws of a full build; this one has no MPC";
#else
  testing::expect_generated_block(kDoc, kOpen, kClose, table(cli::make_registry()));
#endif
}

TEST(GuidanceTable, APipeInADescriptionIsEscaped) {
  GuidanceRegistry r;
  r.add("x", "s/max(|s|, eps)", {});
  EXPECT_NE(table(r, false).find("| `x` | s/max(\\|s\\|, eps) |"), std::string::npos)
      << table(r, false);
}

}  // namespace
}  // namespace wayguide::scenario
