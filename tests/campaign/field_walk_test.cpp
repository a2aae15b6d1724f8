// Every numeric parameter at its extremes: each field of every field list (the tables that
// docs/scenarios.md and docs/mpc.md are generated from), and the keys still read by hand, is set
// in turn to 0, -0, ±1e-300, ±1e300, NaN and ±inf in the paper scenario. Each value must be
// refused with a ConfigError naming the key, or give a flight whose every written number is
// finite. Anything else (std::bad_alloc, another exception, a signal, a NaN in a file) fails.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/yaml_path.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/field_tables.hpp"
#include "wayguide/scenario/scenario.hpp"
#if __has_include("wayguide/mpc/register.hpp")
#include "wayguide/mpc/register.hpp"
#define WAYGUIDE_WALK_MPC 1
#endif

namespace wayguide {
namespace {

// One field to walk: where it is in the scenario, how many entries it has (1 for a number), the
// law that flies it, and the disturbance term it belongs to (empty: the scenario's own).
struct WalkedField {
  std::string path;
  int entries = 1;
  std::string law = "agsmc";
  std::string disturbance;                   // a `disturbances[0]` mapping (YAML) the path lies in
  std::pair<std::string, std::string> also;  // another key the field needs set (path, YAML)
};

const std::vector<std::string> kExtremes = {"0",      "-0",  "1e-300", "-1e-300", "1e300",
                                            "-1e300", "nan", "inf",    "-inf"};

// The fields of a table. Scenario sections carry their path; a disturbance term's table
// (`sinusoid.force`, `dryden`, ...) is relative to its entry of the disturbance list.
void add_table(std::vector<WalkedField>& out, const std::string& section,
               const std::vector<config::FieldRow>& rows) {
  const std::string type = section.substr(0, section.find('.'));
  const bool is_disturbance =
      type == "sinusoid" || type == "sum_of_sines" || type == "random_walk" || type == "dryden";
  for (const config::FieldRow& row : rows) {
    if (row.rule.find(" or ") != std::string::npos) continue;  // a choice
    if (row.default_value == "true" || row.default_value == "false") continue;
    WalkedField f;
    f.path = row.key;
    if (!row.default_value.empty() && row.default_value.front() == '[')
      f.entries = static_cast<int>(YAML::Load(row.default_value).size());
    if (is_disturbance) {
      f.disturbance = "{type: " + type + "}";
      if (type == "sum_of_sines") {
        f.disturbance = "{type: sum_of_sines, force: [{amplitude: [0.1, 0, 0], frequency: 1}]}";
        f.path.replace(f.path.find("[]"), 2, ".0");
      }
      f.path = "disturbances.0." + f.path;
    } else if (f.path.rfind("guidance.", 0) == 0) {
      const std::string rest = f.path.substr(9);
      f.law = rest.substr(0, rest.find('.'));
    }
    out.push_back(f);
  }
}

std::vector<WalkedField> walked_fields() {
  std::vector<WalkedField> out;
  for (const auto& [section, rows] : scenario::scenario_field_tables())
    add_table(out, section, rows);
#ifdef WAYGUIDE_WALK_MPC
  for (const auto& [section, rows] : mpc::mpc_field_tables()) add_table(out, section, rows);
#endif
  // The keys still read by hand, without a field list.
  const std::vector<WalkedField> by_hand = {
      {"simulation.step"},
      {"simulation.duration"},
      {"simulation.initial_heading"},
      {"simulation.initial_position", 3},
      {"simulation.initial_position_offset", 3},
      {"simulation.initial_velocity", 3},
      {"simulation.initial_attitude", 3},
      {"simulation.initial_rates", 3},
      {"simulation.hold_time", 1, "agsmc", "", {"simulation.end", "after_last_waypoint"}},
      {"simulation.time_limit", 1, "agsmc", "", {"simulation.end", "after_last_waypoint"}},
      {"seed"},
      {"guidance.agsmc.kappa0_from_rho.rho"},
      {"guidance.agsmc.kappa0_from_rho.margin",
       1,
       "agsmc",
       "",
       {"guidance.agsmc.kappa0_from_rho.rho", "0.1"}},
      {"guidance.excitation.amplitude", 4, "excitation"},
      {"guidance.excitation.centre", 4, "excitation"},
      {"guidance.excitation.start_time", 1, "excitation"},
      {"guidance.excitation.prbs_hold", 1, "excitation"},
      {"guidance.excitation.chirp_f0", 1, "excitation"},
      {"guidance.excitation.chirp_f1", 1, "excitation"},
      {"guidance.excitation.chirp_duration", 1, "excitation"},
      {"guidance.excitation.seed", 1, "excitation"},
      {"disturbances.0.start_time", 1, "agsmc", "{type: step, force: [0.1, 0, 0]}"},
      {"disturbances.0.end_time", 1, "agsmc", "{type: step, force: [0.1, 0, 0]}"},
      {"disturbances.0.force", 3, "agsmc", "{type: step}"},
      {"disturbances.0.torque", 3, "agsmc", "{type: step}"},
  };
  out.insert(out.end(), by_hand.begin(), by_hand.end());
  return out;
}

// Every number of a CSV body (the header left out) and of a JSON document is finite.
bool csv_is_finite(const std::string& csv) {
  const std::size_t body = csv.find('\n');
  if (body == std::string::npos) return true;
  for (std::size_t i = body; i < csv.size(); ++i) {
    const char c = static_cast<char>(csv[i] | 0x20);  // lower case
    if (c == 'n' || c == 'i') return false;           // nan, inf (the rows hold numbers only)
  }
  return true;
}

bool json_is_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& item : j)
      if (!json_is_finite(item)) return false;
  return true;
}

// Whether an error names the field: its key ("inertia" of "vehicle.inertia"), or, for a rule
// that ties fields together ("vehicle: the rotors cannot lift the vehicle"), its section.
bool names_field(const std::string& message, const std::string& path) {
  const std::string key = path.substr(path.rfind('.') + 1);
  const std::string section = path.substr(0, path.find('.')) + ":";
  return message.find(key) != std::string::npos || message.find(section) != std::string::npos;
}

struct Outcome {
  bool refused = false;
  std::string problem;  // empty: a clean error, or a finite flight
};

// Sets entry 0 of the field (the field itself when it is a number) to `value`, and flies.
Outcome walk_one(const YAML::Node& base, const WalkedField& f, const std::string& value,
                 const scenario::GuidanceRegistry& registry) {
  YAML::Node tree = YAML::Clone(base);
  if (!f.disturbance.empty()) {
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(YAML::Load(f.disturbance));
    tree["disturbances"] = list;
  }
  if (!f.also.first.empty())
    config::set_yaml_path(tree, f.also.first, YAML::Load(f.also.second), "walk");
  YAML::Node node = YAML::Load(value);
  if (f.entries > 1) {
    YAML::Node vector(YAML::NodeType::Sequence);
    vector.push_back(node);
    for (int i = 1; i < f.entries; ++i) vector.push_back(YAML::Load("0.5"));
    node = vector;
  }
  config::set_yaml_path(tree, f.path, node, "walk");
  try {
    const scenario::Scenario sc = scenario::parse_scenario_node(tree, "walk.yaml");
    app::TimeseriesRecorder recorder;
    const RunResult result = app::Flight(sc, f.law, registry).fly(&recorder);
    if (!csv_is_finite(recorder.csv())) return {false, "a non-finite number in the time series"};
    if (!json_is_finite(app::metrics_json("walk", f.law, 1, result, true)))
      return {false, "a non-finite number in metrics.json"};
    return {};
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    if (!names_field(what, f.path)) return {true, "an error that does not name the key: " + what};
    return {true, ""};
  } catch (const std::exception& e) {
    return {false, std::string("an exception other than ConfigError: ") + e.what()};
  }
}

TEST(FieldWalk, EveryNumericFieldAtItsExtremesIsRefusedByNameOrFliesFinite) {
  // The paper scenario, flown for 1 s (long enough for every part to act at least once).
  YAML::Node base = config::parse_yaml_text(scenario::paper_scenario().yaml, "walk.yaml");
  base["simulation"]["duration"] = 1.0;
  const scenario::GuidanceRegistry registry = cli::make_registry();
  const std::vector<WalkedField> fields = walked_fields();
  ASSERT_GT(fields.size(), 80u);  // every table is walked
  std::size_t refused = 0;
  std::size_t flown = 0;
  for (const WalkedField& f : fields)
    for (const std::string& value : kExtremes) {
      SCOPED_TRACE(f.path + " = " + value + " (" + f.law + ")");
      const Outcome outcome = walk_one(base, f, value, registry);
      EXPECT_EQ(outcome.problem, "");
      ++(outcome.refused ? refused : flown);
    }
  std::printf("%zu fields x %zu values: %zu refused naming the key, %zu flown finite\n",
              fields.size(), kExtremes.size(), refused, flown);
}

}  // namespace
}  // namespace wayguide
