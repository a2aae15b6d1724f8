// The time series streamed to disk: the same bytes as the in-memory recorder, every N-th step
// and the last with --log-every N, and nothing left behind when a run does not finish it.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "test_files.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::app {

using scenario::paper_scenario;

using scenario::GuidanceRegistry;
using scenario::Scenario;
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(TimeseriesFileWriter, WritesTheRecordersBytesEveryStep) {
  const Scenario scenario = paper_scenario();
  const GuidanceRegistry registry = cli::make_registry();
  testing::TempDir dir("stream");
  TimeseriesRecorder recorder;
  run_guidance(scenario, "agsmc", registry, &recorder);
  TimeseriesFileWriter writer(dir.path() / "timeseries.csv");
  run_guidance(scenario, "agsmc", registry, &writer);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "timeseries.csv")) << "appears only whole";
  writer.finish();
  const std::string streamed = testing::read_file(dir.path() / "timeseries.csv");
  EXPECT_EQ(streamed, recorder.csv());
  EXPECT_EQ(writer.rows(), 4000u);
}

TEST(TimeseriesFileWriter, LogEveryKeepsEveryNthStepAndTheLast) {
  const Scenario scenario = paper_scenario();
  const GuidanceRegistry registry = cli::make_registry();
  testing::TempDir dir("stream-every");
  TimeseriesRecorder recorder;
  run_guidance(scenario, "agsmc", registry, &recorder);
  const std::vector<std::string> all = lines(recorder.csv());
  {
    TimeseriesFileWriter writer(dir.path() / "ts.csv", 7);
    run_guidance(scenario, "agsmc", registry, &writer);
    writer.finish();
  }
  const std::vector<std::string> some = lines(testing::read_file(dir.path() / "ts.csv"));
  // 4000 steps: 0, 7, ..., 3997 (572 rows), then step 3999, the last.
  ASSERT_EQ(some.size(), 1u + 572u + 1u);
  EXPECT_EQ(some[0], all[0]);
  for (std::size_t r = 0; r < 572; ++r) EXPECT_EQ(some[1 + r], all[1 + 7 * r]) << r;
  EXPECT_EQ(some.back(), all.back());
}

TEST(TimeseriesFileWriter, LeavesNothingWhenNotFinished) {
  testing::TempDir dir("stream-abandoned");
  {
    TimeseriesFileWriter writer(dir.path() / "ts.csv", 1);
    StepRecord r;
    writer.on_step(r);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_THROW(TimeseriesFileWriter(dir.path() / "x.csv", 0), std::invalid_argument);
}

TEST(RunAndWrite, LogEveryOneWritesThePapersTimeseriesUnchanged) {
  const Scenario scenario = paper_scenario();
  const GuidanceRegistry registry = cli::make_registry();
  testing::TempDir dir("run-log-every");
  RunOptions options;
  options.out_dir = dir.path() / "out";
  options.draw_figures = nullptr;  // no figures, no progress: the files alone
  options.on_progress = nullptr;
  options.reproducible = true;
  run_and_write(scenario, {"agsmc"}, registry, options);
  TimeseriesRecorder recorder;
  run_guidance(scenario, "agsmc", registry, &recorder);
  EXPECT_EQ(testing::read_file(options.out_dir / "agsmc" / "timeseries.csv"), recorder.csv());
  options.log_every = 100;
  run_and_write(scenario, {"agsmc"}, registry, options);
  EXPECT_EQ(lines(testing::read_file(options.out_dir / "agsmc" / "timeseries.csv")).size(),
            1u + 40u + 1u);
}

}  // namespace
}  // namespace wayguide::app
