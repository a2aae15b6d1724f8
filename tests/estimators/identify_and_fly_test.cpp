// The loop the paper's premise asks for, from the command line, on the mission's own log: fly
// the paper scenario with sensor noise, identify on that flight's timeseries.csv (what the
// guidance saw), fly again on the identified model with κ(0) from ρ̂. The log is closed-loop
// data: the AGSMC's command cancels the disturbance, so the gains fitted alone come out biased,
// and the fit estimates the disturbance with them: the default chooses how many lines
// (docs/identification.md, "Identify and fly on the mission's own log").
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "wayguide/scenario/model_file.hpp"

namespace wayguide::estimators {
namespace {

namespace fs = std::filesystem;

int run_cli(const std::vector<std::string>& args, std::string* err = nullptr) {
  CLI::App app("wayguide");
  static const cli::Plugins plugins = cli::make_plugins();  // outlives the parse
  cli::add_run_command(app, plugins);
  cli::add_identify_command(app, plugins);
  std::vector<std::string> argv = args;
  std::reverse(argv.begin(), argv.end());  // CLI11 takes a reversed vector
  ::testing::internal::CaptureStderr();
  int rc = 0;
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    rc = e.get_exit_code();
  }
  const std::string e = ::testing::internal::GetCapturedStderr();
  if (err != nullptr) *err = e;
  return rc;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper scenario (its waypoints, disturbance and AGSMC defaults) with `extra` at the end.
std::string paper_scenario(const std::string& head, const std::string& agsmc_kappa) {
  return head +
         "waypoints:\n  list:\n    - [0, 0, 1, pi/6]\n    - [0, 1, 1, pi/6]\n"
         "    - [1, 1, 1, pi/6]\n    - [1, 0, 1, pi/6]\n    - [1, 0, 0, pi/6]\n"
         "disturbances:\n  - type: sinusoid\n    force: {amplitude: [0.2, 0.2, 0.2], "
         "angular_frequency: [1, 1, 1], phase: [0, 0, 0]}\n    torque: {amplitude: [0.01, 0.01, "
         "0.01], angular_frequency: [2, 2, 2], phase: [0, 0, 0]}\n"
         "measurement: {position_noise: 0.01, velocity_noise: 0.02, heading_noise: 0.01, "
         "heading_rate_noise: 0.02}\n"
         "guidance:\n  laws: [agsmc]\n  agsmc: {" +
         agsmc_kappa + "}\n";
}

double number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size()));
}

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The log's identification with `extra` options.
std::vector<std::string> identify_args(const fs::path& dir, const std::string& out,
                                       const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"identify", (dir / "run" / "agsmc" / "timeseries.csv").string(),
                                   "--no-plots", "--out", (dir / out).string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(IdentifyAndFly, TheMissionsOwnNoisyLogGivesAModelThatCompletesTheMission) {
  const fs::path dir = fresh_directory("wayguide_identify_and_fly");
  std::ofstream(dir / "noisy.yaml") << paper_scenario("name: noisy\nseed: 1\n", "");
  ASSERT_EQ(run_cli({"run", (dir / "noisy.yaml").string(), "--out", (dir / "run").string(),
                     "--no-plots"}),
            0);

  // The gains alone: the x stiffness comes out near a third of what an excitation flight gives
  // (3.13, docs/identification.md), because the command holds the cancelled disturbance.
  std::string err;
  ASSERT_EQ(
      run_cli(identify_args(dir, "alone", {"--model", "paper", "--disturbance-sinusoids", "0"}),
              &err),
      0)
      << err;
  const scenario::IdentifiedModel alone =
      scenario::load_model_file((dir / "alone" / "model.yaml").string());
  EXPECT_LT(alone.gains.stiffness[0], 1.5);

  // The defaults, nothing else: the structure and the disturbance model's lines are chosen on the
  // validation part, where the lines, continued in time, predict the tracking error.
  ASSERT_EQ(run_cli(identify_args(dir, "ident"), &err), 0) << err;
  // structures.csv: structure, disturbance_sinusoids, chosen, fitted, identified_channels, ...
  std::istringstream table(read(dir / "ident" / "structures.csv"));
  std::string line;
  std::string chosen;
  while (std::getline(table, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() > 4 && cells[2] == "1") chosen = cells[0] + "," + cells[1] + "," + cells[4];
  }
  EXPECT_EQ(chosen, "paper,2,4");  // two lines, every channel
  const std::string model = read(dir / "ident" / "model.yaml");
  // Every channel, the heading too: its setpoint barely moves (it holds π/6), which left the
  // gains alone undetermined, but it holds the image of the yaw torque the guidance rejects.
  EXPECT_NE(model.find("identified_channels: [x, y, z, heading]"), std::string::npos) << model;
  EXPECT_NE(model.find("    disturbance_model:  # fitted with the gains"), std::string::npos)
      << model;
  // ρ̂ within a factor 2 of the effective truth, max ‖d‖ = 0.167 (docs/identification.md).
  const double rho = number_after(model, "\nrho: ");
  std::cout << "rho^ on the mission's own log: " << rho << "\n";
  EXPECT_GT(rho, 0.167 / 2.0);
  EXPECT_LT(rho, 0.167 * 2.0);

  // The model as the guidance reads it: every channel near the excitation flight's gains (3.13,
  // 3.28, 3.09, 3.08), each bound within a factor 2 of its channel's effective truth (0.110,
  // 0.110, 0.067, 0.114; docs/identification.md, "The effective truth").
  const scenario::IdentifiedModel m =
      scenario::load_model_file((dir / "ident" / "model.yaml").string());
  const double truth[4] = {0.110, 0.110, 0.067, 0.114};
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(c);
    EXPECT_TRUE(m.identified[c]);
    EXPECT_GT(m.gains.stiffness[c], 2.0);
    EXPECT_LT(m.gains.stiffness[c], 4.5);
    EXPECT_GT(m.channel_rho[c], truth[c] / 2.0);
    EXPECT_LT(m.channel_rho[c], truth[c] * 2.0);
  }
  for (const std::string& w : m.warnings) {
    EXPECT_NE(w.find("is not white"), std::string::npos) << w;  // the only warning allowed
  }

  std::ofstream(dir / "ident.yaml") << paper_scenario(
      "name: identified\nseed: 1001\nguidance_model: {from_file: ident/model.yaml}\n",
      "kappa0_from_rho: {margin: 1.0}");
  // Exit 0: every waypoint reached, no divergence.
  ASSERT_EQ(run_cli({"run", (dir / "ident.yaml").string(), "--out", (dir / "run2").string(),
                     "--no-plots"},
                    &err),
            0)
      << err;
  const std::string metrics = read(dir / "run2" / "agsmc" / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"completed\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"reason\": \"every waypoint reached\""), std::string::npos) << metrics;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
