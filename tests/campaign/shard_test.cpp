// Campaigns past one process: shards merged back into one run, the merge's checks, a shard's
// resume, and worker processes against threads.
#include <gtest/gtest.h>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "wayguide/app/campaign.hpp"
#include "wayguide/app/campaign_shards.hpp"
#include "wayguide/config/subprocess.hpp"

namespace wayguide {
namespace {

namespace fs = std::filesystem;
const fs::path kRepo = WAYGUIDE_REPO_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("wayguide_shard_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Two laws, two settings, three seeds, short flights: 12 runs, so that two and five shards both
// hold runs of every law.
fs::path small_campaign(const fs::path& dir, const std::string& seeds = "[3, 4, 5]") {
  const fs::path file = dir / "campaign.yaml";
  std::ofstream(file) << "name: small\n"
                      << "scenarios: [" << (kRepo / "experiments/paper/scenario.yaml").string()
                      << "]\n"
                      << "methods: [agsmc, unsupervised]\n"
                      << "seeds: " << seeds << "\n"
                      << "settings:\n"
                      << "  - name: phases\n"
                      << "    set:\n"
                      << "      simulation.duration: 3\n"
                      << "      disturbances: [{type: sum_of_sines, random_phases: true,\n"
                      << "                      force: [{amplitude: 0.3, angular_frequency: 1}]}]\n"
                      << "  - name: noisy\n"
                      << "    set: {simulation.duration: 3}\n"
                      << "    measurement: {position_noise: 0.002, delay: 0.02}\n"
                      << "trajectories: {seed: 4, settings: [phases, noisy]}\n";
  return file;
}

app::CampaignOptions quiet(const fs::path& out, unsigned threads = 1) {
  app::CampaignOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.progress = app::CampaignOptions::Progress::Never;
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(CampaignShards, ShardKOfNHoldsTheRunsWithIndexKMinusOneModN) {
  const fs::path dir = temp_dir("split");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  ASSERT_EQ(c.runs.size(), 12u);
  std::size_t total = 0;
  for (std::size_t k = 1; k <= 5; ++k) {
    const app::Campaign s = app::campaign_shard(c, {k, 5});
    total += s.runs.size();
    for (const app::CampaignRun& r : s.runs) EXPECT_EQ(r.index % 5, k - 1);
  }
  EXPECT_EQ(total, c.runs.size());
  EXPECT_EQ(app::campaign_hash(c), app::campaign_hash(c));
  const app::Campaign quick = app::load_campaign(small_campaign(dir).string(), true, registry);
  EXPECT_NE(app::campaign_hash(c), app::campaign_hash(quick));
  fs::remove_all(dir);
}

TEST(CampaignShards, ParseShardRejectsWhatIsNotKOfN) {
  EXPECT_EQ(app::parse_shard("2/8").index, 2u);
  EXPECT_EQ(app::parse_shard("2/8").count, 8u);
  EXPECT_EQ(app::parse_shard("1/1").count, 1u);
  for (const char* bad : {"0/2", "3/2", "2", "/2", "1/", "a/b", "1/2/3", "-1/2", " 1/2"})
    EXPECT_THROW(app::parse_shard(bad), std::invalid_argument) << bad;
}

TEST(CampaignShards, TwoShardsMergedGiveTheBytesOfOneRun) {
  const fs::path dir = temp_dir("merge");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign(c, registry, quiet(dir / "one", 2));
  app::run_campaign_shard(c, {1, 2}, registry, quiet(dir / "s1"));
  app::run_campaign_shard(c, {2, 2}, registry, quiet(dir / "s2", 2));
  EXPECT_NE(read(dir / "s1" / "runs.csv"), read(dir / "one" / "runs.csv"));  // a share only
  const app::MergeSummary m = app::merge_campaign_shards({dir / "s2", dir / "s1"}, dir / "merged");
  EXPECT_EQ(m.total, 12u);
  EXPECT_EQ(m.shards, 2u);
  EXPECT_EQ(m.ran, 12u);
  EXPECT_EQ(read(dir / "merged" / "runs.csv"), read(dir / "one" / "runs.csv"));
  for (const char* t : {"paper__phases__agsmc__seed4.csv", "paper__noisy__unsupervised__seed4.csv"})
    EXPECT_EQ(read(dir / "merged" / "trajectories" / t), read(dir / "one" / "trajectories" / t))
        << t;
  EXPECT_EQ(read(dir / "merged" / "campaign.yaml"), read(dir / "one" / "campaign.yaml"));
  // The manifest describes the whole campaign, not the first shard's share of it.
  const auto one = nlohmann::json::parse(read(dir / "one" / "manifest.json"));
  const auto merged = nlohmann::json::parse(read(dir / "merged" / "manifest.json"));
  const auto share = nlohmann::json::parse(read(dir / "s1" / "manifest.json"));
  EXPECT_NE(share.at("runs"), one.at("runs"));
  for (const char* key : {"runs", "guidance", "seeds", "scenarios", "campaign"})
    EXPECT_EQ(merged.at(key), one.at(key)) << key;
  std::istringstream timing(read(dir / "merged" / "timing.csv"));
  std::string line;
  std::size_t lines = 0;
  while (std::getline(timing, line)) ++lines;
  EXPECT_EQ(lines, 13u);
  fs::remove_all(dir);
}

TEST(CampaignShards, MergeNamesMissingRunsAndRefusesMixedShards) {
  const fs::path dir = temp_dir("refuse");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign_shard(c, {1, 3}, registry, quiet(dir / "s1"));
  app::run_campaign_shard(c, {2, 3}, registry, quiet(dir / "s2"));
  app::run_campaign_shard(c, {3, 3}, registry, quiet(dir / "s3"));
  const fs::path out = dir / "out";

  std::string e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "s3"}, out); });
  EXPECT_NE(e.find("no folder for shard 2/3 (4 runs)"), std::string::npos) << e;
  e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "s1", dir / "s2"}, out); });
  EXPECT_NE(e.find("shard 1/3 is given twice"), std::string::npos) << e;

  // A shard that did not finish: a row gone from its runs.csv (run 4 is the 2nd row of 2/3).
  const std::string s2 = read(dir / "s2" / "runs.csv");
  std::string cut = s2;
  const std::size_t a = cut.find("\n4,");
  ASSERT_NE(a, std::string::npos);
  cut.erase(a + 1, cut.find('\n', a + 1) - a);
  std::ofstream(dir / "s2" / "runs.csv") << cut;
  e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "s2", dir / "s3"}, out); });
  EXPECT_NE(e.find("run 4 (paper / phases / unsupervised / seed 4, shard 2/3 in"),
            std::string::npos)
      << e;
  fs::remove(dir / "s2" / "runs.csv");
  e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "s2", dir / "s3"}, out); });
  EXPECT_NE(e.find("4 runs missing"), std::string::npos) << e;
  std::ofstream(dir / "s2" / "runs.csv") << s2;

  // A shard of another campaign (other seeds), and one of the same split another way.
  fs::create_directories(dir / "other");
  const app::Campaign other =
      app::load_campaign(small_campaign(dir / "other", "[3, 4, 6]").string(), false, registry);
  app::run_campaign_shard(other, {2, 3}, registry, quiet(dir / "o2"));
  e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "o2", dir / "s3"}, out); });
  EXPECT_NE(e.find("is a shard of another campaign"), std::string::npos) << e;
  app::run_campaign_shard(c, {2, 2}, registry, quiet(dir / "half"));
  e = error_of([&] { app::merge_campaign_shards({dir / "s1", dir / "half"}, out); });
  EXPECT_NE(e.find("one campaign split two ways"), std::string::npos) << e;
  // A folder that is not a shard's.
  app::run_campaign(c, registry, quiet(dir / "whole"));
  e = error_of([&] { app::merge_campaign_shards({dir / "whole"}, out); });
  EXPECT_NE(e.find("not a shard's folder"), std::string::npos) << e;

  EXPECT_FALSE(fs::exists(out / "runs.csv"));  // nothing written while anything was wrong
  app::merge_campaign_shards({dir / "s3", dir / "s1", dir / "s2"}, out);
  EXPECT_EQ(read(out / "runs.csv"), read(dir / "whole" / "runs.csv"));
  fs::remove_all(dir);
}

// A manifest's counts are checked as whole numbers in range: 1e300 or -1 once reached a
// conversion past its range, or a loop over the count.
TEST(CampaignShards, AManifestCountThatIsNotAWholeNumberInRangeIsNamed) {
  const fs::path dir = temp_dir("manifest");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir, "[3]").string(), false, registry);
  app::run_campaign_shard(c, {1, 2}, registry, quiet(dir / "s1"));
  const fs::path manifest = dir / "s1" / "shard.json";
  ASSERT_TRUE(fs::exists(manifest));
  const std::string original = read(manifest);
  const std::string key = "\"runs_total\": ";
  const std::size_t at = original.find(key);
  ASSERT_NE(at, std::string::npos) << original;
  const std::size_t end = original.find_first_of(",\n}", at + key.size());
  for (const char* value : {"1e300", "-1", "2.5", "1099511627777"}) {
    std::string edited = original;
    edited.replace(at + key.size(), end - at - key.size(), value);
    std::ofstream(manifest, std::ios::trunc) << edited;
    const std::string e = error_of([&] { app::merge_campaign_shards({dir / "s1"}, dir / "out"); });
    EXPECT_NE(e.find("not a valid shard manifest: 'runs_total' must be a whole number"),
              std::string::npos)
        << value << ": " << e;
  }
  fs::remove_all(dir);
}

TEST(CampaignShards, AnInterruptedShardResumes) {
  const fs::path dir = temp_dir("resume");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign_shard(c, {2, 2}, registry, quiet(dir / "full"));
  const std::string full = read(dir / "full" / "runs.csv");

  // The journal of an attempt stopped after two of its six runs, the last line torn.
  std::istringstream in(full);
  std::string header, line, journal;
  std::getline(in, header);
  journal = header + ",wall_time_s\n";
  for (int i = 0; i < 2 && std::getline(in, line); ++i) journal += line + ",0.01\n";
  journal += "5,paper,pha";
  fs::create_directories(dir / "part");
  std::ofstream(dir / "part" / "journal.csv") << journal;
  app::CampaignOptions o = quiet(dir / "part");
  o.resume = true;
  const app::CampaignSummary s = app::run_campaign_shard(c, {2, 2}, registry, o);
  EXPECT_EQ(s.reused, 2u);
  EXPECT_EQ(s.ran, 4u);
  EXPECT_EQ(read(dir / "part" / "runs.csv"), full);

  // Resuming a shard from a whole campaign's folder keeps that shard's rows only.
  app::run_campaign(c, registry, quiet(dir / "whole"));
  const app::CampaignSummary w = app::run_campaign_shard(c, {1, 2}, registry, [&] {
    app::CampaignOptions r = quiet(dir / "whole");
    r.resume = true;
    return r;
  }());
  EXPECT_EQ(w.reused, 6u);
  EXPECT_EQ(w.ran, 0u);
  fs::remove_all(dir);
}

TEST(CampaignProcesses, WorkerProcessesGiveTheBytesOfThreads) {
  const fs::path dir = temp_dir("processes");
  const fs::path file = small_campaign(dir);
  const std::string exe = WAYGUIDE_BINARY;
  config::SpawnOptions quiet_stderr;
  quiet_stderr.stderr_file = dir / "log.txt";
  ASSERT_EQ(config::run_program({exe, "campaign", file.string(), "-j", "1", "--progress", "never",
                                 "--no-plots", "-o", (dir / "threads").string()},
                                quiet_stderr),
            0);
  ASSERT_EQ(
      config::run_program({exe, "campaign", file.string(), "-j", "3", "--parallel", "processes",
                           "--progress", "never", "--no-plots", "-o", (dir / "processes").string()},
                          quiet_stderr),
      0)
      << read(dir / "log.txt");
  EXPECT_NE(read(dir / "log.txt").find("3 worker processes"), std::string::npos);
  EXPECT_EQ(read(dir / "processes" / "runs.csv"), read(dir / "threads" / "runs.csv"));
  EXPECT_EQ(read(dir / "processes" / "trajectories" / "paper__noisy__agsmc__seed4.csv"),
            read(dir / "threads" / "trajectories" / "paper__noisy__agsmc__seed4.csv"));
  EXPECT_FALSE(fs::exists(dir / "processes" / ".workers"));
  EXPECT_FALSE(fs::exists(dir / "processes" / "shard.json"));

  // The CLI's merge joins the shards the CLI flew, and says what is missing.
  for (const char* k : {"1/2", "2/2"})
    ASSERT_EQ(config::run_program({exe, "campaign", file.string(), "--shard", k, "--progress",
                                   "never", "-o", (dir / (std::string("s") + k[0])).string()},
                                  quiet_stderr),
              0);
  EXPECT_EQ(config::run_program(
                {exe, "campaign", "merge", (dir / "s1").string(), "-o", (dir / "m").string()},
                quiet_stderr),
            1);
  EXPECT_NE(read(dir / "log.txt").find("no folder for shard 2/2"), std::string::npos);
  ASSERT_EQ(config::run_program({exe, "campaign", "merge", "--no-plots", (dir / "s1").string(),
                                 (dir / "s2").string(), "-o", (dir / "m").string()},
                                quiet_stderr),
            0);
  EXPECT_EQ(read(dir / "m" / "runs.csv"), read(dir / "threads" / "runs.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide
