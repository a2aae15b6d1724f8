// The campaign file: reading and checking it, the settings' YAML overrides, the seeds and the
// initial-condition draws; each combination's scenario parsed and each law built once.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "wayguide/app/campaign.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/csv.hpp"
#include "wayguide/config/hash.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/config/yaml_path.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide::app {

using config::fnv1a_hex;

using config::ConfigError;
using config::format_number;
using config::is_digits;
using config::load_yaml_file;
using config::parse_number;
using config::parse_yaml_text;
using config::scale_yaml_path;
using config::set_yaml_path;
using config::YamlMap;
using scenario::build_disturbance;
using scenario::GuidanceRegistry;
using scenario::parse_scenario;
using scenario::read_measurement;
using scenario::Scenario;

namespace {

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// ---- the campaign file ----------------------------------------------------------------------

struct Setting {
  std::string name;
  std::string group;  // the sweep's name, or the setting's own name
  std::string parameter;
  std::string value;
  std::string where;                                    // "file:line" of the setting, for messages
  std::vector<std::pair<std::string, YAML::Node>> set;  // path → value
  std::vector<std::pair<std::string, double>> scale;    // path → factor
  MeasurementParams measurement;
  InitialConditionDraws initial;
};

RandomVector read_random_vector(YamlMap& parent, const std::string& key) {
  RandomVector v;
  if (!parent.has(key)) {
    parent.node(key);
    return v;
  }
  YamlMap m = parent.map(key);
  const int shapes = int{m.has("box")} + int{m.has("sphere")} + int{m.has("ball")};
  if (shapes != 1) m.fail_here("give exactly one of box: [a, a, a], sphere: r or ball: r");
  if (m.has("box")) {
    v.shape = RandomVector::Shape::Box;
    v.half_width = m.vector("box", Eigen::Vector3d::Zero(), 3);
    if ((v.half_width.array() < 0.0).any()) m.fail("box", "half-widths must be >= 0");
  } else {
    v.shape = m.has("sphere") ? RandomVector::Shape::Sphere : RandomVector::Shape::Ball;
    const char* k = m.has("sphere") ? "sphere" : "ball";
    v.radius = m.nonnegative(k, 0.0);
  }
  m.finish();
  return v;
}

InitialConditionDraws read_initial_conditions(YamlMap m) {
  InitialConditionDraws d;
  d.velocity = read_random_vector(m, "velocity");
  d.position_offset = read_random_vector(m, "position_offset");
  d.attitude = read_random_vector(m, "attitude");
  d.rates = read_random_vector(m, "rates");
  m.finish();
  return d;
}

std::vector<std::pair<std::string, YAML::Node>> read_overrides(YamlMap& map,
                                                               const std::string& key) {
  std::vector<std::pair<std::string, YAML::Node>> out;
  const YAML::Node node = map.node(key);
  if (!node) return out;
  if (!node.IsMap()) map.fail(key, "expected a mapping of dotted paths to values");
  for (const auto& item : node) {
    // A complex key (`? {a: b}`) is valid YAML but not a path; as<string>() would throw a
    // yaml-cpp error without the file's name (found by fuzz_campaign).
    if (!item.first.IsScalar()) map.fail(key, "keys must be dotted paths (text)");
    out.emplace_back(item.first.Scalar(), item.second);
  }
  return out;
}

std::vector<Setting> read_settings(YamlMap& top) {
  std::vector<Setting> out;
  const std::vector<YAML::Node> items = top.sequence("settings");
  if (items.empty()) {
    Setting s;
    s.name = s.group = "scenario";
    s.where = top.file();
    out.push_back(s);
    return out;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    YamlMap m(items[i], top.file(), "settings[" + std::to_string(i) + "]");
    Setting base;
    base.where = m.where(items[i]);
    base.set = read_overrides(m, "set");
    base.measurement = read_measurement(m.map("measurement"));
    base.initial = read_initial_conditions(m.map("initial_conditions"));
    if (m.has("sweep")) {
      YamlMap sw = m.map("sweep");
      const std::string name = sw.string("name", "");
      if (name.empty()) sw.fail("name", "a sweep needs a name (it labels its settings)");
      std::vector<std::string> paths;
      for (const YAML::Node& p : sw.sequence("paths")) {
        if (!p.IsScalar()) sw.fail("paths", "expected a list of dotted paths (text)");
        paths.push_back(p.Scalar());
      }
      if (sw.has("path")) paths.push_back(sw.string("path", ""));
      if (paths.empty()) sw.fail_here("a sweep needs path (or paths)");
      const bool by_scale = sw.has("scale");
      const std::vector<YAML::Node> values = sw.sequence(by_scale ? "scale" : "values");
      if (values.empty()) sw.fail_here("a sweep needs values (or scale), a non-empty list");
      if (by_scale && sw.has("values")) sw.fail("values", "give values or scale, not both");
      const std::string parameter =
          sw.string("parameter", by_scale ? name + "_scale" : paths.front());
      sw.finish();
      for (std::size_t k = 0; k < values.size(); ++k) {
        Setting s = base;
        s.group = name;
        s.parameter = parameter;
        s.value = scalar_text(values[k]);
        s.name = name + "=" + s.value;
        for (const std::string& p : paths) {
          if (by_scale)
            s.scale.emplace_back(
                p, parse_number(values[k], m.where(values[k]) + ": " + m.path() + ".sweep.scale"));
          else s.set.emplace_back(p, YAML::Clone(values[k]));
        }
        out.push_back(s);
      }
      if (m.has("name")) m.fail("name", "a sweep's settings are named by the sweep's name");
    } else {
      base.name = base.group = m.string("name", "");
      if (base.name.empty()) m.fail("name", "every setting needs a name (or a sweep)");
      out.push_back(base);
    }
    m.finish();
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i].name == out[j].name)
        throw ConfigError(top.file() + ": two settings are named '" + out[i].name + "'");
  return out;
}

std::vector<std::uint64_t> read_seeds(YamlMap& top, const std::string& key,
                                      std::uint64_t max_runs) {
  std::vector<std::uint64_t> seeds;
  const YAML::Node node = top.yaml()[key];
  if (!node) {
    top.node(key);
    return {1};
  }
  if (node.IsMap()) {
    YamlMap m = top.map(key);
    const std::uint64_t first = m.unsigned_integer("first", 1);
    const std::uint64_t count = m.unsigned_integer("count", 1);
    m.finish();
    if (count == 0) top.fail(key, "count must be >= 1");
    // Checked before a seed is made: {count: 1000000000000} is an error, not std::bad_alloc.
    if (count > max_runs)
      m.fail("count", fmt::format("{} seeds, more than limits.max_runs = {} (raise it in the "
                                  "campaign's limits section to allow more)",
                                  count, max_runs));
    if (first > std::numeric_limits<std::uint64_t>::max() - (count - 1))
      m.fail("first", "first + count - 1 is past the largest seed, 2^64 - 1");
    for (std::uint64_t i = 0; i < count; ++i) seeds.push_back(first + i);
  } else {
    for (const YAML::Node& n : top.sequence(key)) {
      try {
        seeds.push_back(n.as<std::uint64_t>());
      } catch (const YAML::Exception&) {
        top.fail(key, "expected a list of non-negative integers or {first, count}");
      }
    }
    if (seeds.empty()) top.fail(key, "expected at least one seed");
  }
  return seeds;
}

std::vector<std::string> read_names(YamlMap& map, const std::string& key) {
  std::vector<std::string> out;
  for (const YAML::Node& n : map.sequence(key)) {
    if (!n.IsScalar()) map.fail(key, "expected a list of names");
    out.push_back(n.Scalar());
  }
  return out;
}

bool selected(const std::vector<std::string>& chosen, const Setting& s) {
  return chosen.empty() || std::find(chosen.begin(), chosen.end(), s.name) != chosen.end() ||
         std::find(chosen.begin(), chosen.end(), s.group) != chosen.end();
}

void set_duration(YAML::Node tree, double duration, const std::string& where) {
  const YAML::Node sim = tree["simulation"];
  const bool after_last = sim && sim["end"] && sim["end"].Scalar() == "after_last_waypoint";
  set_yaml_path(tree, after_last ? "simulation.time_limit" : "simulation.duration",
                YAML::Node(format_number(duration)), where);
}

constexpr double kHalfPi = 1.5707963267948966;

// Quick mode's shorter mission: the first `count` waypoints of the list.
void keep_first_waypoints(YAML::Node tree, std::uint64_t count) {
  YAML::Node list = tree["waypoints"] ? tree["waypoints"]["list"] : YAML::Node();
  if (!list || !list.IsSequence() || list.size() <= count) return;
  YAML::Node kept(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < count; ++i) kept.push_back(list[i]);
  tree["waypoints"]["list"] = kept;
}

// The draws must not start a run beyond a divergence bound (it would end at its first step).
void check_initial_draws(const SimulationConfig& sim, const InitialConditionDraws& d) {
  const double offset = sim.initial_position_offset.norm() + d.position_offset.max_norm();
  if (!(offset < sim.divergence.max_tracking_error))
    throw ConfigError(fmt::format(
        "initial_conditions.position_offset can start {} m off the reference, not below "
        "divergence.max_tracking_error = {} m",
        offset, sim.divergence.max_tracking_error));
  if (d.attitude.shape == RandomVector::Shape::None) return;
  const Vector3 base = sim.initial_attitude.value_or(Vector3::Zero());
  const Vector3 spread = d.attitude.shape == RandomVector::Shape::Box
                             ? Vector3(d.attitude.half_width)
                             : Vector3::Constant(d.attitude.radius);
  // D33 = cos α1 cos α2: the largest |α1| and |α2| give the largest tilt.
  const double a1 = std::abs(base.x()) + spread.x();
  const double a2 = std::abs(base.y()) + spread.y();
  const double tilt = a1 >= kHalfPi || a2 >= kHalfPi
                          ? kHalfPi
                          : std::acos(std::clamp(std::cos(a1) * std::cos(a2), -1.0, 1.0));
  if (!(tilt < sim.divergence.max_tilt))
    throw ConfigError(
        fmt::format("initial_conditions.attitude can tilt the vehicle by {} rad, not below "
                    "divergence.max_tilt = {} rad",
                    tilt, sim.divergence.max_tilt));
}

std::string measurement_text(const MeasurementParams& m) {
  return fmt::format("{},{},{},{},{}", m.position_noise, m.velocity_noise, m.heading_noise,
                     m.heading_rate_noise, m.delay);
}

}  // namespace

Scenario SharedScenario::copy() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Scenario out = scenario_;
  // reset() rebinds the copy's handles; assigning would write into the shared trees.
  for (YAML::Node* node : {&out.guidance_params, &out.disturbances, &out.extra})
    if (node->IsDefined()) node->reset(YAML::Clone(*node));
  return out;
}

double RandomVector::max_norm() const {
  switch (shape) {
    case Shape::None:
      return 0.0;
    case Shape::Box:
      return half_width.norm();
    case Shape::Sphere:
    case Shape::Ball:
      return radius;
  }
  return 0.0;
}

Eigen::Vector3d RandomVector::draw(SeededRandom& rng) const {
  if (shape == Shape::None) return Eigen::Vector3d::Zero();
  if (shape == Shape::Box) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = (2.0 * rng.uniform() - 1.0) * half_width[i];
    return v;
  }
  // A uniform direction: an isotropic normal vector, normalised.
  Eigen::Vector3d n;
  do {
    for (int i = 0; i < 3; ++i) n[i] = rng.normal();
  } while (n.norm() < 1e-12);
  n.normalize();
  const double length = shape == Shape::Sphere ? radius : radius * std::cbrt(rng.uniform());
  return length * n;
}

std::string RandomVector::text() const {
  switch (shape) {
    case Shape::None:
      return "-";
    case Shape::Box:
      return fmt::format("box {} {} {}", half_width.x(), half_width.y(), half_width.z());
    case Shape::Sphere:
      return fmt::format("sphere {}", radius);
    case Shape::Ball:
      return fmt::format("ball {}", radius);
  }
  return "-";
}

bool InitialConditionDraws::any() const {
  return velocity.shape != RandomVector::Shape::None ||
         position_offset.shape != RandomVector::Shape::None ||
         attitude.shape != RandomVector::Shape::None || rates.shape != RandomVector::Shape::None;
}

std::string InitialConditionDraws::text() const {
  return "velocity " + velocity.text() + "; position_offset " + position_offset.text() +
         "; attitude " + attitude.text() + "; rates " + rates.text();
}

void InitialConditionDraws::apply(std::uint64_t seed, SimulationConfig& sim) const {
  // One stream per quantity, so that drawing one more quantity leaves the others' draws alone.
  const auto stream = [seed](std::uint64_t k) {
    return SeededRandom(derive_seed(seed, 0x696e6974000ULL + k));  // "init" + k
  };
  if (velocity.shape != RandomVector::Shape::None) {
    SeededRandom rng = stream(0);
    sim.initial_velocity += velocity.draw(rng);
  }
  if (position_offset.shape != RandomVector::Shape::None) {
    SeededRandom rng = stream(1);
    sim.initial_position_offset += position_offset.draw(rng);
  }
  if (attitude.shape != RandomVector::Shape::None) {
    SeededRandom rng = stream(2);
    sim.initial_attitude =
        sim.initial_attitude.value_or(Vector3(0.0, 0.0, sim.initial_heading)) + attitude.draw(rng);
  }
  if (rates.shape != RandomVector::Shape::None) {
    SeededRandom rng = stream(3);
    sim.initial_rates += rates.draw(rng);
  }
}

namespace {

/// `scenarios:`, each path relative to the campaign's folder `dir`.
std::vector<std::string> read_scenario_files(YamlMap& top, const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const YAML::Node& n : top.sequence("scenarios")) {
    if (!n.IsScalar()) top.fail("scenarios", "expected a list of scenario file paths");
    std::filesystem::path p = n.Scalar();
    if (p.is_relative()) p = dir / p;
    out.push_back(p.lexically_normal().string());
  }
  if (out.empty()) top.fail("scenarios", "expected at least one scenario file");
  return out;
}

/// `methods:` (each a law of this build), then the `optional_methods:` this build has.
std::vector<std::string> read_methods(YamlMap& top, const std::string& file,
                                      const GuidanceRegistry& registry) {
  std::vector<std::string> methods = read_names(top, "methods");
  if (methods.empty()) top.fail("methods", "expected at least one guidance law");
  for (const std::string& m : methods)
    if (!registry.contains(m)) {
      std::string known;
      for (const auto& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
      top.fail("methods", "unknown guidance law '" + m + "' (this build has: " + known + ")");
    }
  // Laws of optional targets (mpc, mpc-do): flown when this build has them, left out otherwise,
  // so that a campaign file serves every build.
  for (const std::string& m : read_names(top, "optional_methods")) {
    if (registry.contains(m)) {
      methods.push_back(m);
    } else {
      config::note("campaign " + file + ": '" + m +
                   "' is not in this build; left out of the campaign");
    }
  }
  return methods;
}

/// Which runs record their trajectory: the seed and the settings (or sweeps) of `trajectories:`.
struct TrajectoryChoice {
  std::optional<std::uint64_t> seed;
  std::vector<std::string> settings;
};

TrajectoryChoice read_trajectories(YamlMap& top, const std::vector<std::uint64_t>& seeds,
                                   const std::vector<Setting>& settings) {
  TrajectoryChoice out;
  if (top.has("trajectories")) {
    YamlMap t = top.map("trajectories");
    out.seed = t.unsigned_integer("seed", seeds.front());
    out.settings = read_names(t, "settings");
    t.finish();
  } else {
    top.node("trajectories");
    out.seed = seeds.front();
    out.settings = {settings.front().name};
  }
  return out;
}

/// What `--quick` changes in each scenario.
struct QuickChanges {
  std::optional<double> duration;
  std::optional<std::uint64_t> waypoints;
};

/// The `quick:` section: with `quick`, it trims the seeds, settings and methods and says what
/// to shorten in each scenario; without, its keys are only marked read.
QuickChanges apply_quick(YamlMap& q, bool quick, std::vector<std::uint64_t>& seeds,
                         std::vector<Setting>& settings, std::vector<std::string>& methods,
                         TrajectoryChoice& trajectories) {
  QuickChanges out;
  if (!quick) {
    for (const char* k : {"seeds", "duration", "waypoints", "settings", "methods"}) q.node(k);
    return out;
  }
  if (q.has("seeds")) {
    const std::uint64_t n = q.unsigned_integer("seeds", 2);
    if (n == 0) q.fail("seeds", "must be >= 1");
    if (seeds.size() > n) seeds.resize(n);
  }
  if (q.has("duration")) out.duration = q.positive("duration", 10.0);
  if (q.has("waypoints")) {
    out.waypoints = q.unsigned_integer("waypoints", 1);
    if (*out.waypoints == 0) q.fail("waypoints", "must be >= 1");
  }
  const std::vector<std::string> only = read_names(q, "settings");
  std::vector<Setting> kept;
  for (const Setting& s : settings)
    if (selected(only, s)) kept.push_back(s);
  if (kept.empty()) q.fail("settings", "selects none of the campaign's settings");
  // Moved, never copy-assigned: YAML::Node's copy assignment writes into the node it refers to.
  settings = std::move(kept);
  const std::vector<std::string> only_methods = read_names(q, "methods");
  if (!only_methods.empty()) methods = only_methods;
  if (!trajectories.seed ||
      std::find(seeds.begin(), seeds.end(), *trajectories.seed) == seeds.end())
    trajectories.seed = seeds.front();
  return out;
}

/// The number of runs, known before any scenario is parsed or any run is made, against
/// limits.max_runs.
void check_run_count(YamlMap& top, std::size_t scenarios, std::size_t settings, std::size_t methods,
                     std::size_t seeds, std::uint64_t max_runs) {
  const long double runs = static_cast<long double>(scenarios) *
                           static_cast<long double>(settings) * static_cast<long double>(methods) *
                           static_cast<long double>(seeds);
  if (runs > static_cast<long double>(max_runs))
    top.fail(top.has("seeds") ? "seeds" : "settings",
             fmt::format("{} scenarios x {} settings x {} methods x {} seeds = {:.4g} runs, more "
                         "than limits.max_runs = {} (raise it in the campaign's limits section "
                         "to allow more)",
                         scenarios, settings, methods, seeds, static_cast<double>(runs), max_runs));
}

/// One combination: `setting` and the quick changes applied to a copy of `original`, parsed,
/// and every law built on it.
CampaignCombination make_combination(const YAML::Node& original, const std::string& scenario_file,
                                     const Setting& s, const QuickChanges& quick,
                                     const std::vector<std::string>& methods,
                                     const GuidanceRegistry& registry) {
  const std::string where = s.where + ": setting '" + s.name + "'";
  YAML::Node tree = YAML::Clone(original);
  for (const auto& [path, value] : s.set) set_yaml_path(tree, path, value, where);
  for (const auto& [path, factor] : s.scale) scale_yaml_path(tree, path, factor, where);
  if (quick.waypoints) keep_first_waypoints(tree, *quick.waypoints);
  if (quick.duration) set_duration(tree, *quick.duration, where);
  YAML::Emitter emitter;
  emitter << tree;
  CampaignCombination combo;
  combo.scenario_file = scenario_file;
  combo.setting = s.name;
  combo.parameter = s.parameter;
  combo.value = s.value;
  combo.yaml = emitter.c_str();
  combo.measurement = s.measurement;
  combo.initial = s.initial;
  Scenario sc;
  try {
    sc = parse_scenario(combo.yaml, scenario_file);
    check_initial_draws(sc.sim, s.initial);
    for (const std::string& m : methods) (void)build_guidance(sc, m, registry);
  } catch (const std::exception& e) {
    throw ConfigError(where + " on " + scenario_file + ": " + e.what());
  }
  combo.scenario = sc.name;
  combo.resolved = std::make_shared<const SharedScenario>(std::move(sc));
  return combo;
}

}  // namespace

Campaign parse_campaign(const YAML::Node& root, const std::string& file, bool quick,
                        const GuidanceRegistry& registry) {
  if (!root.IsMap()) throw ConfigError(file + ": a campaign is a YAML mapping");
  YamlMap top(root, file, "");
  Campaign c;
  c.file = file;
  c.quick = quick;
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  c.name = top.string("name", std::filesystem::path(file).parent_path().filename().string());
  c.description = top.string("description", "");

  const std::vector<std::string> scenario_files = read_scenario_files(top, dir);
  std::vector<std::string> methods = read_methods(top, file, registry);
  std::uint64_t max_runs = kDefaultMaxCampaignRuns;
  {
    YamlMap l = top.map("limits");
    max_runs = l.unsigned_integer("max_runs", max_runs);
    if (max_runs == 0) l.fail("max_runs", "must be >= 1");
    l.finish();
  }
  std::vector<std::uint64_t> seeds = read_seeds(top, "seeds", max_runs);
  std::vector<Setting> settings = read_settings(top);
  TrajectoryChoice trajectories = read_trajectories(top, seeds, settings);
  YamlMap q = top.map("quick");
  const QuickChanges changes = apply_quick(q, quick, seeds, settings, methods, trajectories);
  q.finish();
  top.finish();
  check_run_count(top, scenario_files.size(), settings.size(), methods.size(), seeds.size(),
                  max_runs);

  // Every combination is parsed, and every law built on it, before anything flies.
  // A scenario file's lists are bounded by the default limits while it is read, unless a setting
  // or --quick may change the limits or the lists themselves.
  const auto changes_lists = [](const auto& kv) {
    return scenario::changes_bounded_lists(kv.first);
  };
  const bool lists_may_change =
      changes.waypoints.has_value() ||
      std::any_of(settings.begin(), settings.end(), [&](const Setting& s) {
        return std::any_of(s.set.begin(), s.set.end(), changes_lists) ||
               std::any_of(s.scale.begin(), s.scale.end(), changes_lists);
      });
  const auto records_trajectory = [&](const Setting& s) {
    const auto& names = trajectories.settings;
    return std::find(names.begin(), names.end(), s.name) != names.end() ||
           std::find(names.begin(), names.end(), s.group) != names.end();
  };
  std::size_t index = 0;
  for (const std::string& scenario_file : scenario_files) {
    const YAML::Node original = scenario::load_scenario_tree(scenario_file, lists_may_change);
    for (const Setting& s : settings) {
      c.combinations.push_back(
          make_combination(original, scenario_file, s, changes, methods, registry));
      const CampaignCombination& combo = c.combinations.back();
      const std::size_t ci = c.combinations.size() - 1;
      const bool traj_setting = records_trajectory(s);
      for (const std::string& m : methods) {
        for (std::uint64_t seed : seeds) {
          CampaignRun r;
          r.index = index++;
          r.combination = ci;
          r.method = m;
          r.seed = seed;
          r.record_trajectory = traj_setting && trajectories.seed && seed == *trajectories.seed;
          r.hash = fnv1a_hex(combo.yaml + "\n" + m + "\n" + std::to_string(seed) + "\n" +
                             measurement_text(combo.measurement) +
                             (combo.initial.any() ? "\n" + combo.initial.text() : ""));
          c.runs.push_back(r);
        }
      }
    }
  }
  return c;
}

Campaign load_campaign(const std::string& file, bool quick, const GuidanceRegistry& registry) {
  return parse_campaign(load_yaml_file(file), file, quick, registry);
}

}  // namespace wayguide::app
