#include "wayguide/app/campaign.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "wayguide/app/interrupt.hpp"
#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/csv.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide::app {

using config::format_number;

using scenario::read_measurement;

using config::ConfigError;
using config::csv_field;
using config::csv_number;
using config::csv_quoted;
using config::ensure_writable_directory;
using config::load_yaml_file;
using config::parse_number;
using config::parse_yaml_text;
using config::remove_stale_temporaries;
using config::split_csv_line;
using config::write_file_atomically;
using config::WriteGuard;
using config::YamlMap;
using scenario::build_disturbance;
using scenario::GuidanceRegistry;
using scenario::parse_scenario;
using scenario::Scenario;
namespace {

// ---- small helpers ------------------------------------------------------------------------

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// An index into a list of `size`, or nothing: "99999999999999999999" is no index of any list,
// not an exception from std::stoul.
std::optional<std::size_t> list_index(const std::string& s, std::size_t size) {
  if (!is_index(s) || s.size() > 18) return std::nullopt;
  const auto i = static_cast<std::size_t>(std::stoull(s));
  if (i >= size) return std::nullopt;
  return i;
}

void set_at(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
            const YAML::Node& value, const std::string& where, const std::string& path) {
  const std::string& key = parts[i];
  const bool last = i + 1 == parts.size();
  if (node.IsSequence()) {
    const std::optional<std::size_t> index = list_index(key, node.size());
    if (!index)
      throw ConfigError(where + ": override '" + path + "': '" + key +
                        "' is not an index of a list of " + std::to_string(node.size()));
    YAML::Node child = node[*index];
    if (last) node[*index] = YAML::Clone(value);
    else set_at(child, parts, i + 1, value, where, path);
    return;
  }
  if (node.IsScalar())
    throw ConfigError(where + ": override '" + path + "': '" + parts[i - 1] +
                      "' is a value, not a mapping");
  if (last) {
    node[key] = YAML::Clone(value);
    return;
  }
  if (!node[key] || node[key].IsNull()) node[key] = YAML::Node(YAML::NodeType::Map);
  set_at(node[key], parts, i + 1, value, where, path);
}

void scale_all(YAML::Node node, double factor, const std::string& where) {
  if (node.IsScalar()) {
    const double v = parse_number(node, where);
    node = format_number(v * factor);
  } else if (node.IsSequence() || node.IsMap()) {
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) scale_all(node[i], factor, where);
    } else {
      for (auto it = node.begin(); it != node.end(); ++it) scale_all(it->second, factor, where);
    }
  }
}

YAML::Node find_path(YAML::Node node, const std::vector<std::string>& parts,
                     const std::string& where, const std::string& path) {
  YAML::Node cur = node;
  for (const std::string& key : parts) {
    YAML::Node next;
    const std::optional<std::size_t> index =
        cur.IsSequence() ? list_index(key, cur.size()) : std::nullopt;
    if (index) next = cur[*index];
    else if (cur.IsMap() && cur[key]) next = cur[key];
    else throw ConfigError(where + ": path '" + path + "' does not exist in the scenario");
    cur.reset(next);
  }
  return cur;
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string sanitize(const std::string& text) {
  std::string out;
  for (char c : text)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return out;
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

// ---- the trajectory of one run, compact ---------------------------------------------------

class TrajectoryRecorder final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override {
    out_ += format_number(r.t);
    const auto put = [this](double v) { out_ += ',' + csv_number(v); };
    for (int i = 0; i < 3; ++i) put(r.state.r_g[i]);
    put(angles123_from_dcm(r.state.D_bg).z());
    for (int i = 0; i < 4; ++i) put(r.reference.eta[i]);
    for (int i = 0; i < 3; ++i) put(r.command.position_g[i]);
    put(r.command.heading);
    // κ and the super-twisting's α: different gains in different units, each in its columns.
    const bool gains = r.diagnostics.has_switching_gains;
    const bool alpha = gains && r.diagnostics.gain == GuidanceDiagnostics::Gain::Alpha;
    for (int i = 0; i < 3; ++i)
      put(gains && !alpha ? r.diagnostics.switching_gain[i] : std::nan(""));
    for (int i = 0; i < 3; ++i) put(alpha ? r.diagnostics.switching_gain[i] : std::nan(""));
    out_ += '\n';
  }
  static const std::vector<std::string>& columns() {
    static const std::vector<std::string> c = {
        "t",      "r_x",     "r_y",       "r_z",       "alpha3",    "eta_x",       "eta_y",
        "eta_z",  "eta_psi", "command_x", "command_y", "command_z", "command_psi", "kappa1",
        "kappa2", "kappa3",  "alpha_xy",  "alpha_z",   "alpha_psi"};
    return c;
  }
  std::string csv() const { return csv_header(columns()) + out_; }
  std::string units_json() const { return app::units_json(columns()); }

 private:
  std::string out_;
};

std::string trajectory_name(const CampaignCombination& c, const CampaignRun& r) {
  return sanitize(c.scenario) + "__" + sanitize(c.setting) + "__" + sanitize(r.method) + "__seed" +
         std::to_string(r.seed) + ".csv";
}

}  // namespace

// ---- public -----------------------------------------------------------------------------------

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

void set_yaml_path(YAML::Node tree, const std::string& path, const YAML::Node& value,
                   const std::string& where) {
  const std::vector<std::string> parts = split_path(path);
  if (parts.empty() ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
    throw ConfigError(where + ": '" + path + "' is not a dotted path");
  set_at(tree, parts, 0, value, where, path);
}

void scale_yaml_path(YAML::Node tree, const std::string& path, double factor,
                     const std::string& where) {
  YAML::Node target = find_path(tree, split_path(path), where, path);
  scale_all(target, factor, where + ": " + path);
}

const std::vector<std::string>& campaign_columns() {
  static const std::vector<std::string> columns = {"run",
                                                   "scenario",
                                                   "setting",
                                                   "parameter",
                                                   "value",
                                                   "guidance",
                                                   "seed",
                                                   "status",
                                                   "waypoints_reached",
                                                   "waypoints_total",
                                                   "completion_time_s",
                                                   "rms_tracking_error_m",
                                                   "rms_tracking_error_after_first_waypoint_m",
                                                   "max_tracking_error_m",
                                                   "max_tracking_error_first_5s_m",
                                                   "rms_heading_error_rad",
                                                   "command_total_variation_x",
                                                   "command_total_variation_y",
                                                   "command_total_variation_z",
                                                   "command_total_variation_psi",
                                                   "max_tilt_rad",
                                                   "rotor_saturation_steps",
                                                   "min_clearance_m",
                                                   "flight_time_s",
                                                   "kappa_final_1",
                                                   "kappa_final_2",
                                                   "kappa_final_3",
                                                   "alpha_final_1",
                                                   "alpha_final_2",
                                                   "alpha_final_3",
                                                   "adaptive_gain",
                                                   "adaptive_gains_at_cap",
                                                   "adaptive_gain_time_at_cap_s",
                                                   "initial_speed_m_s",
                                                   "initial_offset_m",
                                                   "reason",
                                                   "config_hash"};
  return columns;
}

std::size_t campaign_column(const std::string& name) {
  const auto& columns = campaign_columns();
  const auto at = std::find(columns.begin(), columns.end(), name);
  if (at == columns.end()) throw std::logic_error("runs.csv has no column '" + name + "'");
  return static_cast<std::size_t>(at - columns.begin());
}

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

  std::vector<std::string> scenario_files;
  for (const YAML::Node& n : top.sequence("scenarios")) {
    if (!n.IsScalar()) top.fail("scenarios", "expected a list of scenario file paths");
    std::filesystem::path p = n.Scalar();
    if (p.is_relative()) p = dir / p;
    scenario_files.push_back(p.lexically_normal().string());
  }
  if (scenario_files.empty()) top.fail("scenarios", "expected at least one scenario file");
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
      std::cerr << "campaign " << file << ": '" << m
                << "' is not in this build; left out of the campaign\n";
    }
  }
  std::uint64_t max_runs = kDefaultMaxCampaignRuns;
  {
    YamlMap l = top.map("limits");
    max_runs = l.unsigned_integer("max_runs", max_runs);
    if (max_runs == 0) l.fail("max_runs", "must be >= 1");
    l.finish();
  }
  std::vector<std::uint64_t> seeds = read_seeds(top, "seeds", max_runs);
  std::vector<Setting> settings = read_settings(top);

  std::optional<std::uint64_t> trajectory_seed;
  std::vector<std::string> trajectory_settings;
  if (top.has("trajectories")) {
    YamlMap t = top.map("trajectories");
    trajectory_seed = t.unsigned_integer("seed", seeds.front());
    trajectory_settings = read_names(t, "settings");
    t.finish();
  } else {
    top.node("trajectories");
    trajectory_seed = seeds.front();
    trajectory_settings = {settings.front().name};
  }

  std::optional<double> duration;
  std::optional<std::uint64_t> quick_waypoints;
  YamlMap q = top.map("quick");
  if (quick) {
    if (q.has("seeds")) {
      const std::uint64_t n = q.unsigned_integer("seeds", 2);
      if (n == 0) q.fail("seeds", "must be >= 1");
      if (seeds.size() > n) seeds.resize(n);
    }
    if (q.has("duration")) duration = q.positive("duration", 10.0);
    if (q.has("waypoints")) {
      quick_waypoints = q.unsigned_integer("waypoints", 1);
      if (*quick_waypoints == 0) q.fail("waypoints", "must be >= 1");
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
    if (!trajectory_seed || std::find(seeds.begin(), seeds.end(), *trajectory_seed) == seeds.end())
      trajectory_seed = seeds.front();
  } else {
    for (const char* k : {"seeds", "duration", "waypoints", "settings", "methods"}) q.node(k);
  }
  q.finish();
  top.finish();

  // The number of runs is known now, before any scenario is parsed or any run is made.
  {
    const long double runs = static_cast<long double>(scenario_files.size()) *
                             static_cast<long double>(settings.size()) *
                             static_cast<long double>(methods.size()) *
                             static_cast<long double>(seeds.size());
    if (runs > static_cast<long double>(max_runs))
      top.fail(top.has("seeds") ? "seeds" : "settings",
               fmt::format("{} scenarios x {} settings x {} methods x {} seeds = {:.4g} runs, more "
                           "than limits.max_runs = {} (raise it in the campaign's limits section "
                           "to allow more)",
                           scenario_files.size(), settings.size(), methods.size(), seeds.size(),
                           static_cast<double>(runs), max_runs));
  }

  // Every combination is parsed, and every law built on it, before anything flies.
  std::size_t index = 0;
  for (const std::string& scenario_file : scenario_files) {
    const YAML::Node original = load_yaml_file(scenario_file);
    for (const Setting& s : settings) {
      const std::string where = s.where + ": setting '" + s.name + "'";
      YAML::Node tree = YAML::Clone(original);
      for (const auto& [path, value] : s.set) set_yaml_path(tree, path, value, where);
      for (const auto& [path, factor] : s.scale) scale_yaml_path(tree, path, factor, where);
      if (quick_waypoints) keep_first_waypoints(tree, *quick_waypoints);
      if (duration) set_duration(tree, *duration, where);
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
      c.combinations.push_back(combo);
      const std::size_t ci = c.combinations.size() - 1;
      const bool traj_setting = std::find(trajectory_settings.begin(), trajectory_settings.end(),
                                          s.name) != trajectory_settings.end() ||
                                std::find(trajectory_settings.begin(), trajectory_settings.end(),
                                          s.group) != trajectory_settings.end();
      for (const std::string& m : methods) {
        for (std::uint64_t seed : seeds) {
          CampaignRun r;
          r.index = index++;
          r.combination = ci;
          r.method = m;
          r.seed = seed;
          r.record_trajectory = traj_setting && trajectory_seed && seed == *trajectory_seed;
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

CampaignRowResult run_campaign_entry(const Campaign& campaign, const CampaignRun& run,
                                     const GuidanceRegistry& registry,
                                     const PreparedScenario* prepared) {
  const CampaignCombination& combo = campaign.combinations.at(run.combination);
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  std::string status;
  TrajectoryRecorder trajectory;
  double initial_speed = std::nan("");
  double initial_offset = std::nan("");
  try {
    const SharedScenario* shared = prepared ? prepared->scenario.get() : combo.resolved.get();
    // A combination made without load_campaign (no parsed scenario) is parsed here.
    Scenario sc = shared ? shared->copy() : parse_scenario(combo.yaml, combo.scenario_file);
    sc.sim.seed = run.seed;
    combo.initial.apply(run.seed, sc.sim);
    initial_speed = sc.sim.initial_velocity.norm();
    initial_offset = sc.sim.initial_position_offset.norm();
    if (prepared && !prepared->error.empty()) throw std::runtime_error(prepared->error);
    // A setting's own measurement replaces the scenario's; without one the scenario's holds.
    if (!combo.measurement.ideal()) sc.measurement = combo.measurement;
    Flight flight(sc, run.method, registry);
    result = flight.fly(run.record_trajectory ? &trajectory : nullptr);
    status = to_string(result.status);
  } catch (const std::exception& e) {
    result = RunResult{};
    result.reason = e.what();
    status = "error";
  }
  const RunMetrics& m = result.metrics;

  CampaignRowResult out;
  out.success = status == "completed";
  out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string& row = out.row;
  row = std::to_string(run.index);
  const auto text = [&row](const std::string& s) { row += ',' + csv_field(s); };
  const auto num = [&row](double v) { row += ',' + csv_number(v); };
  text(combo.scenario);
  text(combo.setting);
  text(combo.parameter);
  text(combo.value);
  text(run.method);
  row += ',' + std::to_string(run.seed);
  text(status);
  row += ',' + std::to_string(m.waypoints_reached) + ',' + std::to_string(m.waypoints_total);
  const bool all_reached = m.waypoints_total > 0 && m.waypoints_reached == m.waypoints_total &&
                           !m.waypoint_reach_time_s.empty();
  num(all_reached ? m.waypoint_reach_time_s.back() : std::nan(""));
  num(m.rms_tracking_error_m);
  num(m.rms_tracking_error_after_first_waypoint_m);
  num(m.max_tracking_error_m);
  num(m.max_tracking_error_first_5s_m);
  num(m.rms_heading_error_rad);
  for (double tv : m.command_total_variation) num(tv);
  num(m.max_tilt_rad);
  row += ',' + std::to_string(m.rotor_saturation_steps);
  num(m.min_clearance_m);
  num(m.flight_time_s);
  // κ and the super-twisting's α are different gains in different units: each has its columns.
  for (const bool alpha : {false, true}) {
    const bool mine = (m.adaptive_gain == "alpha") == alpha;
    for (std::size_t i = 0; i < 3; ++i)
      num(mine && i < m.adaptive_gain_final.size() ? m.adaptive_gain_final[i] : std::nan(""));
  }
  text(m.adaptive_gain);
  row += ',' + (m.adaptive_gain.empty() ? std::string() : std::to_string(m.adaptive_gains_at_cap));
  num(m.adaptive_gain.empty() ? std::nan("") : m.adaptive_gain_time_at_cap_s);
  num(initial_speed);
  num(initial_offset);
  row += ',' + csv_quoted(result.reason);
  row += ',' + run.hash;
  if (run.record_trajectory && status != "error") {
    out.trajectory_csv = trajectory.csv();
    out.trajectory_units = trajectory.units_json();
  }
  return out;
}

namespace {

// What a campaign folder may hold: its own files, and the folders of its report and workers.
bool is_campaign_file(const std::string& name) {
  for (const char* own :
       {"runs.csv", "runs.units.json", "timing.csv", "timing.units.json", "campaign.yaml",
        "manifest.json", "journal.csv", "shard.json", "report.html", "log.txt", "stdout.txt"})
    if (name == own) return true;
  return false;
}

bool is_trajectory_file(const std::string& name) {
  const auto ends = [&name](const std::string& tail) {
    return name.size() > tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends(".csv") || ends(".units.json");
}

}  // namespace

void prepare_campaign_folder(const std::filesystem::path& dir, bool resume,
                             const std::vector<std::filesystem::path>& keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> owned;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path name = entry.path().filename();
    if (is_leftover_of_a_writer(name)) continue;
    const std::string s = name.string();
    // A folder that holds what is kept (the shards a merge reads, as the SLURM and GNU parallel
    // recipes keep them in DIR/shards) is the user's, neither foreign nor cleared.
    if (entry.is_directory()) {
      const fs::path inside = fs::weakly_canonical(entry.path(), ec);
      const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
        const fs::path whole = fs::weakly_canonical(k, ec);
        const auto mismatch =
            std::mismatch(inside.begin(), inside.end(), whole.begin(), whole.end());
        return mismatch.first == inside.end();
      });
      if (holds_kept) continue;
    }
    if (entry.is_directory() && (s == "report" || s == ".workers")) {
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_directory() && s == "trajectories") {
      for (const fs::directory_entry& inner : fs::directory_iterator(entry.path())) {
        const std::string f = inner.path().filename().string();
        if (!(inner.is_regular_file() && is_trajectory_file(f)) &&
            !is_leftover_of_a_writer(inner.path().filename()))
          throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" +
                            (name / f).string() +
                            "', which a campaign does not write: choose another folder (-o)");
      }
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_regular_file() && is_campaign_file(s)) {
      owned.push_back(entry.path());
      continue;
    }
    throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" + s +
                      "', which is not a campaign's result: choose another folder (-o)");
  }
  if (resume) return;
  // An earlier campaign's results go before any of this one's are written.
  std::size_t removed = 0;
  for (const fs::path& p : owned) {
    const fs::path whole = fs::weakly_canonical(p, ec);
    const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
      const fs::path rel = fs::weakly_canonical(k, ec).lexically_relative(whole);
      return !rel.empty() && *rel.begin() != "..";
    });
    if (holds_kept) continue;
    removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
    if (ec)
      throw std::runtime_error("campaign: cannot remove '" + p.string() +
                               "' of an earlier campaign: " + ec.message());
  }
  if (removed > 0)
    std::cerr << "campaign: removed an earlier campaign's results from " << dir.string() << "\n";
}

std::string relocated_campaign_yaml(const std::string& text, const std::string& file,
                                    const std::filesystem::path& from_dir,
                                    const std::filesystem::path& to_dir) {
  namespace fs = std::filesystem;
  if (text.empty()) return text;  // a campaign given as a tree (Python), not read from a file
  YAML::Node root = parse_yaml_text(text, file);
  if (!root.IsMap() || !root["scenarios"] || !root["scenarios"].IsSequence()) return text;
  std::error_code ec;
  const fs::path to = fs::weakly_canonical(fs::absolute(to_dir), ec);
  for (std::size_t i = 0; i < root["scenarios"].size(); ++i) {
    YAML::Node entry = root["scenarios"][i];
    if (!entry.IsScalar()) continue;
    const fs::path p = entry.Scalar();
    if (p.is_absolute()) continue;
    const fs::path target = fs::weakly_canonical(fs::absolute(from_dir / p), ec);
    const fs::path rel = target.lexically_relative(to);
    entry = (rel.empty() ? target : rel).generic_string();
  }
  return "# The campaign as flown; its scenario paths are relative to this folder.\n" +
         YAML::Dump(root) + "\n";
}

std::string campaign_manifest_json(const Campaign& campaign) {
  Manifest m;
  m.command = "campaign";
  for (const CampaignCombination& c : campaign.combinations)
    m.scenarios.push_back({c.scenario, c.scenario_file, c.setting, c.yaml});
  std::set<std::uint64_t> seeds;
  std::vector<std::string> laws;
  for (const CampaignRun& r : campaign.runs) {
    seeds.insert(r.seed);
    if (std::find(laws.begin(), laws.end(), r.method) == laws.end()) laws.push_back(r.method);
  }
  m.seeds.assign(seeds.begin(), seeds.end());
  m.guidance = laws;
  m.extra["campaign"] = campaign.name;
  m.extra["campaign_file"] = campaign.file;
  m.extra["quick"] = campaign.quick;
  m.extra["runs"] = campaign.runs.size();
  return manifest_json(m);
}

CampaignSummary run_campaign(const Campaign& campaign, const GuidanceRegistry& registry,
                             const CampaignOptions& options) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir;
  if (options.check_folder) prepare_campaign_folder(dir, options.resume);
  ensure_writable_directory(dir);
  const bool any_trajectory = options.write_trajectories &&
                              std::any_of(campaign.runs.begin(), campaign.runs.end(),
                                          [](const CampaignRun& r) { return r.record_trajectory; });
  if (any_trajectory) ensure_writable_directory(dir / "trajectories");
  // Temporaries of a campaign that was killed while it wrote (NAME.tmp.PID) are not results.
  std::size_t stale = remove_stale_temporaries(dir);
  if (fs::is_directory(dir / "trajectories"))
    stale += remove_stale_temporaries(dir / "trajectories");
  if (stale > 0)
    std::cerr << "campaign: removed " << stale << " unfinished temporar"
              << (stale == 1 ? "y" : "ies") << " of a campaign that was killed\n";

  const std::size_t n = campaign.runs.size();
  std::vector<std::optional<std::string>> rows(n);
  std::vector<double> wall(n, std::nan(""));
  std::vector<char> success(n, 0);
  const std::size_t columns = campaign_columns().size();
  // A shard's campaign holds some of the runs: rows are found by run index, kept by position.
  std::map<std::size_t, std::size_t> position;
  for (std::size_t i = 0; i < n; ++i) position[campaign.runs[i].index] = i;

  // What a previous attempt finished: runs.csv (+ timing.csv) and the journal of the last one.
  std::size_t reused = 0;
  if (options.resume) {
    std::map<std::size_t, double> timing;
    if (std::ifstream t(dir / "timing.csv"); t) {
      std::string line;
      std::getline(t, line);
      while (std::getline(t, line)) {
        const auto f = split_csv_line(line);
        if (f.size() == 2 && is_index(f[0]))
          timing[std::stoul(f[0])] = std::strtod(f[1].c_str(), nullptr);
      }
    }
    // Fields are found by their column's name. A file whose header is not this version's
    // columns is not read at all: its rows could not be copied into runs.csv as they are.
    const std::vector<std::string>& names = campaign_columns();
    const std::size_t run_column = campaign_column("run");
    const std::size_t status_column = campaign_column("status");
    const std::size_t hash_column = campaign_column("config_hash");
    const auto take = [&](const std::vector<std::string>& f, const std::string& row, double w) {
      if (f.size() != columns || !is_index(f[run_column])) return;
      const auto at = position.find(std::stoul(f[run_column]));
      if (at == position.end()) return;  // not a run of this campaign (or shard)
      const std::size_t i = at->second;
      if (f[hash_column] != campaign.runs[i].hash) return;  // another configuration: redo
      if (!rows[i]) ++reused;
      rows[i] = row;
      wall[i] = w;
      success[i] = f[status_column] == "completed";
    };
    for (const char* name : {"runs.csv", "journal.csv"}) {
      const bool is_journal = std::string(name) == "journal.csv";
      std::ifstream in(dir / name);
      std::string line;
      if (!std::getline(in, line)) continue;
      std::vector<std::string> header = split_csv_line(line);
      // The journal's last field is the wall time.
      if (is_journal && !header.empty() && header.back() == "wall_time_s") header.pop_back();
      if (header != names) continue;
      while (std::getline(in, line)) {
        std::vector<std::string> f = split_csv_line(line);
        if (is_journal) {
          // A torn last line has the wrong count.
          if (f.size() != columns + 1) continue;
          const double w = std::strtod(f.back().c_str(), nullptr);
          const std::string row = line.substr(0, line.rfind(','));
          f.pop_back();
          take(f, row, w);
        } else {
          const std::size_t i =
              f.size() == columns && is_index(f[run_column]) ? std::stoul(f[run_column]) : SIZE_MAX;
          take(f, line, timing.count(i) ? timing[i] : std::nan(""));
        }
      }
    }
  }

  std::string header;
  for (std::size_t i = 0; i < columns; ++i) header += (i ? "," : "") + campaign_columns()[i];

  // The journal restarts with what was kept, then grows one flushed line per finished run.
  {
    std::string journal = header + ",wall_time_s\n";
    for (std::size_t i = 0; i < n; ++i)
      if (rows[i]) journal += *rows[i] + "," + csv_number(wall[i]) + "\n";
    write_file_atomically(dir / "journal.csv", journal);
  }
  std::FILE* journal = std::fopen((dir / "journal.csv").c_str(), "a");
  if (!journal)
    throw std::runtime_error("cannot append to '" + (dir / "journal.csv").string() + "'");
  // On SIGINT or SIGTERM every finished run is in the journal (whole lines: they are written
  // under the write gate), and --resume goes on from there.
  std::atomic<std::size_t> journaled{reused};
  const InterruptCleanup on_interrupt([&] {
    std::error_code ec;
    if (!fs::exists(dir / "journal.csv", ec))
      return "the campaign's results in '" + dir.string() + "' are complete";
    return std::to_string(journaled.load()) + " of " + std::to_string(n) + " runs are kept in '" +
           (dir / "journal.csv").string() +
           "'; run the same command with --resume to fly the others";
  });

  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < n; ++i)
    if (!rows[i]) pending.push_back(i);

  // Each combination that still has runs to fly is prepared (planned) once, here, before any
  // run: its runs then fly copies of one prepared scenario, on any number of threads.
  std::vector<PreparedScenario> prepared(campaign.combinations.size());
  if (options.prepare) {
    std::vector<char> needed(campaign.combinations.size(), 0);
    for (const std::size_t i : pending) needed[campaign.runs[i].combination] = 1;
    for (std::size_t c = 0; c < prepared.size(); ++c) {
      if (!needed[c]) continue;
      const CampaignCombination& combo = campaign.combinations[c];
      try {
        Scenario sc = combo.resolved ? combo.resolved->copy()
                                     : parse_scenario(combo.yaml, combo.scenario_file);
        options.prepare(sc);
        prepared[c].scenario = std::make_shared<const SharedScenario>(std::move(sc));
      } catch (const std::exception& e) {
        prepared[c].error = e.what();
      }
    }
  }

  // On a terminal one line redrawn in place; elsewhere (a log, `| tee`) plain lines, every 10 s
  // (auto) or every second (always).
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const bool show = options.progress != CampaignOptions::Progress::Never;
  const auto interval = tty ? std::chrono::milliseconds(200)
                        : options.progress == CampaignOptions::Progress::Always
                            ? std::chrono::milliseconds(1000)
                            : std::chrono::milliseconds(10000);
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::size_t failed_now = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (rows[i] && !success[i]) ++failed_now;
  std::exception_ptr fatal;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(20);

  const auto print_progress = [&](bool final_line) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left =
        done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(pending.size() - done)
                 : 0.0;
    std::cerr << fmt::format(
        "{}campaign '{}': {}/{} runs, {} failed, {:.1f} s elapsed, ~{:.0f} s left{}",
        tty ? "\r\033[K" : "", campaign.name, reused + done, n, failed_now, elapsed, left,
        final_line || !tty ? "\n" : "");
    std::cerr.flush();
  };

  const auto work = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      const std::size_t i = pending[k];
      const CampaignRun& run = campaign.runs[i];
      CampaignRowResult r = run_campaign_entry(
          campaign, run, registry, options.prepare ? &prepared[run.combination] : nullptr);
      std::string trajectory_error;
      if (!r.trajectory_csv.empty() && options.write_trajectories) {
        try {
          const fs::path file =
              dir / "trajectories" / trajectory_name(campaign.combinations[run.combination], run);
          write_file_atomically(file, r.trajectory_csv);
          write_file_atomically(units_path(file), r.trajectory_units);
        } catch (const std::exception& e) {
          trajectory_error = e.what();
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!trajectory_error.empty() && !fatal)
        fatal = std::make_exception_ptr(std::runtime_error(trajectory_error));
      rows[i] = r.row;
      wall[i] = r.wall_time_s;
      success[i] = r.success;
      ++done;
      if (!r.success) ++failed_now;
      const std::string line = r.row + "," + csv_number(r.wall_time_s) + "\n";
      {
        const WriteGuard whole_line;
        std::fputs(line.c_str(), journal);
        std::fflush(journal);
        ++journaled;
      }
      if (show && std::chrono::steady_clock::now() - last_print > interval) {
        last_print = std::chrono::steady_clock::now();
        print_progress(false);
      }
    }
  };

  // Nothing may leave a worker: an exception stops the campaign (the journal keeps what ran).
  const auto worker = [&] {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!fatal) fatal = std::current_exception();
      next = pending.size();
    }
  };

  unsigned threads =
      options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = static_cast<unsigned>(
      std::min<std::size_t>(threads, std::max<std::size_t>(pending.size(), 1)));
  // The calling thread is one of the workers. Where the system cannot start as many threads as
  // asked (a process or memory limit), the campaign goes on with those it could start: the rows
  // do not depend on the number of threads.
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      std::cerr << "campaign: warning: could start only " << pool.size() + 1 << " of " << threads
                << " threads (" << e.what() << "); going on with " << pool.size() + 1 << "\n";
      break;
    }
  }
  worker();
  for (auto& t : pool) t.join();
  std::fclose(journal);
  if (fatal) std::rethrow_exception(fatal);

  std::string runs_csv = header + "\n";
  std::string timing_csv = "run,wall_time_s\n";
  CampaignSummary summary;
  summary.total = n;
  summary.reused = reused;
  summary.ran = done;
  for (std::size_t i = 0; i < n; ++i) {
    runs_csv += *rows[i] + "\n";
    timing_csv += std::to_string(campaign.runs[i].index) + "," + csv_number(wall[i]) + "\n";
    if (!success[i]) ++summary.failed;
  }
  {
    // The final phase as one: an interrupt waits for it, so the journal goes only when runs.csv,
    // timing.csv and campaign.yaml are all new.
    std::ifstream in(campaign.file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string saved = relocated_campaign_yaml(text.str(), campaign.file,
                                                      fs::path(campaign.file).parent_path(), dir);
    const std::string manifest = campaign_manifest_json(campaign);
    const WriteGuard final_phase;
    write_file_atomically(dir / "runs.csv", runs_csv);
    write_file_atomically(dir / "runs.units.json", units_json(campaign_columns()));
    write_file_atomically(dir / "timing.csv", timing_csv);
    write_file_atomically(dir / "timing.units.json", units_json({"run", "wall_time_s"}));
    write_file_atomically(dir / "campaign.yaml", saved);
    write_file_atomically(dir / "manifest.json", manifest);
    fs::remove(dir / "journal.csv");
  }
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (show) print_progress(true);
  return summary;
}

}  // namespace wayguide::app
