// Disturbance types as scenario files name them. Add a type: one branch here and its class in
// sim/; docs/scenarios.md lists the keys.
#include "wayguide/io/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"

#include <limits>

namespace wayguide::io {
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

}  // namespace

std::unique_ptr<Disturbance> build_disturbance_term(YamlMap& map) {
  const std::string type = map.choice("type", "", {"none", "sinusoid", "constant", "step"});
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
  }
  map.finish();
  return d;
}

}  // namespace wayguide::io
