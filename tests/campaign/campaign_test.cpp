// Campaigns: determinism across threads, resume, overrides, the report script's numbers and the
// quick mode of every shipped experiment.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "wayguide/app/campaign.hpp"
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
                     ("wayguide_campaign_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small campaign beside the paper scenario: two laws, two settings (one a sweep), two seeds,
// short flights.
fs::path small_campaign(const fs::path& dir) {
  const fs::path file = dir / "campaign.yaml";
  std::ofstream(file) << "name: small\n"
                      << "scenarios: [" << (kRepo / "experiments/paper/scenario.yaml").string()
                      << "]\n"
                      << "methods: [agsmc, super_twisting]\n"
                      << "seeds: [3, 4]\n"
                      << "settings:\n"
                      << "  - name: phases\n"
                      << "    set:\n"
                      << "      simulation.duration: 4\n"
                      << "      disturbances: [{type: sum_of_sines, random_phases: true,\n"
                      << "                      force: [{amplitude: 0.3, angular_frequency: 1}]}]\n"
                      << "  - sweep: {name: pole, path: reference.pole, values: [1, 2]}\n"
                      << "    set: {simulation.duration: 4}\n"
                      << "    measurement: {position_noise: 0.002, delay: 0.02}\n";
  return file;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    bool q = false;
    for (char c : line) {
      if (c == '"') q = !q;
      else if (c == ',' && !q) {
        f.push_back(cell);
        cell.clear();
      } else cell += c;
    }
    f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

app::CampaignOptions quiet(const fs::path& out, unsigned threads) {
  app::CampaignOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.progress = app::CampaignOptions::Progress::Never;
  return o;
}

TEST(Campaign, RunsCsvIsByteIdenticalForOneAndTwoThreads) {
  const fs::path dir = temp_dir("j");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  ASSERT_EQ(c.runs.size(), 3u * 2u * 2u);
  app::run_campaign(c, registry, quiet(dir / "j1", 1));
  app::run_campaign(c, registry, quiet(dir / "j2", 2));
  const std::string a = read(dir / "j1" / "runs.csv");
  EXPECT_EQ(a, read(dir / "j2" / "runs.csv"));
  EXPECT_EQ(read(dir / "j1" / "trajectories" / "paper__phases__agsmc__seed3.csv"),
            read(dir / "j2" / "trajectories" / "paper__phases__agsmc__seed3.csv"));
  const auto rows = csv_rows(a);
  ASSERT_EQ(rows.size(), 13u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i][0], std::to_string(i - 1));
  EXPECT_FALSE(fs::exists(dir / "j1" / "journal.csv"));
  EXPECT_TRUE(fs::exists(dir / "j1" / "timing.csv"));
  fs::remove_all(dir);
}

TEST(Campaign, SeedsAndSettingsChangeTheResult) {
  const fs::path dir = temp_dir("vary");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign(c, registry, quiet(dir / "o", 2));
  const auto rows = csv_rows(read(dir / "o" / "runs.csv"));
  const std::size_t rms = 11;  // rms_tracking_error_m
  ASSERT_EQ(rows[0][rms], "rms_tracking_error_m");
  EXPECT_NE(rows[1][rms], rows[2][rms]);  // seed 3 vs 4: other phases
  EXPECT_NE(rows[5][rms], rows[9][rms]);  // pole 1 vs pole 2
  EXPECT_EQ(rows[5][2], "pole=1");
  EXPECT_EQ(rows[5][3], "reference.pole");
  EXPECT_EQ(rows[5][4], "1");
  fs::remove_all(dir);
}

TEST(Campaign, ResumeKeepsFinishedRunsAndRedoesTheRest) {
  const fs::path dir = temp_dir("resume");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign(c, registry, quiet(dir / "full", 1));
  const std::string full = read(dir / "full" / "runs.csv");

  // An interrupted attempt: a journal with five finished runs, the last line torn.
  const fs::path part = dir / "part";
  fs::create_directories(part);
  const auto rows = csv_rows(full);
  std::istringstream in(full);
  std::string line, journal;
  std::getline(in, line);
  journal = line + ",wall_time_s\n";
  for (int i = 0; i < 5 && std::getline(in, line); ++i) journal += line + ",0.01\n";
  journal += "6,paper,pho";  // torn
  std::ofstream(part / "journal.csv") << journal;

  app::CampaignOptions o = quiet(part, 2);
  o.resume = true;
  const app::CampaignSummary s = app::run_campaign(c, registry, o);
  EXPECT_EQ(s.reused, 5u);
  EXPECT_EQ(s.ran, c.runs.size() - 5);
  EXPECT_EQ(read(part / "runs.csv"), full);

  // A changed configuration invalidates the rows it touches.
  std::string edited = read(dir / "campaign.yaml");
  edited.replace(edited.find("values: [1, 2]"), 14, "values: [1, 3]");
  std::ofstream(dir / "campaign.yaml") << edited;
  const app::Campaign c2 = app::load_campaign((dir / "campaign.yaml").string(), false, registry);
  const app::CampaignSummary s2 = app::run_campaign(c2, registry, o);
  EXPECT_EQ(s2.reused, 8u);  // the 'phases' and 'pole=1' rows
  EXPECT_EQ(s2.ran, 4u);
  fs::remove_all(dir);
}

TEST(Campaign, ResumeFindsFieldsByColumnNameAndSkipsAFileWithOtherColumns) {
  const fs::path dir = temp_dir("columns");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign(c, registry, quiet(dir / "full", 1));
  const std::string full = read(dir / "full" / "runs.csv");

  // The same rows under a header of another version (status and guidance swapped): no field can
  // be trusted at its position, so nothing is kept and every run is flown again.
  const fs::path other = dir / "other";
  fs::create_directories(other);
  std::string swapped = full;
  const std::string header = full.substr(0, full.find('\n'));
  std::string renamed = header;
  ASSERT_NE(renamed.find(",guidance,"), std::string::npos) << header;
  ASSERT_NE(renamed.find(",status,"), std::string::npos) << header;
  renamed.replace(renamed.find(",guidance,"), 10, ",STATUS,");
  renamed.replace(renamed.find(",status,"), 8, ",guidance,");
  renamed.replace(renamed.find(",STATUS,"), 8, ",status,");
  swapped.replace(0, header.size(), renamed);
  std::ofstream(other / "runs.csv") << swapped;
  app::CampaignOptions o = quiet(other, 2);
  o.resume = true;
  const app::CampaignSummary s = app::run_campaign(c, registry, o);
  EXPECT_EQ(s.reused, 0u);
  EXPECT_EQ(s.ran, c.runs.size());
  EXPECT_EQ(read(other / "runs.csv"), full);

  // Under this version's header the rows are kept.
  const app::CampaignSummary again = app::run_campaign(c, registry, o);
  EXPECT_EQ(again.reused, c.runs.size());
  EXPECT_EQ(read(other / "runs.csv"), full);
  fs::remove_all(dir);
}

TEST(Campaign, ReportsProgressThroughItsCallbackAndEndsWithTheFinalReport) {
  const fs::path dir = temp_dir("progress");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  const std::size_t n = c.runs.size();
  std::vector<app::CampaignProgress> reports;
  app::CampaignOptions o = quiet(dir / "o", 2);
  o.progress = app::CampaignOptions::Progress::Always;
  o.on_progress = [&reports](const app::CampaignProgress& p) { reports.push_back(p); };
  const app::CampaignSummary s = app::run_campaign(c, registry, o);
  ASSERT_FALSE(reports.empty());
  for (std::size_t i = 0; i + 1 < reports.size(); ++i) {
    EXPECT_FALSE(reports[i].final);
    EXPECT_EQ(reports[i].total, n);
    EXPECT_LE(reports[i].done, n);
  }
  EXPECT_TRUE(reports.back().final);
  EXPECT_EQ(reports.back().done, n);
  EXPECT_EQ(reports.back().total, n);
  EXPECT_EQ(reports.back().failed, s.failed);
  EXPECT_EQ(reports.back().left_s, 0.0);
  // Never: the callback is not called. Runs kept by --resume count as done.
  reports.clear();
  o.resume = true;
  o.progress = app::CampaignOptions::Progress::Never;
  app::run_campaign(c, registry, o);
  EXPECT_TRUE(reports.empty());
  o.progress = app::CampaignOptions::Progress::Auto;
  app::run_campaign(c, registry, o);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_TRUE(reports[0].final);
  EXPECT_EQ(reports[0].done, n);
}

TEST(Campaign, ABadOverrideNamesTheSettingAndThePath) {
  const fs::path dir = temp_dir("bad");
  std::ofstream(dir / "c.yaml") << "scenarios: ["
                                << (kRepo / "experiments/paper/scenario.yaml").string() << "]\n"
                                << "methods: [agsmc]\n"
                                << "settings:\n  - name: oops\n    set: {reference.pole.x: 2}\n";
  try {
    app::load_campaign((dir / "c.yaml").string(), false, cli::make_registry());
    FAIL() << "no exception";
  } catch (const config::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("oops"), std::string::npos) << msg;
    EXPECT_NE(msg.find("reference.pole.x"), std::string::npos) << msg;
  }
  std::ofstream(dir / "c.yaml") << "scenarios: ["
                                << (kRepo / "experiments/paper/scenario.yaml").string() << "]\n"
                                << "methods: [agsmc, nonesuch]\n";
  EXPECT_THROW(app::load_campaign((dir / "c.yaml").string(), false, cli::make_registry()),
               config::ConfigError);
  std::ofstream(dir / "c.yaml")
      << "scenarios: [" << (kRepo / "experiments/paper/scenario.yaml").string() << "]\n"
      << "methods: [agsmc]\nsettings:\n  - name: neg\n    set: {reference.pole: -1}\n";
  EXPECT_THROW(app::load_campaign((dir / "c.yaml").string(), false, cli::make_registry()),
               config::ConfigError);
  fs::remove_all(dir);
}

TEST(CampaignReport, TablesRecomputedFromTheCsvMatchIt) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path dir = temp_dir("report");
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(small_campaign(dir).string(), false, registry);
  app::run_campaign(c, registry, quiet(dir / "o", 2));
  config::SpawnOptions quiet_stderr;
  quiet_stderr.stderr_file = "/dev/null";
  ASSERT_EQ(config::run_program({"/usr/bin/python3", (kRepo / "tools/campaign_report.py").string(),
                                 (dir / "o").string(), "--no-figures"},
                                quiet_stderr),
            0);

  // Recompute here, from runs.csv, what the script reports.
  const auto runs = csv_rows(read(dir / "o" / "runs.csv"));
  std::map<std::pair<std::string, std::string>, std::vector<double>> rms;
  std::map<std::pair<std::string, std::string>, int> completed, count;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const auto key = std::make_pair(runs[i][2], runs[i][5]);
    rms[key].push_back(std::stod(runs[i][11]));
    completed[key] += runs[i][7] == "completed";
    ++count[key];
  }
  const auto summary = csv_rows(read(dir / "o" / "report" / "summary.csv"));
  ASSERT_EQ(summary.size(), 1u + rms.size());
  std::map<std::string, std::size_t> col;
  for (std::size_t j = 0; j < summary[0].size(); ++j) col[summary[0][j]] = j;
  for (std::size_t i = 1; i < summary.size(); ++i) {
    const auto key = std::make_pair(summary[i][col["setting"]], summary[i][col["guidance"]]);
    const std::vector<double>& v = rms.at(key);
    double mean = 0, worst = 0;
    for (double x : v) {
      mean += x / v.size();
      worst = std::max(worst, x);
    }
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean) / (v.size() - 1);
    EXPECT_NEAR(std::stod(summary[i][col["rms_tracking_error_m_mean"]]), mean, 1e-12 * mean);
    EXPECT_NEAR(std::stod(summary[i][col["rms_tracking_error_m_std"]]), std::sqrt(var),
                1e-9 * mean);
    EXPECT_EQ(std::stod(summary[i][col["rms_tracking_error_m_worst"]]), worst);
    EXPECT_DOUBLE_EQ(std::stod(summary[i][col["success_rate"]]),
                     static_cast<double>(completed[key]) / count[key]);
  }
  // The Markdown and LaTeX tables carry one row per (setting, method).
  const std::string md = read(dir / "o" / "report" / "tables.md");
  EXPECT_NE(md.find("| `super_twisting` |"), std::string::npos);
  EXPECT_NE(read(dir / "o" / "report" / "tables.tex").find("\\toprule"), std::string::npos);
  fs::remove_all(dir);
}

class ShippedExperiment : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedExperiment, QuickModeRunsEveryRowWithoutError) {
  const fs::path file = kRepo / "experiments" / GetParam() / "campaign.yaml";
  ASSERT_TRUE(fs::exists(file)) << file;
  if (GetParam() != "paper")  // experiments/paper/ is the lead's, README included
    ASSERT_TRUE(fs::exists(kRepo / "experiments" / GetParam() / "README.md")) << GetParam();
  const auto registry = cli::make_registry();
  const app::Campaign c = app::load_campaign(file.string(), true, registry);
  const fs::path dir = temp_dir("quick_" + GetParam());
  const app::CampaignSummary s = app::run_campaign(c, registry, quiet(dir, 2));
  EXPECT_EQ(s.total, c.runs.size());
  const auto rows = csv_rows(read(dir / "runs.csv"));
  ASSERT_EQ(rows.size(), c.runs.size() + 1);
  std::size_t completed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_NE(rows[i][7], "error") << rows[i].back();
    completed += rows[i][7] == "completed";
  }
  // Quick mode shortens the mission with the clock, so that a quick run can complete.
  EXPECT_GT(completed, 0u) << GetParam() << ": no quick run completed";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Experiments, ShippedExperiment,
                         ::testing::Values("paper", "comparison", "robustness", "tuning",
                                           "global_term", "envelope"));

}  // namespace
}  // namespace wayguide
