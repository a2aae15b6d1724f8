// End-to-end faults of `wayguide run` (issue 7): a run killed mid-way leaves every result file
// whole or absent; the same input gives the same bytes; an unwritable output folder is an error
// before anything flies. These start the real binary (WAYGUIDE_BINARY) as a child process.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder under the system's temporary directory, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() / ("wayguide-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Starts `wayguide <args>` with its output to `log`; returns the child's pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(log.c_str(), "w", stderr);
    if (out == nullptr || std::freopen("/dev/null", "w", stdout) == nullptr) ::_exit(126);
    std::vector<char*> argv;
    std::string binary = WAYGUIDE_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for the child; returns its exit code, or 128 + signal when a signal ended it.
int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {}
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

int run_to_end(const std::vector<std::string>& args, const fs::path& log) {
  return wait_for(spawn(args, log));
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

TEST(RunInterruption, KilledRunLeavesEveryResultFileAbsentOrWhole) {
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

  // Half of the kills write into an empty folder (absent or new), half over a whole earlier
  // run's files (previous or new, never a mix within one file).
  const double fractions[] = {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.9, 0.97};
  int killed = 0;
  for (std::size_t k = 0; k < std::size(fractions); ++k) {
    const fs::path out = tmp.path() / ("kill" + std::to_string(k));
    if (k % 2 == 1) fs::copy(first, out, fs::copy_options::recursive);
    const pid_t pid = spawn(paper_run_args(out), tmp.path() / "kill.log");
    std::this_thread::sleep_for(std::chrono::duration<double>(fractions[k] * whole_s));
    ::kill(pid, SIGKILL);
    const int code = wait_for(pid);
    if (code == 128 + SIGKILL) ++killed;
    SCOPED_TRACE("kill at " + std::to_string(fractions[k]) + " of a run, exit " +
                 std::to_string(code));
    if (fs::exists(out)) expect_absent_or_whole(out);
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
  for (const fs::path& f : files) {
    const std::string x = read_file(a / f);
    const std::string y = read_file(b / f);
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

}  // namespace
