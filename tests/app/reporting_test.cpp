// A run reports through its options' callbacks, not on stderr: one report per flown law, and
// the figures drawn inside the staging folder before it takes the output folder's place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "test_files.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::app {
namespace {

namespace fs = std::filesystem;

TEST(RunAndWrite, ReportsEachFlownLawThroughTheProgressCallback) {
  const scenario::Scenario scenario = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = cli::make_registry();
  testing::TempDir dir("run-progress");
  RunOptions options;
  options.out_dir = dir.path() / "out";
  options.write_timeseries = false;
  std::vector<FlightProgress> reports;
  options.on_progress = [&reports](const FlightProgress& p) { reports.push_back(p); };
  const std::vector<SummaryRow> rows =
      run_and_write(scenario, {"unsupervised", "agsmc"}, registry, options);
  ASSERT_EQ(reports.size(), 2u);
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(reports[i].index, i + 1);
    EXPECT_EQ(reports[i].count, 2u);
    EXPECT_EQ(reports[i].guidance, rows[i].guidance);
    EXPECT_EQ(reports[i].status, rows[i].result.status);
    EXPECT_EQ(reports[i].waypoints_reached, rows[i].result.metrics.waypoints_reached);
    EXPECT_EQ(reports[i].waypoints_total, rows[i].result.metrics.waypoints_total);
    EXPECT_EQ(reports[i].rms_tracking_error_m, rows[i].result.metrics.rms_tracking_error_m);
    EXPECT_EQ(reports[i].wall_time_s, rows[i].result.metrics.wall_time_s);
  }
}

TEST(RunAndWrite, DrawsTheFiguresInTheStagingFolderBeforeItIsCommitted) {
  const scenario::Scenario scenario = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = cli::make_registry();
  testing::TempDir dir("run-figures");
  RunOptions options;
  options.out_dir = dir.path() / "out";
  options.write_timeseries = false;
  std::vector<std::pair<fs::path, fs::path>> calls;
  options.draw_figures = [&](const fs::path& staging, const fs::path& shown_as) {
    calls.emplace_back(staging, shown_as);
    // Every result file is there already; the output folder is not yet.
    EXPECT_TRUE(fs::exists(staging / "summary.csv"));
    EXPECT_TRUE(fs::exists(staging / "manifest.json"));
    EXPECT_TRUE(fs::exists(staging / "unsupervised" / "metrics.json"));
    EXPECT_FALSE(fs::exists(options.out_dir));
    fs::create_directories(staging / "figures");
    std::ofstream(staging / "figures" / "drawn.txt") << "drawn\n";
  };
  run_and_write(scenario, {"unsupervised"}, registry, options);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_NE(calls[0].first, options.out_dir);
  EXPECT_EQ(calls[0].second, options.out_dir);
  EXPECT_EQ(testing::read_file(options.out_dir / "figures" / "drawn.txt"), "drawn\n");
  EXPECT_FALSE(fs::exists(calls[0].first)) << "the staging folder took the output's place";
}

}  // namespace
}  // namespace wayguide::app
