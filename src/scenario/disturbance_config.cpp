// Disturbance types as scenario files name them. Add a type: its class in sim/, its reader here
// and one WAYGUIDE_DISTURBANCE line; docs/scenarios.md lists the keys.
#include "wayguide/config/field_reader.hpp"
#include "wayguide/scenario/disturbance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/wind.hpp"

#include <algorithm>
#include <limits>

namespace wayguide::scenario {

using config::YamlMap;
namespace {

SinusoidAxes read_axes(YamlMap map, const SinusoidAxes& fallback) {
  SinusoidAxes a = fallback;
  config::read_fields(map, a);  // its field list: every key and rule; the defaults are `fallback`
  map.finish();
  return a;
}

Wrench read_wrench(YamlMap& map) {
  Wrench w;
  w.force_g = map.vector("force", w.force_g, 3);
  w.torque_b = map.vector("torque", w.torque_b, 3);
  return w;
}

std::vector<SineComponent> read_sines(YamlMap& parent, const std::string& key) {
  std::vector<SineComponent> out;
  const std::vector<YAML::Node> items = parent.sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    YamlMap m(items[i], parent.file(), parent.path() + "." + key + "[" + std::to_string(i) + "]");
    SineComponent c;
    config::read_fields(m, c);  // its field list: every key, rule and default
    m.finish();
    out.push_back(c);
  }
  return out;
}

// Dryden wind through drag (sim/wind.hpp; docs/campaigns.md).
std::unique_ptr<Disturbance> read_dryden(YamlMap& map) {
  DrydenParams p;
  if (map.has("level") && map.has("w20")) map.fail("w20", "give either level or w20, not both");
  if (map.has("level"))
    p.w20 = wind_speed_at_20ft(
        parse_turbulence_level(map.choice("level", "light", {"light", "moderate", "severe"})));
  else map.node("level");
  config::read_fields(map, p);  // its field list: every key, rule and default (w20: the level's)
  DragParams drag;
  YamlMap d = map.map("drag");
  config::read_fields(d, drag);  // its field list: every key, rule and default
  d.finish();
  try {
    return std::make_unique<DrydenWind>(p, drag);
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
}

std::unique_ptr<Disturbance> read_sinusoid(YamlMap& map) {
  const SinusoidalDisturbance paper = SinusoidalDisturbance::paper();
  return std::make_unique<SinusoidalDisturbance>(read_axes(map.map("force"), paper.force()),
                                                 read_axes(map.map("torque"), paper.torque()));
}

std::unique_ptr<Disturbance> read_step(YamlMap& map) {
  const double start = map.nonnegative("start_time", 0.0);
  const double end = map.number("end_time", std::numeric_limits<double>::infinity());
  if (!(end > start)) map.fail("end_time", "must be after start_time");
  return std::make_unique<StepDisturbance>(start, end, read_wrench(map));
}

std::unique_ptr<Disturbance> read_random_walk(YamlMap& map) {
  RandomWalkParams p;
  config::read_fields(map, p);  // its field list: every key, rule and default
  try {
    return std::make_unique<RandomWalkDisturbance>(p);
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
}

std::unique_ptr<Disturbance> read_sum_of_sines(YamlMap& map) {
  const bool random_phases = map.boolean("random_phases", false);
  return std::make_unique<SumOfSines>(read_sines(map, "force"), read_sines(map, "torque"),
                                      random_phases);
}

}  // namespace

void DisturbanceRegistry::add(DisturbanceType type) {
  for (DisturbanceType& t : types_)
    if (t.name == type.name) {
      t = std::move(type);
      return;
    }
  types_.push_back(std::move(type));
}

std::vector<std::string> DisturbanceRegistry::names() const {
  std::vector<std::string> out;
  for (const DisturbanceType& t : types_) out.push_back(t.name);
  return out;
}

std::unique_ptr<Disturbance> DisturbanceRegistry::build(YamlMap& map) const {
  const std::string type = map.string("type", "");
  const auto it = std::find_if(types_.begin(), types_.end(),
                               [&type](const DisturbanceType& t) { return t.name == type; });
  if (it == types_.end()) {
    std::string list;
    for (const DisturbanceType& t : types_) list += (list.empty() ? "" : ", ") + t.name;
    map.fail("type", "must be one of " + list + ", got '" + type + "'");
  }
  std::unique_ptr<Disturbance> d = it->build(map);
  map.finish();
  return d;
}

}  // namespace wayguide::scenario

// The list of this library's WAYGUIDE_DISTURBANCE lines (generated; cmake/plugins.cmake).
void wayguide_core_disturbances(wayguide::scenario::DisturbanceRegistry& registry);

namespace wayguide::scenario {

DisturbanceRegistry DisturbanceRegistry::with_core_types() {
  DisturbanceRegistry r;
  wayguide_core_disturbances(r);
  return r;
}

std::unique_ptr<Disturbance> build_disturbance_term(YamlMap& map) {
  return DisturbanceRegistry::with_core_types().build(map);
}

}  // namespace wayguide::scenario

// ---- the disturbance types, one registration line each --------------------------------------

namespace ws = wayguide::scenario;

WAYGUIDE_DISTURBANCE(none, {"none", "no disturbance", [](wayguide::config::YamlMap&) {
                              return std::make_unique<wayguide::NoDisturbance>();
                            }});
WAYGUIDE_DISTURBANCE(sinusoid, {wayguide::SinusoidalDisturbance::kName,
                                "a sinusoid per axis (the paper's by default)", ws::read_sinusoid});
WAYGUIDE_DISTURBANCE(constant, {"constant", "a constant force and torque",
                                [](wayguide::config::YamlMap& map) {
                                  return std::make_unique<wayguide::ConstantDisturbance>(
                                      ws::read_wrench(map));
                                }});
WAYGUIDE_DISTURBANCE(step,
                     {"step", "a constant wrench from start_time to end_time", ws::read_step});
WAYGUIDE_DISTURBANCE(sum_of_sines, {wayguide::SumOfSines::kName, "a sum of sinusoids per axis",
                                    ws::read_sum_of_sines});
WAYGUIDE_DISTURBANCE(random_walk, {wayguide::RandomWalkDisturbance::kName,
                                   "a random walk per axis (a bound not known in advance)",
                                   ws::read_random_walk});
WAYGUIDE_DISTURBANCE(dryden, {wayguide::DrydenWind::kName, "Dryden turbulence through drag",
                              ws::read_dryden});
