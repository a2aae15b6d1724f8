// Helper programs run without a shell: every argument reaches the child verbatim, and paths made
// of shell syntax (quotes, spaces, $(), backticks, semicolons, newlines) run nothing.
#include "wayguide/config/subprocess.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace wayguide::config {
namespace {

namespace fs = std::filesystem;

// Each string a shell would act on. None contains a '/', so each is one folder name.
const std::vector<std::string> kHostile = {
    "x'; touch PWNED_quote; echo '",  "$(touch PWNED_dollar)",
    "`touch PWNED_backtick`",         "a b\"c\" ; touch PWNED_semicolon",
    "new\nline; touch PWNED_newline", "tab\there & touch PWNED_amp |",
};

using wayguide::testing::read_file;
using wayguide::testing::TempDir;

// No file named PWNED_* anywhere a shell could have created one: this process's working folder
// (which a child inherits) and the temporary folder.
void expect_nothing_ran(const fs::path& temp) {
  for (const fs::path& where : {fs::current_path(), temp}) {
    for (const auto& entry : fs::directory_iterator(where)) {
      const std::string name = entry.path().filename().string();
      EXPECT_NE(name.rfind("PWNED_", 0), 0u) << "a shell ran: " << entry.path();
    }
  }
}

TEST(RunProgram, PassesEveryArgumentVerbatim) {
  TempDir dir("spawn-args");
  SpawnOptions options;
  options.stdout_file = dir.path() / "out.bin";
  std::vector<std::string> argv = {"/usr/bin/printf", "%s\\0"};
  argv.insert(argv.end(), kHostile.begin(), kHostile.end());
  ASSERT_EQ(run_program(argv, options), 0);

  std::string expected;
  for (const std::string& s : kHostile) expected += s + '\0';
  EXPECT_EQ(read_file(dir.path() / "out.bin"), expected);
  expect_nothing_ran(dir.path());
}

TEST(RunProgram, ReportsExitStatusAndSignal) {
  EXPECT_EQ(run_program({"/bin/sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(run_program({"/bin/sh", "-c", "kill -TERM $$"}), 128 + 15);
}

TEST(RunProgram, AProgramThatCannotStartIsAnErrorNamingIt) {
  try {
    (void)run_program({"/nonexistent/wayguide-helper"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/wayguide-helper"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)run_program({}), std::invalid_argument);
}

// The commands that start the plotting scripts, with every hostile string as the output folder:
// the results land in that exact folder and no shell command runs.
TEST(HostilePaths, RunWritesIntoTheNamedFolderAndRunsNoShell) {
  TempDir dir("hostile-run");
  const bool can_plot = fs::exists("/usr/bin/python3");
  for (const std::string& name : kHostile) {
    const fs::path out = dir.path() / name;
    SpawnOptions quiet;
    quiet.stderr_file = dir.path() / "log.txt";
    quiet.stdout_file = "/dev/null";
    ASSERT_EQ(
        run_program({WAYGUIDE_BINARY, "run", "--guidance", "unsupervised", "--out", out.string()},
                    quiet),
        0)
        << read_file(dir.path() / "log.txt");
    EXPECT_TRUE(fs::exists(out / "summary.md")) << out;
    if (can_plot) EXPECT_TRUE(fs::exists(out / "figures" / "fig4_paths.png")) << out;
  }
  expect_nothing_ran(dir.path());
}

#ifdef WAYGUIDE_HAS_PLANNERS
TEST(HostilePaths, PlanWritesIntoTheNamedFolderAndRunsNoShell) {
  TempDir dir("hostile-plan");
  const bool can_plot = fs::exists("/usr/bin/python3");
  const std::string scenario =
      std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/forest/scenario.yaml";
  for (const std::string& name : {kHostile.front(), kHostile[1], kHostile[4]}) {
    const fs::path out = dir.path() / name;
    SpawnOptions quiet;
    quiet.stderr_file = dir.path() / "log.txt";
    quiet.stdout_file = "/dev/null";
    ASSERT_EQ(
        run_program({WAYGUIDE_BINARY, "plan", scenario, "--reproducible", "--out", out.string()},
                    quiet),
        0)
        << read_file(dir.path() / "log.txt");
    EXPECT_TRUE(fs::exists(out / "plan.json")) << out;
    if (can_plot) EXPECT_FALSE(fs::is_empty(out / "figures")) << out;
  }
  expect_nothing_ran(dir.path());
}
#endif

}  // namespace
}  // namespace wayguide::config
