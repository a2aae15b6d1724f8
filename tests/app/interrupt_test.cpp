// End-to-end faults of `wayguide run` and `plan`: a run killed at any point, or stopped by a full
// disk, leaves its folder as one run's results (the previous ones or the new ones, never a mix);
// SIGINT and SIGTERM stop a run cleanly with 130 and 143; bad text and foreign folders are errors
// before anything flies. These start the real binary (WAYGUIDE_BINARY) as a child process; the
// campaign's are in campaign_interrupt_test.cpp.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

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
using wayguide::testing::wait_for;
using wayguide::testing::wait_status;
using wayguide::testing::wait_until;

// Every file under `root` (hidden ones too), relative to it, with its bytes: two snapshots are
// equal when the folders hold the same files with the same contents.
// manifest.json records the command line, and so the folder it was given: that one argument
// becomes "DIR", and the time it was written is left out, so that two runs of one input into two
// folders compare equal.
std::string without_the_out_folder(const std::string& manifest) {
  nlohmann::json j = nlohmann::json::parse(manifest);
  j.erase("created");
  nlohmann::json& args = j.at("command_line");
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--out" || args[i] == "-o") args[i + 1] = "DIR";
  return j.dump(2);
}

std::map<fs::path, std::string> snapshot(const fs::path& root) {
  std::map<fs::path, std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const fs::path name = fs::relative(e.path(), root);
    const std::string text = read_file(e.path());
    files[name] = name == "manifest.json" ? without_the_out_folder(text) : text;
  }
  return files;
}

// The entries beside `target` whose names start with "." + its name: what a run into it left.
std::vector<std::string> left_beside(const fs::path& target) {
  std::vector<std::string> out;
  const std::string prefix = "." + target.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) == 0) out.push_back(name);
  }
  return out;
}

// Whether the run's staging folder (.NAME.partial.PID) exists beside `target`: the run writes.
// (Its lock file, .NAME.lock, comes first: the run holds the folder, but has not begun it.)
bool staging_beside(const fs::path& target) {
  for (const std::string& name : left_beside(target))
    if (name.find(".partial.") != std::string::npos) return true;
  return false;
}

// A write past `bytes` fails with EFBIG (SIGXFSZ ignored) instead of growing the file.
std::function<void()> file_size_limit(rlim_t bytes) {
  return [bytes] {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  };
}

std::vector<std::string> paper_run_args(const fs::path& out) {
  return {"run", "--no-plots", "--reproducible", "--out", out.string()};
}

// A CSV is whole when it has a header, ends with a newline and every row has the header's number
// of fields (a truncated write cuts a row short or leaves no final newline).
void expect_whole_csv(const fs::path& path) {
  const std::string text = read_file(path);
  ASSERT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path << " does not end with a full row";
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  const auto fields = [](const std::string& line) {
    return 1 + static_cast<long>(std::count(line.begin(), line.end(), ','));
  };
  const long columns = fields(header);
  std::string row;
  std::size_t line = 1;
  while (std::getline(in, row)) {
    ++line;
    EXPECT_EQ(fields(row), columns) << path << ":" << line << " is not a full row";
  }
}

void expect_whole_metrics(const fs::path& path) {
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(read_file(path))) << path << " does not parse";
  ASSERT_TRUE(j.is_object()) << path;
  EXPECT_TRUE(j.contains("status")) << path;
  EXPECT_TRUE(j.contains("rms_tracking_error_m")) << path;
}

// Every file `wayguide run` writes, for the paper scenario's laws: absent, or whole.
void expect_absent_or_whole(const fs::path& out) {
  for (const char* law : {"agsmc", "unsupervised"}) {
    const fs::path dir = out / law;
    if (fs::exists(dir / "metrics.json")) expect_whole_metrics(dir / "metrics.json");
    if (fs::exists(dir / "timeseries.csv")) expect_whole_csv(dir / "timeseries.csv");
  }
  for (const char* name : {"waypoints.csv", "summary.csv"}) {
    if (fs::exists(out / name)) expect_whole_csv(out / name);
  }
  if (fs::exists(out / "summary.md")) {
    const std::string md = read_file(out / "summary.md");
    ASSERT_FALSE(md.empty());
    EXPECT_EQ(md.back(), '\n');
  }
}

// Every regular file under `root`, relative to it, sorted; temporaries of a killed writer
// (NAME.tmp.PID) are not result files and are left out.
std::vector<fs::path> result_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    if (e.path().filename().string().find(".tmp.") != std::string::npos) continue;
    files.push_back(fs::relative(e.path(), root));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RunInterruption, KilledRunLeavesTheFolderAsOneRunsResults) {
  TempDir tmp("interrupt");
  // How long a whole run takes here sets the kill delays, so that they land before, among and
  // after the writes whatever the machine's speed (the test asserts nothing about time).
  const fs::path first = tmp.path() / "first";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_to_end(paper_run_args(first), tmp.path() / "first.log"), 0)
      << read_file(tmp.path() / "first.log");
  const double whole_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expect_absent_or_whole(first);
  ASSERT_TRUE(fs::exists(first / "agsmc" / "metrics.json"));
  const auto new_run = snapshot(first);
  // Another run's results: one law only, so a mix with the new run's files shows (an agsmc/
  // beside a summary without it).
  std::vector<std::string> other_args = paper_run_args(tmp.path() / "other");
  other_args.insert(other_args.end(), {"--guidance", "unsupervised"});
  ASSERT_EQ(run_to_end(other_args, tmp.path() / "other.log"), 0);
  const auto old_run = snapshot(tmp.path() / "other");
  ASSERT_NE(old_run, new_run);

  // Half of the kills write into an absent folder (absent or new after), half over the other
  // run's results (exactly those or exactly the new ones after).
  const double fractions[] = {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.9, 0.97};
  int killed = 0;
  for (std::size_t k = 0; k < std::size(fractions); ++k) {
    const fs::path out = tmp.path() / ("kill" + std::to_string(k));
    const bool over_old = k % 2 == 1;
    if (over_old) fs::copy(tmp.path() / "other", out, fs::copy_options::recursive);
    const pid_t pid = spawn(paper_run_args(out), tmp.path() / "kill.log");
    std::this_thread::sleep_for(std::chrono::duration<double>(fractions[k] * whole_s));
    ::kill(pid, SIGKILL);
    const int code = wait_for(pid);
    if (code == 128 + SIGKILL) ++killed;
    SCOPED_TRACE("kill at " + std::to_string(fractions[k]) + " of a run, exit " +
                 std::to_string(code));
    const auto after = snapshot(out);
    if (over_old) {
      EXPECT_TRUE(after == old_run || after == new_run) << out << " mixes two runs' files";
    } else {
      EXPECT_TRUE(!fs::exists(out) || after == new_run) << out << " holds part of a run";
    }
    // The next run into the folder clears what the killed one left beside it, and says so (its
    // staging folder; a lock file left by a kill is taken over silently, and removed at the end).
    const bool leftovers = staging_beside(out);
    ASSERT_EQ(run_to_end(paper_run_args(out), tmp.path() / "again.log"), 0)
        << read_file(tmp.path() / "again.log");
    EXPECT_TRUE(left_beside(out).empty());
    if (leftovers)
      EXPECT_NE(read_file(tmp.path() / "again.log").find("removed"), std::string::npos);
    EXPECT_EQ(snapshot(out), new_run);
  }
  // The kills must really have interrupted runs for the test to mean anything.
  EXPECT_GE(killed, 4);
}

TEST(RunReproducibility, PaperScenarioTwiceGivesIdenticalFiles) {
  TempDir tmp("repro");
  const fs::path a = tmp.path() / "a";
  const fs::path b = tmp.path() / "b";
  ASSERT_EQ(run_to_end(paper_run_args(a), tmp.path() / "a.log"), 0)
      << read_file(tmp.path() / "a.log");
  ASSERT_EQ(run_to_end(paper_run_args(b), tmp.path() / "b.log"), 0)
      << read_file(tmp.path() / "b.log");
  const std::vector<fs::path> files = result_files(a);
  ASSERT_EQ(files, result_files(b));
  // The files a paper run must produce are among them.
  for (const char* f : {"agsmc/metrics.json", "agsmc/timeseries.csv", "unsupervised/metrics.json",
                        "summary.csv", "summary.md"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), fs::path(f)), files.end()) << f;
  }
  const auto x_files = snapshot(a);
  const auto y_files = snapshot(b);
  for (const fs::path& f : files) {
    const std::string& x = x_files.at(f);
    const std::string& y = y_files.at(f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f << " differs between two runs of the same input";
  }
}

TEST(RunOutputFolder, UnwritableFolderIsAnErrorBeforeAnythingFlies) {
  TempDir tmp("unwritable");
  // A path through a regular file cannot be a folder, for root as well as for anyone.
  const fs::path blocker = tmp.path() / "not-a-folder";
  std::ofstream(blocker) << "x\n";
  const fs::path out = blocker / "results";
  const fs::path log = tmp.path() / "run.log";
  EXPECT_NE(run_to_end(paper_run_args(out), log), 0);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("not-a-folder"), std::string::npos) << err;  // names the folder
  EXPECT_EQ(err.find("[1/"), std::string::npos) << "a flight ran before the error: " << err;

  // A read-only folder, where permissions apply (not as root, who may write anywhere).
  if (::geteuid() != 0) {
    const fs::path ro = tmp.path() / "read-only";
    fs::create_directories(ro);
    ::chmod(ro.c_str(), 0555);
    EXPECT_NE(run_to_end(paper_run_args(ro / "results"), log), 0);
    const std::string err2 = read_file(log);
    EXPECT_NE(err2.find("read-only"), std::string::npos) << err2;
    EXPECT_EQ(err2.find("[1/"), std::string::npos) << err2;
    ::chmod(ro.c_str(), 0755);
  }
}

TEST(RunOutputFolder, FolderWithOtherFilesIsRefusedBeforeAnythingFlies) {
  TempDir tmp("foreign");
  const fs::path out = tmp.path() / "mine";
  fs::create_directories(out / "agsmc");
  std::ofstream(out / "notes.txt") << "my notes\n";
  const fs::path log = tmp.path() / "run.log";
  EXPECT_EQ(run_to_end(paper_run_args(out), log), 2);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("notes.txt"), std::string::npos) << err;  // says which entry
  EXPECT_EQ(err.find("[1/"), std::string::npos) << "a flight ran before the error: " << err;
  EXPECT_EQ(read_file(out / "notes.txt"), "my notes\n");
  EXPECT_TRUE(left_beside(out).empty());
}

TEST(RunOutputFolder, FailedWriteLeavesThePreviousResultsAndNoTemporaries) {
  TempDir tmp("fsize");
  std::vector<std::string> other_args = paper_run_args(tmp.path() / "out");
  other_args.insert(other_args.end(), {"--guidance", "unsupervised"});
  ASSERT_EQ(run_to_end(other_args, tmp.path() / "other.log"), 0);
  const auto old_run = snapshot(tmp.path() / "out");
  // A file size limit makes a write fail as a full disk does: at the first time series (any
  // limit below its size) or, without time series, at the first metrics.json (about 1 kB). The
  // limit holds for the log too, which must have room for the message.
  for (const bool timeseries : {true, false}) {
    for (const rlim_t limit : {rlim_t{512}, rlim_t{1000}}) {
      std::vector<std::string> args = paper_run_args(tmp.path() / "out");
      if (!timeseries) args.push_back("--no-timeseries");
      const fs::path log = tmp.path() / "run.log";
      EXPECT_EQ(run_to_end(args, log, file_size_limit(limit)), 1);
      const std::string err = read_file(log);
      EXPECT_NE(err.find("previous results are as they were"), std::string::npos) << err;
      EXPECT_EQ(snapshot(tmp.path() / "out"), old_run);
      EXPECT_TRUE(left_beside(tmp.path() / "out").empty());
    }
  }
}

// Mounts a tmpfs of about `bytes` at `at` in a mount namespace of this test process alone (it
// vanishes with the process); returns why not where that cannot be done (not root, say).
std::string mount_private_tmpfs(const fs::path& at, std::uintmax_t bytes) {
  fs::create_directories(at);
  if (::unshare(CLONE_NEWNS) != 0 ||
      ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
    return std::string("cannot make a mount namespace here: ") + std::strerror(errno);
  const std::string size = "size=" + std::to_string((bytes + 4095) / 4096 * 4096);
  if (::mount("tmpfs", at.c_str(), "tmpfs", 0, size.c_str()) != 0)
    return std::string("cannot mount a tmpfs here: ") + std::strerror(errno);
  return {};
}

// A folder that cannot be renamed (a mount point) is written in place under a marker: a run
// killed there leaves the marker, and the next run says that it replaces unfinished results.
TEST(RunOutputFolder, MountPointIsWrittenInPlaceUnderAMarker) {
  TempDir tmp("mountpoint");
  ASSERT_EQ(run_to_end(paper_run_args(tmp.path() / "new"), tmp.path() / "new.log"), 0);
  // The manifest records the command line, whose -o differs: every other file must match.
  auto new_run = snapshot(tmp.path() / "new");
  ASSERT_EQ(new_run.erase("manifest.json"), 1u);
  const fs::path disk = tmp.path() / "disk";
  const std::string why = mount_private_tmpfs(disk, std::uintmax_t{64} << 20);
  if (!why.empty()) GTEST_SKIP() << why;
  const fs::path marker = disk / ".wayguide-incomplete";
  const fs::path log = tmp.path() / "run.log";
  const pid_t pid = spawn(paper_run_args(disk), log);
  const bool marked = wait_until([&] { return fs::exists(marker); }, 30.0);
  ::kill(pid, SIGKILL);
  wait_for(pid);
  EXPECT_TRUE(marked) << read_file(log);
  const bool interrupted = fs::exists(marker);  // else it finished before the kill
  ASSERT_EQ(run_to_end(paper_run_args(disk), log), 0) << read_file(log);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("written in place"), std::string::npos) << err;
  if (interrupted) EXPECT_NE(err.find("did not finish"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(marker));
  auto in_place = snapshot(disk);
  EXPECT_EQ(in_place.erase("manifest.json"), 1u);
  EXPECT_EQ(in_place, new_run);
  ::umount2(disk.c_str(), MNT_DETACH);
}

// A real full disk: a small tmpfs (where this test may mount one: as root, else skipped) with
// room for the earlier results and one new time series, so that the run fails half-way, after
// agsmc/ is written and before unsupervised/ is.
TEST(RunOutputFolder, FullDiskHalfWayLeavesThePreviousResults) {
  TempDir tmp("fulldisk");
  const fs::path work = tmp.path() / "staging";
  std::vector<std::string> other_args = paper_run_args(work / "other");
  other_args.insert(other_args.end(), {"--guidance", "unsupervised"});
  ASSERT_EQ(run_to_end(other_args, tmp.path() / "other.log"), 0);
  std::uintmax_t old_bytes = 0;
  for (const auto& [name, text] : snapshot(work / "other")) old_bytes += text.size() + 4096;
  const std::uintmax_t series = fs::file_size(work / "other" / "unsupervised" / "timeseries.csv");

  const fs::path disk = tmp.path() / "disk";
  const std::string why = mount_private_tmpfs(disk, old_bytes + series + series / 2);
  if (!why.empty()) GTEST_SKIP() << why;
  fs::copy(work / "other", disk / "out", fs::copy_options::recursive);
  const auto old_run = snapshot(disk / "out");

  const fs::path log = tmp.path() / "run.log";
  EXPECT_EQ(run_to_end(paper_run_args(disk / "out"), log), 1);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("[1/2] agsmc"), std::string::npos) << "agsmc was to be written: " << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find("previous results are as they were"), std::string::npos) << err;
  EXPECT_EQ(snapshot(disk / "out"), old_run);
  EXPECT_TRUE(left_beside(disk / "out").empty());
  ::umount2(disk.c_str(), MNT_DETACH);
}

TEST(RunInput, NonUtf8NameIsAnErrorWithFileAndLineBeforeAnythingIsWritten) {
  TempDir tmp("utf8");
  std::string yaml = read_file(fs::path(WAYGUIDE_SOURCE_DIR) / "experiments/paper/scenario.yaml");
  const std::size_t at = yaml.find("\nname: paper");
  ASSERT_NE(at, std::string::npos);
  const long line = 2 + static_cast<long>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
  yaml.replace(at, 12, "\nname: \"caf\xe9\"");  // Latin-1, not UTF-8
  const fs::path file = tmp.path() / "latin1.yaml";
  std::ofstream(file, std::ios::binary) << yaml;
  const fs::path out = tmp.path() / "out";
  const fs::path log = tmp.path() / "run.log";
  EXPECT_EQ(run_to_end({"run", file.string(), "--no-plots", "--out", out.string()}, log), 2);
  const std::string err = read_file(log);
  EXPECT_NE(err.find(file.string() + ":" + std::to_string(line) + ": name: is not UTF-8"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("[1/"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

#ifdef WAYGUIDE_HAS_PLANNERS
TEST(PlanInput, NonUtf8PlaceNameOrBadInputCreatesNoFolder) {
  TempDir tmp("plan-utf8");
  std::string yaml = read_file(fs::path(WAYGUIDE_SOURCE_DIR) / "experiments/forest/scenario.yaml");
  const std::size_t at = yaml.find("{name: A,");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 9, "{name: \"A\xff\",");
  const fs::path file = tmp.path() / "forest.yaml";
  std::ofstream(file, std::ios::binary) << yaml;
  const fs::path out = tmp.path() / "out";
  const fs::path log = tmp.path() / "plan.log";
  EXPECT_EQ(run_to_end({"plan", file.string(), "--no-plots", "--out", out.string()}, log), 2);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("name: is not UTF-8"), std::string::npos) << err;
  EXPECT_NE(err.find(file.string() + ":"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // A scenario without places: an error, and still no folder.
  std::ofstream(tmp.path() / "empty.yaml") << "name: nothing\n";
  EXPECT_EQ(
      run_to_end(
          {"plan", (tmp.path() / "empty.yaml").string(), "--no-plots", "--out", out.string()}, log),
      2);
  EXPECT_FALSE(fs::exists(out));
}
#endif

TEST(RunSignals, SigintAndSigtermEndTheRunCleanlyWith130And143) {
  TempDir tmp("signals");
  std::vector<std::string> other_args = paper_run_args(tmp.path() / "other");
  other_args.insert(other_args.end(), {"--guidance", "unsupervised"});
  ASSERT_EQ(run_to_end(other_args, tmp.path() / "other.log"), 0);
  const auto old_run = snapshot(tmp.path() / "other");
  ASSERT_EQ(run_to_end(paper_run_args(tmp.path() / "new"), tmp.path() / "new.log"), 0);
  const auto new_run = snapshot(tmp.path() / "new");
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = tmp.path() / ("out" + std::to_string(sig));
    fs::copy(tmp.path() / "other", out, fs::copy_options::recursive);
    const fs::path log = tmp.path() / "sig.log";
    const pid_t pid = spawn(paper_run_args(out), log);
    // Once the run writes (its staging folder exists beside the target), stop it.
    const bool writing = wait_until([&] { return staging_beside(out); }, 30.0);
    ::kill(pid, sig);
    const int status = wait_status(pid);
    if (!writing) {
      ADD_FAILURE() << "the run never started writing: " << read_file(log);
      continue;
    }
    const std::string err = read_file(log);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      // The run finished before the signal came: then its results are whole and new.
      EXPECT_EQ(snapshot(out), new_run) << err;
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal, not by its handler: " << err;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    if (err.find("complete results") != std::string::npos) {
      // The signal came after the folder was renamed into place: whole and new, and said so.
      EXPECT_EQ(snapshot(out), new_run) << err;
      continue;
    }
    EXPECT_NE(err.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("nothing was written"), std::string::npos) << err;
    EXPECT_EQ(snapshot(out), old_run);
    const std::vector<std::string> left = left_beside(out);
    EXPECT_TRUE(left.empty()) << "left beside the folder: " << left.front() << "; " << err;
  }
}

}  // namespace
