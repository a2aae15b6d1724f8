import re, shutil, os
os.chdir('/work/wt/house')
shutil.copy('/tmp/house/b/fields.hpp','include/wayguide/fields.hpp')
shutil.copy('/tmp/house/b/field_reader.hpp','include/wayguide/config/field_reader.hpp')
shutil.copy('/tmp/house/b/field_reader.cpp','src/config/field_reader.cpp')
def rep(p, a, b):
    s=open(p).read()
    assert a in s, (p, a[:80])
    s=s.replace(a,b,1); open(p,'w').write(s)

# ---- vehicle
p='include/wayguide/vehicle/params.hpp'
rep(p,'#include "wayguide/math/rotation.hpp"','#include "wayguide/fields.hpp"\n#include "wayguide/math/rotation.hpp"')
rep(p,'''  double time_constant = 0.02;         ///< τ_m of ω̇ = (ω̄ − ω)/τ_m, s

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;''','''  double time_constant = 0.02;         ///< τ_m of ω̇ = (ω̄ − ω)/τ_m, s

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"thrust_coefficient", "N s²", "k_f: a rotor's thrust is k_f ω²", FieldRule::Positive},
            self.thrust_coefficient);
    v.field({"drag_coefficient", "N m s²", "k_τ: its reaction torque is ±k_τ ω²",
             FieldRule::Positive},
            self.drag_coefficient);
    v.field({"min_speed", "rad/s", "slowest spin, below `max_speed`", FieldRule::NonNegative},
            self.min_speed);
    v.field({"max_speed", "rad/s", "fastest spin", FieldRule::Positive}, self.max_speed);
    v.field({"time_constant", "s", "τ_m of ω̇ = (ω̄ − ω)/τ_m", FieldRule::Positive},
            self.time_constant);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;''')
rep(p,'''  RotorParams rotor;

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;''','''  RotorParams rotor;

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"mass", "kg", "m", FieldRule::Positive}, self.mass);
    v.field({"inertia", "kg m²", "diag(J_b); one number sets all three", FieldRule::Positive},
            self.inertia_diagonal);
    v.field({"gravity", "m/s²", "g", FieldRule::Positive}, self.gravity);
    v.field({"arm_length", "m", "l, from the centre to a rotor", FieldRule::Positive},
            self.arm_length);
    v.field({"half_frontal_angle", "rad", "a: rotors at ±a and π ± a from x_b; below pi/2",
             FieldRule::Positive},
            self.half_frontal_angle);
    v.nested("rotor", self.rotor);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;''')
p='src/vehicle/params.cpp'
s=open(p).read()
start=s.index('namespace wayguide {\nnamespace {'); end=s.index('double VehicleParams::hover_rotor_speed')
s=s[:start]+'''namespace wayguide {

void RotorParams::validate() const {
  validate_fields(*this, "rotor");
  if (!(min_speed < max_speed)) {
    std::ostringstream msg;
    msg << "rotor.min_speed must be in [0, max_speed), got " << min_speed;
    throw std::invalid_argument(msg.str());
  }
}

void VehicleParams::validate() const {
  validate_fields(*this, "vehicle");
  if (half_frontal_angle >= 1.5707963267948966) {
    std::ostringstream msg;
    msg << "vehicle.half_frontal_angle must be < pi/2, got " << half_frontal_angle;
    throw std::invalid_argument(msg.str());
  }
  rotor.validate();
  const double max_thrust = 4.0 * rotor.thrust_coefficient * rotor.max_speed * rotor.max_speed;
  if (max_thrust <= mass * gravity) {
    std::ostringstream msg;
    msg << "the rotors cannot lift the vehicle: 4 k_f max_speed^2 = " << max_thrust
        << " N <= m g = " << mass * gravity << " N";
    throw std::invalid_argument(msg.str());
  }
}

'''+s[end:]
open(p,'w').write(s)

# ---- inner loop
p='include/wayguide/control/inner_loop.hpp'
s=open(p).read()
if '#include "wayguide/fields.hpp"' not in s:
    s=s.replace('#include "wayguide/', '#include "wayguide/fields.hpp"\n#include "wayguide/',1)
s=s.replace('''  ThrustMode thrust_mode = ThrustMode::Norm;

  /// Throws std::invalid_argument naming the gain and the bad value.
  void validate() const;''','''  ThrustMode thrust_mode = ThrustMode::Norm;

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    static const FieldChoices<ThrustMode> thrust_modes = {{"norm", ThrustMode::Norm},
                                                          {"projection", ThrustMode::Projection}};
    v.field({"K1", "1/s²", "attitude stiffness of eq. (4), diagonal; one number sets all three",
             FieldRule::Positive, true},
            self.K1);
    v.field({"K2", "1/s", "attitude damping of eq. (4), diagonal", FieldRule::Positive, true},
            self.K2);
    v.field({"K3", "1/s²", "position stiffness of eq. (5), diagonal", FieldRule::Positive, true},
            self.K3);
    v.field({"K4", "1/s", "position damping of eq. (5), diagonal", FieldRule::Positive, true},
            self.K4);
    v.choice({"thrust", "", "`norm`: T = ‖f̄‖; `projection`: T = f̄·z_b"}, self.thrust_mode,
             thrust_modes);
  }

  /// Throws std::invalid_argument naming the gain and the bad value.
  void validate() const;''')
open(p,'w').write(s)
p='src/control/inner_loop.cpp'
s=open(p).read()
start=s.index('namespace wayguide {\nnamespace {'); end=s.index('CascadedInnerLoop::CascadedInnerLoop')
s=s[:start]+'''namespace wayguide {

void InnerLoopGains::validate() const { validate_fields(*this, "inner_loop"); }

'''+s[end:]
open(p,'w').write(s)

# ---- reference filter, supervisor
p='include/wayguide/guidance/reference_filter.hpp'
s=open(p).read()
s=s.replace('''struct ReferenceFilterParams {
  double pole = 1.0;  ///< p, rad/s (> 0)
  void validate() const;''','''struct ReferenceFilterParams {
  double pole = 1.0;  ///< p, rad/s (> 0)

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"pole", "rad/s", "p: the reference filter's triple pole", FieldRule::Positive},
            self.pole);
  }
  void validate() const;''')
s=s.replace('#include <', '#include "wayguide/fields.hpp"\n#include <',1) if '#include "wayguide/fields.hpp"' not in s else s
open(p,'w').write(s)
p='src/guidance/reference_filter.cpp'
rep(p,'''void ReferenceFilterParams::validate() const {
  if (!(std::isfinite(pole) && pole > 0.0)) {
    std::ostringstream msg;
    msg << "reference.pole must be > 0, got " << pole;
    throw std::invalid_argument(msg.str());
  }
}''','''void ReferenceFilterParams::validate() const { validate_fields(*this, "reference"); }''')
p='include/wayguide/guidance/waypoint_supervisor.hpp'
s=open(p).read()
s=s.replace('''struct SupervisorParams {
  double acceptance_radius = 0.10;  ///< m
  double heading_tolerance = 0.05;  ///< rad
  void validate() const;''','''struct SupervisorParams {
  double acceptance_radius = 0.10;  ///< m
  double heading_tolerance = 0.05;  ///< rad

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"acceptance_radius", "m", "a waypoint is reached within this distance",
             FieldRule::Positive},
            self.acceptance_radius);
    v.field({"heading_tolerance", "rad", "... and within this heading error",
             FieldRule::Positive},
            self.heading_tolerance);
  }
  void validate() const;''')
s=s.replace('#include "wayguide/', '#include "wayguide/fields.hpp"\n#include "wayguide/',1) if '#include "wayguide/fields.hpp"' not in s else s
open(p,'w').write(s)
p='src/guidance/waypoint_supervisor.cpp'
s=open(p).read()
start=s.index('void SupervisorParams::validate() const {'); end=s.index('}\n\n',start)+3
s=s[:start]+'void SupervisorParams::validate() const { validate_fields(*this, "waypoints"); }\n\n'+s[end:]
open(p,'w').write(s)

# ---- divergence, measurement
p='include/wayguide/sim/simulator.hpp'
rep(p,'''  double max_fallback_fraction = 0.5;
};''','''  double max_fallback_fraction = 0.5;

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"max_tracking_error", "m", "`‖r − η_{1:3}‖` past this ends the run `diverged`",
             FieldRule::Positive},
            self.max_tracking_error);
    v.field({"max_tilt", "rad", "the same for the angle between z_b and z_g", FieldRule::Positive},
            self.max_tilt);
    v.field({"max_fallback_fraction", "",
             "a run that would end `completed` or `timed_out` ends `degraded` when its "
             "guidance's solver (the MPC's Ipopt) fell back on more than this fraction of its "
             "decisions; laws without a solver are never degraded",
             FieldRule::Fraction},
            self.max_fallback_fraction);
  }
};''')
p='src/sim/simulator.cpp'
rep(p,'''  if (!positive(divergence.max_tracking_error)) fail("divergence.max_tracking_error must be > 0");
  if (!positive(divergence.max_tilt)) fail("divergence.max_tilt must be > 0");
  if (!(divergence.max_fallback_fraction >= 0.0 && divergence.max_fallback_fraction <= 1.0)) {
    std::ostringstream msg;
    msg << "divergence.max_fallback_fraction must be in [0, 1], got "
        << divergence.max_fallback_fraction;
    fail(msg.str());
  }''','''  validate_fields(divergence, "divergence");''')
p='include/wayguide/sim/measurement.hpp'
rep(p,'''  double delay = 0.0;  ///< s; rounded to whole guidance steps by when measure() is called
''','''  double delay = 0.0;  ///< s; rounded to whole guidance steps by when measure() is called

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"position_noise", "m", "σ of each position component", FieldRule::NonNegative},
            self.position_noise);
    v.field({"velocity_noise", "m/s", "σ of each velocity component", FieldRule::NonNegative},
            self.velocity_noise);
    v.field({"heading_noise", "rad", "σ of ψ", FieldRule::NonNegative}, self.heading_noise);
    v.field({"heading_rate_noise", "rad/s", "σ of ψ̇", FieldRule::NonNegative},
            self.heading_rate_noise);
    v.field({"delay", "s", "age of what the guidance sees, in whole guidance steps",
             FieldRule::NonNegative},
            self.delay);
  }
''')
s=open(p).read()
if '#include "wayguide/fields.hpp"' not in s:
    s=s.replace('#include "wayguide/', '#include "wayguide/fields.hpp"\n#include "wayguide/',1); open(p,'w').write(s)
p='src/sim/measurement.cpp'
s=open(p).read()
start=s.index('void MeasurementParams::validate() const {'); end=s.index('bool MeasurementParams::ideal()')
s=s[:start]+'void MeasurementParams::validate() const { validate_fields(*this, "measurement"); }\n\n'+s[end:]
open(p,'w').write(s)

# ---- limits
p='include/wayguide/scenario/scenario.hpp'
rep(p,'''  double max_place_distance = 50000.0;   ///< m, the farthest a place may lie from home
};''','''  double max_place_distance = 50000.0;   ///< m, the farthest a place may lie from home

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules, docs.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"max_steps", "", "most simulation steps: `duration` (or `time_limit`) / `step`",
             FieldRule::Positive},
            self.max_steps);
    v.field({"max_waypoints", "", "most waypoints, listed or planned (after splitting long steps)",
             FieldRule::Positive},
            self.max_waypoints);
    v.field({"max_places", "",
             "most places to plan a route through (the order looks at every pair)",
             FieldRule::Positive},
            self.max_places);
    v.field({"max_place_distance", "m",
             "the farthest a place may lie from the start (a mission file's waypoint from home)",
             FieldRule::Positive},
            self.max_place_distance);
  }
};''')

# ---- scenario reader
p='src/scenario/scenario.cpp'
s=open(p).read()
start=s.index('VehicleParams read_vehicle(YamlMap map) {'); end=s.index('std::vector<Waypoint> read_waypoint_list(')
s=s[:start]+'''VehicleParams read_vehicle(YamlMap map) {
  VehicleParams v;
  config::read_fields(map, v);
  map.finish();
  try {
    v.validate();
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
  return v;
}

// A section that is one parameter struct.
template <class T>
T read_section(YamlMap map, T value = T{}) {
  config::read_fields(map, value);
  map.finish();
  return value;
}

'''+s[end:]
start=s.index('ScenarioLimits read_limits(YamlMap map) {'); end=s.index('// The number of steps is known')
s=s[:start]+s[end:]
s=s.replace('if (top.has("limits")) sc.limits = read_limits(top.map("limits"));','if (top.has("limits")) sc.limits = read_section<ScenarioLimits>(top.map("limits"));')
a='''    YamlMap d = top.map("divergence");
    sc.sim.divergence.max_tracking_error =
        d.positive("max_tracking_error", sc.sim.divergence.max_tracking_error);
    sc.sim.divergence.max_tilt = d.positive("max_tilt", sc.sim.divergence.max_tilt);
    sc.sim.divergence.max_fallback_fraction =
        d.nonnegative("max_fallback_fraction", sc.sim.divergence.max_fallback_fraction);
    if (sc.sim.divergence.max_fallback_fraction > 1.0)
      d.fail("max_fallback_fraction", "must be in [0, 1]");
    d.finish();'''
assert a in s
s=s.replace(a,'''    sc.sim.divergence = read_section<DivergenceParams>(top.map("divergence"));''')
a='''  sc.sim.inner_loop = read_inner_loop(top.map("inner_loop"));
  {
    YamlMap r = top.map("reference");
    sc.sim.reference.pole = r.positive("pole", 1.0);
    r.finish();
  }
  {
    YamlMap w = top.map("waypoints");
    sc.sim.supervisor.acceptance_radius = w.positive("acceptance_radius", 0.10);
    sc.sim.supervisor.heading_tolerance = w.positive("heading_tolerance", 0.05);'''
assert a in s
s=s.replace(a,'''  sc.sim.inner_loop = read_section<InnerLoopGains>(top.map("inner_loop"));
  sc.sim.reference = read_section<ReferenceFilterParams>(top.map("reference"));
  {
    YamlMap w = top.map("waypoints");
    config::read_fields(w, sc.sim.supervisor);''')
a=s[s.index('MeasurementParams read_measurement(YamlMap m) {'):s.index('void allow_extra_scenario_key')]
s=s.replace(a,'''MeasurementParams read_measurement(YamlMap m) { return read_section<MeasurementParams>(m); }

''')
s=s.replace('#include "wayguide/scenario/model_file.hpp"','#include "wayguide/config/field_reader.hpp"\n#include "wayguide/scenario/model_file.hpp"')
open(p,'w').write(s)
print('applied')
p='include/wayguide/config/yaml_util.hpp'
rep(p,'''  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);''','''  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);''')
s=open(p).read()
if '#include <vector>' not in s:
    s=s.replace('#include <string>\n','#include <string>\n#include <vector>\n',1); open(p,'w').write(s)
p='src/config/yaml_util.cpp'
rep(p,'''std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            std::initializer_list<const char*> allowed) {
  std::string s = string(key, fallback);
  for (const char* a : allowed)
    if (s == a) return s;
  std::string list;
  for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  fail(key, "must be one of " + list + ", got '" + s + "'");
}''','''std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            std::initializer_list<const char*> allowed) {
  return choice(key, fallback, std::vector<std::string>(allowed.begin(), allowed.end()));
}

std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) {
  std::string s = string(key, fallback);
  for (const std::string& a : allowed)
    if (s == a) return s;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of " + list + ", got '" + s + "'");
}''')
print('yaml ok')
shutil.copy('/tmp/house/b/field_tables.hpp','include/wayguide/scenario/field_tables.hpp')
shutil.copy('/tmp/house/b/field_tables.cpp','src/scenario/field_tables.cpp')
shutil.copy('/tmp/house/b/field_tables_test.cpp','tests/io/field_tables_test.cpp')
print('tables ok')
p='docs/scenarios.md'
s=open(p).read()
lines=s.split('\n')
drop_prefixes=['| `divergence.','| `vehicle.','| `inner_loop.','| `reference.pole`','| `waypoints.acceptance_radius`','| `waypoints.heading_tolerance`','| `limits.']
kept=[l for l in lines if not any(l.startswith(d) for d in drop_prefixes)]
s='\n'.join(kept)
rep(p,'''| `controller_vehicle` | = `vehicle` |''','''| `divergence`, `vehicle`, `inner_loop`, `reference`, `limits` | | the tables below |
| `controller_vehicle` | = `vehicle` |''')
rep(p,'''| `waypoints.list` | — | list of `[x, y, z, psi]` |''','''| `waypoints.list` | — | list of `[x, y, z, psi]` (`waypoints.acceptance_radius` and `heading_tolerance`: below) |''')
anchor='## Starting off the reference'
block='''### The sections that are one parameter struct

Each table below is generated from the field list that its parameter struct declares once (key,
unit, rule, meaning; the default is the struct's own), the same list that reads the section and
validates it; a test checks that these tables are current (`WAYGUIDE_UPDATE_DOCS=1 ctest -R
FieldTables` rewrites them). A vector given as one number sets every entry.

'''
for name in ['divergence','vehicle','inner_loop','reference','waypoints','limits']:
    block+='<!-- fields: %s -->\n<!-- end fields -->\n\n' % name
rep(p, anchor, block+anchor)
rep(p,'''The same keys as a campaign setting's `measurement:` (docs/campaigns.md)''','''<!-- fields: measurement -->
<!-- end fields -->

The same keys as a campaign setting's `measurement:` (docs/campaigns.md)''')
print('docs ok')
