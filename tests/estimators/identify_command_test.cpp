// `wayguide identify` as a user runs it: a model on success, nothing on failure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <signal.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "identify_cli.hpp"
#include "six_dof_flight.hpp"

namespace wayguide::estimators {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(IdentifyCommand, WritesModelAndFiguresFromAWayguideLog) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_identify_cmd_ok_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // What is checked is the files and the structure table, not the gains: a 15 s flight (12 s
  // identified and validated) tries every structure as a long one does, at a third of the cost
  // (the test took 7 minutes under the sanitizers on 30 s).
  testing::ExcitationFlight f;
  f.duration = 15.0;
  f.paper_disturbance = false;
  std::ofstream(dir / "timeseries.csv") << testing::excitation_flight_csv(f);
  const int rc = run_cli({"identify", (dir / "timeseries.csv").string(), "--window", "3,15",
                          "--no-motion-detect", "-q", "--out", (dir / "out").string()});
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "model.yaml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "validation.csv"));
  // --model auto (the default): every structure tried, one row each, then the paper structure
  // with one to three disturbance lines; exactly one chosen, and the one model.yaml holds.
  {
    std::ifstream in(dir / "out" / "structures.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("structure,disturbance_sinusoids,chosen,fitted,", 0), 0u) << line;
    int rows = 0;
    int chosen = 0;
    std::string chosen_name;
    while (std::getline(in, line)) {
      ++rows;
      const auto comma = line.find(',');
      const auto lines_end = line.find(',', comma + 1);
      EXPECT_EQ(line.substr(comma + 1, lines_end - comma - 1),
                std::to_string(std::max(0, rows - 12)))
          << line;
      if (line.compare(lines_end, 3, ",1,") == 0) {
        ++chosen;
        chosen_name = line.substr(0, comma);
      }
    }
    EXPECT_EQ(rows, 15);
    EXPECT_EQ(chosen, 1);
    std::ifstream model(dir / "out" / "model.yaml");
    std::stringstream text;
    text << model.rdbuf();
    const std::string structure = chosen_name.substr(0, chosen_name.find('+'));
    EXPECT_NE(text.str().find("structure: " + structure + "\n"), std::string::npos)
        << chosen_name << "\n"
        << text.str();
    EXPECT_NE(text.str().find(std::string("delay: ") +
                              (chosen_name.find("+delay") != std::string::npos ? "true" : "false")),
              std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "out" / "structures.units.json"));
  }
  // --delay and --lag choose within a named structure; with auto they are an error.
  EXPECT_NE(run_cli({"identify", (dir / "timeseries.csv").string(), "--lag", "-q", "--out",
                     (dir / "lag").string()}),
            0);
  EXPECT_FALSE(fs::exists(dir / "lag" / "model.yaml"));
  // tools/plot_identify.py's figures, where matplotlib is there to draw them.
  if (fs::exists("/usr/bin/python3") &&
      std::system("/usr/bin/python3 -c 'import matplotlib' 2> /dev/null") == 0) {
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "tracking_error.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "position.pdf"));
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "disturbance.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "disturbance_spectrum.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "structures.png"));
  }
  fs::remove_all(dir);
}

TEST(IdentifyCommand, FailedFitWritesNoModel) {
  const fs::path out =
      fs::temp_directory_path() / ("wayguide_identify_cmd_fail_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // Two seconds of NanoBench: too short to identify from.
  const int rc = run_cli(
      {"identify", std::string(WAYGUIDE_TEST_DATA_DIR) + "/nanobench/pid_aligned_excerpt.csv",
       "--format", "nanobench", "--out", out.string()});
  EXPECT_NE(rc, 0);
  EXPECT_FALSE(fs::exists(out / "model.yaml"));
}

// A log whose header holds terminal escapes and bytes that are not UTF-8: the error quotes the
// header, escaped, so that printing it cannot drive the user's terminal.
TEST(IdentifyCommand, AHostileHeaderIsQuotedEscaped) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_identify_cmd_hostile_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log.csv";
  std::ofstream(log) << "t,\x1b]0;owned\x07x\x9b\xff,r_y\n0,1,2\n";
  std::string err;
  const int rc =
      run_cli({"identify", log.string(), "--no-plots", "--out", (dir / "out").string()}, &err);
  EXPECT_EQ(rc, 2) << err;
  EXPECT_EQ(err.find('\x1b'), std::string::npos) << err;
  EXPECT_EQ(err.find('\x07'), std::string::npos) << err;
  EXPECT_NE(err.find("the header has: t, \\x1B]0;owned\\x07x\\x9B\\xFF, r_y"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir / "out" / "model.yaml"));
  fs::remove_all(dir);
}

// A full disk while the outputs are written (a file size limit on this process: writes past it
// fail as on a full disk): nothing changes, no temporary stays, and the message says so.
TEST(IdentifyCommand, FullDiskWritesNothingAndLeavesNoTemporaries) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_identify_cmd_full_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  testing::ExcitationFlight f;
  f.duration = 30.0;
  f.paper_disturbance = false;
  std::ofstream(dir / "timeseries.csv") << testing::excitation_flight_csv(f);
  const auto identify = [&dir](const std::string& out) {
    return run_cli({"identify", (dir / "timeseries.csv").string(), "--window", "3,30",
                    "--no-motion-detect", "--model", "paper", "--disturbance-sinusoids", "0", "-q",
                    "--out", (dir / out).string()});
  };
  ASSERT_EQ(identify("ok"), 0);
  const std::uintmax_t model_size = fs::file_size(dir / "ok" / "model.yaml");
  std::uintmax_t largest = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "ok"))
    if (e.is_regular_file()) largest = std::max(largest, e.file_size());
  ASSERT_GT(largest, model_size);  // model.yaml fits, another file does not

  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit limited = saved;
  limited.rlim_cur = static_cast<rlim_t>(model_size + 1);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const std::string earlier_model = read_text(dir / "ok" / "model.yaml");
  ::testing::internal::CaptureStderr();
  const int rc = identify("out");
  const int over_earlier = identify("ok");  // over an earlier identification: left as it was
  const std::string err = ::testing::internal::GetCapturedStderr();
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, old_handler);

  EXPECT_NE(rc, 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "model.yaml"));
  EXPECT_NE(err.find("nothing was written to"), std::string::npos) << err;
  EXPECT_NE(over_earlier, 0);
  EXPECT_EQ(read_text(dir / "ok" / "model.yaml"), earlier_model);
  // The outputs went into a staging folder beside the target: nothing of it is left.
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find(".partial."), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
