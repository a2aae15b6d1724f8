// Disturbance types as scenario files name them. Add a type: one branch here and its class in
// sim/; docs/scenarios.md lists the keys.
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/wind.hpp"

#include <limits>

namespace wayguide::scenario {

using config::YamlMap;
namespace {

SinusoidAxes read_axes(YamlMap map, const SinusoidAxes& fallback) {
  SinusoidAxes a = fallback;
  a.amplitude = map.vector("amplitude", a.amplitude, 3);
  a.angular_frequency = map.vector("angular_frequency", a.angular_frequency, 3);
  a.phase = map.vector("phase", a.phase, 3);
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
    c.amplitude = m.vector("amplitude", c.amplitude, 3);
    c.angular_frequency = m.number("angular_frequency", c.angular_frequency);
    c.phase = m.vector("phase", c.phase, 3);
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
  p.w20 = map.nonnegative("w20", p.w20);
  p.altitude = map.positive("altitude", p.altitude);
  p.mean_wind_g = map.vector("mean_wind", p.mean_wind_g, 3);
  p.airspeed = map.number("airspeed", p.airspeed);
  p.min_airspeed = map.positive("min_airspeed", p.min_airspeed);
  p.sample_time = map.positive("sample_time", p.sample_time);
  DragParams drag;
  YamlMap d = map.map("drag");
  drag.air_density = d.positive("air_density", drag.air_density);
  drag.drag_area = d.nonnegative("drag_area", drag.drag_area);
  drag.linear_coefficient = d.nonnegative("linear_coefficient", drag.linear_coefficient);
  d.finish();
  try {
    return std::make_unique<DrydenWind>(p, drag);
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
}

}  // namespace

std::unique_ptr<Disturbance> build_disturbance_term(YamlMap& map) {
  const std::string type =
      map.choice("type", "", {"none", "sinusoid", "constant", "step", "sum_of_sines", "dryden"});
  std::unique_ptr<Disturbance> d;
  if (type == "none") {
    d = std::make_unique<NoDisturbance>();
  } else if (type == "sinusoid") {
    const SinusoidalDisturbance paper = SinusoidalDisturbance::paper();
    d = std::make_unique<SinusoidalDisturbance>(read_axes(map.map("force"), paper.force()),
                                                read_axes(map.map("torque"), paper.torque()));
  } else if (type == "constant") {
    d = std::make_unique<ConstantDisturbance>(read_wrench(map));
  } else if (type == "step") {
    const double start = map.nonnegative("start_time", 0.0);
    const double end = map.number("end_time", std::numeric_limits<double>::infinity());
    if (!(end > start)) map.fail("end_time", "must be after start_time");
    d = std::make_unique<StepDisturbance>(start, end, read_wrench(map));
  } else if (type == "sum_of_sines") {
    const bool random_phases = map.boolean("random_phases", false);
    d = std::make_unique<SumOfSines>(read_sines(map, "force"), read_sines(map, "torque"),
                                     random_phases);
  } else if (type == "dryden") {
    d = read_dryden(map);
  }
  map.finish();
  return d;
}

}  // namespace wayguide::scenario
