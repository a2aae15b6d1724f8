// The loop the paper's premise asks for, from the command line, on the mission's own log: fly
// the paper scenario with sensor noise, identify on that flight's timeseries.csv (what the
// guidance saw), fly again on the identified model with κ(0) from ρ̂. The heading setpoint holds
// π/6, so the heading is not identified: the guidance keeps its nominal gains there, with a
// warning. (The flight itself does not complete: the mission's log is closed-loop data, and its
// x gains come out biased low; docs/identification.md, "Identify and fly on the mission's log".)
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

TEST(IdentifyAndFly, TheMissionsOwnNoisyLogGivesAModelWithTheHeadingAtNominalGains) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_identify_and_fly_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "noisy.yaml") << paper_scenario("name: noisy\nseed: 1\n", "");
  ASSERT_EQ(run_cli({"run", (dir / "noisy.yaml").string(), "--out", (dir / "run").string(),
                     "--no-plots"}),
            0);

  std::string err;
  ASSERT_EQ(
      run_cli({"identify", (dir / "run" / "agsmc" / "timeseries.csv").string(), "--model", "paper",
               "--disturbance-cutoff", "0.5", "--no-plots", "--out", (dir / "ident").string()},
              &err),
      0)
      << err;
  const std::string model = read(dir / "ident" / "model.yaml");
  // The heading setpoint holds π/6 (the AGSMC's ψ̄ barely moves): not identified, said why.
  EXPECT_NE(model.find("  heading:\n    identified: false\n    reason: "), std::string::npos)
      << model;
  EXPECT_NE(model.find("identified_channels: [x, y, z]"), std::string::npos) << model;
  // ρ̂ within a factor 2 of the effective truth, max ‖d‖ = 0.167 (docs/identification.md).
  const double rho = number_after(model, "\nrho: ");
  std::cout << "rho^ on the mission's own log: " << rho << "\n";
  EXPECT_GT(rho, 0.167 / 2.0);
  EXPECT_LT(rho, 0.167 * 2.0);

  // The model as the guidance reads it: heading at the nominal gains, with a warning.
  const scenario::IdentifiedModel m =
      scenario::load_model_file((dir / "ident" / "model.yaml").string());
  EXPECT_FALSE(m.identified[3]);
  EXPECT_DOUBLE_EQ(m.gains.stiffness[3], 3.0);
  EXPECT_LT(m.channel_rho[3], 0.0);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("channel heading was not identified"), std::string::npos);

  std::ofstream(dir / "ident.yaml") << paper_scenario(
      "name: identified\nseed: 1001\nguidance_model: {from_file: ident/model.yaml}\n",
      "kappa0_from_rho: {margin: 1.0}");
  // The flight runs (exit 1 when it does not complete every waypoint, 0 when it does): on this
  // closed-loop log the fit is biased and the flight is not asserted to complete.
  const int code = run_cli(
      {"run", (dir / "ident.yaml").string(), "--out", (dir / "run2").string(), "--no-plots"}, &err);
  EXPECT_TRUE(code == 0 || code == 1) << err;
  EXPECT_NE(err.find("warning: "), std::string::npos) << err;
  EXPECT_NE(err.find("channel heading was not identified"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(dir / "run2" / "agsmc" / "metrics.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::estimators
