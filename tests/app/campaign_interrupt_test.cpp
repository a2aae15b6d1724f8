// End-to-end faults of `wayguide campaign`: SIGTERM stops it with whole journal lines and
// --resume goes on to the same rows; a killed campaign's temporaries are removed on resuming;
// threads that cannot start leave the campaign to fewer. These start the real binary
// (WAYGUIDE_BINARY) as a child process.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

using wayguide::testing::dead_pid;
using wayguide::testing::read_file;
using wayguide::testing::run_to_end;
using wayguide::testing::spawn;
using wayguide::testing::TempDir;
using wayguide::testing::temporaries_under;
using wayguide::testing::wait_status;
using wayguide::testing::wait_until;

#ifdef WAYGUIDE_HAS_CAMPAIGN
fs::path tiny_campaign(const fs::path& dir, int seeds) {
  const fs::path file = dir / "campaign.yaml";
  std::ofstream(file)
      << "name: tiny\n"
      << "scenarios: ["
      << (fs::path(WAYGUIDE_SOURCE_DIR) / "experiments/paper/scenario.yaml").string() << "]\n"
      << "methods: [unsupervised]\n"
      << "seeds: {first: 1, count: " << seeds << "}\n"
      << "settings:\n"
      << "  - name: short\n"
      << "    set: {simulation.duration: 3}\n";
  return file;
}

std::vector<std::string> campaign_args(const fs::path& file, const fs::path& out,
                                       const std::string& jobs) {
  return {"campaign", file.string(), "-j",    jobs,        "--progress",
          "never",    "--no-plots",  "--out", out.string()};
}

std::size_t lines_in(const fs::path& file) {
  const std::string text = read_file(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CampaignSignals, InterruptedCampaignSaysSoAndResumesToTheSameRows) {
  TempDir tmp("campaign-signal");
  const fs::path file = tiny_campaign(tmp.path(), 40);
  ASSERT_EQ(run_to_end(campaign_args(file, tmp.path() / "ref", "2"), tmp.path() / "ref.log"), 0)
      << read_file(tmp.path() / "ref.log");
  const fs::path out = tmp.path() / "out";
  const fs::path log = tmp.path() / "sig.log";
  const pid_t pid = spawn(campaign_args(file, out, "1"), log);
  // The header and two finished runs in the journal, then SIGTERM.
  const bool started = wait_until([&] { return lines_in(out / "journal.csv") >= 3; }, 60.0);
  ::kill(pid, SIGTERM);
  const int status = wait_status(pid);
  ASSERT_TRUE(started) << read_file(log);
  const std::string err = read_file(log);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal, not by its handler: " << err;
    EXPECT_EQ(WEXITSTATUS(status), 143) << err;
    EXPECT_NE(err.find("interrupted by SIGTERM"), std::string::npos) << err;
    EXPECT_NE(err.find("--resume"), std::string::npos) << err;
    EXPECT_TRUE(temporaries_under(out).empty());
    // Whole lines only: every line of the journal ends with a newline.
    const std::string journal = read_file(out / "journal.csv");
    ASSERT_FALSE(journal.empty());
    EXPECT_EQ(journal.back(), '\n');
  }
  std::vector<std::string> resume = campaign_args(file, out, "2");
  resume.push_back("--resume");
  ASSERT_EQ(run_to_end(resume, tmp.path() / "resume.log"), 0)
      << read_file(tmp.path() / "resume.log");
  EXPECT_EQ(read_file(out / "runs.csv"), read_file(tmp.path() / "ref" / "runs.csv"));
  EXPECT_TRUE(temporaries_under(out).empty());
}

TEST(CampaignResume, RemovesTheTemporariesOfAKilledCampaign) {
  TempDir tmp("campaign-stale");
  const fs::path file = tiny_campaign(tmp.path(), 2);
  const fs::path out = tmp.path() / "out";
  ASSERT_EQ(run_to_end(campaign_args(file, out, "1"), tmp.path() / "a.log"), 0);
  // What a campaign killed in its final phase leaves: a temporary of timing.csv (and of a
  // trajectory) under the pid of a process that is gone.
  const std::string pid = std::to_string(dead_pid());
  std::ofstream(out / ("timing.csv.tmp." + pid)) << "run,wall_time_s\n0,";
  ASSERT_TRUE(fs::is_directory(out / "trajectories"));
  std::ofstream(out / "trajectories" / ("x.csv.tmp." + pid)) << "t[s]\n";
  std::vector<std::string> resume = campaign_args(file, out, "1");
  resume.push_back("--resume");
  ASSERT_EQ(run_to_end(resume, tmp.path() / "b.log"), 0) << read_file(tmp.path() / "b.log");
  EXPECT_TRUE(temporaries_under(out).empty());
  EXPECT_NE(read_file(tmp.path() / "b.log").find("removed 2"), std::string::npos)
      << read_file(tmp.path() / "b.log");
}

// Threads that cannot be created (here: each would need a 1 GiB stack in a 1.5 GiB address
// space) are a warning, and the campaign goes on with the threads it has, to the same rows.
TEST(CampaignThreads, ThreadsThatCannotStartLeaveTheCampaignToFewer) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of shadow memory: it cannot start under "
                  "an address-space limit";
#endif
  TempDir tmp("campaign-threads");
  const fs::path file = tiny_campaign(tmp.path(), 6);
  ASSERT_EQ(run_to_end(campaign_args(file, tmp.path() / "ref", "1"), tmp.path() / "ref.log"), 0);
  const auto limited = [] {
    const rlimit stack{rlim_t{1} << 30, rlim_t{1} << 30};
    ::setrlimit(RLIMIT_STACK, &stack);
    const rlimit memory{rlim_t{3} << 29, rlim_t{3} << 29};
    ::setrlimit(RLIMIT_AS, &memory);
  };
  const fs::path log = tmp.path() / "j1000.log";
  ASSERT_EQ(run_to_end(campaign_args(file, tmp.path() / "out", "1000"), log, limited), 0)
      << read_file(log);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("could start only"), std::string::npos) << err;
  EXPECT_EQ(err.find("terminate"), std::string::npos) << err;
  EXPECT_EQ(read_file(tmp.path() / "out" / "runs.csv"), read_file(tmp.path() / "ref" / "runs.csv"));
}
#endif

}  // namespace
