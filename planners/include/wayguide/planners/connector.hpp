#pragma once
/// @file
/// Connecting places: a collision-free path between every pair of points (the start included),
/// found by OMPL geometric planning in R³, simplified and re-validated.
///
/// A state is valid when it lies inside the workspace bounds and its clearance (distance from the
/// vehicle's sphere to the nearest obstacle surface) is at least
/// `safety_clearance + path_margin`; a motion is valid when the certified segment clearance of
/// clearance.hpp is (exact to `resolution`). The margin is there because the vehicle follows the
/// reference filter's roughly straight path between consecutive waypoints, not the waypoints
/// themselves: it covers the acceptance radius and the tracking error.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wayguide/fields.hpp"
#include "wayguide/sim/environment.hpp"

namespace wayguide::planners {

/// The OMPL planners offered for the all-pairs work.
enum class PlannerKind {
  PrmStar,          ///< one PRM* roadmap for all pairs (multi-query; the default)
  RrtStar,          ///< one RRT* run per pair
  InformedRrtStar,  ///< one Informed RRT* run per pair
  BitStar,          ///< one BIT* run per pair
};
const char* to_string(PlannerKind kind);
/// Throws std::invalid_argument naming the accepted names.
PlannerKind planner_kind_from_string(const std::string& name);

/// The planners' names in files, in the order the documentation lists them: the one list that
/// to_string(), planner_kind_from_string() and the `planning.planner` key read.
inline const FieldChoices<PlannerKind>& planner_kinds() {
  static const FieldChoices<PlannerKind> kinds = {
      {"prm_star", PlannerKind::PrmStar},
      {"rrt_star", PlannerKind::RrtStar},
      {"informed_rrt_star", PlannerKind::InformedRrtStar},
      {"bit_star", PlannerKind::BitStar}};
  return kinds;
}

struct ConnectorParams {
  PlannerKind planner = PlannerKind::PrmStar;
  double path_margin = 0.15;  ///< clearance required on top of safety_clearance while planning, m
  double resolution = 0.001;  ///< accuracy of the segment clearance check, m
  /// PRM*: milestones sampled before the places are joined in; doubled while a place is
  /// unconnected, up to max_roadmap_samples.
  std::size_t roadmap_samples = 1500;
  std::size_t max_roadmap_samples = 24000;
  /// RRT*, Informed RRT*, BIT*: iterations per pair (the deterministic budget).
  std::size_t iterations_per_pair = 2000;
  /// Wall-clock cap on connecting, s. The sample and iteration budgets decide the result; this only
  /// bounds it, and a search it cuts short is no longer reproducible (the result says so).
  double time_budget = 30.0;
  bool simplify = true;  ///< OMPL shortcutting and vertex reduction, then greedy string pulling

  /// The fields, once (wayguide/fields.hpp), from which validate(), the reader of a scenario's
  /// `planning` section and the table in docs/planning.md follow, in the order the reader reads
  /// them. max_roadmap_samples has no rule of its own: it must be >= roadmap_samples, which
  /// validate() checks by hand, and the reader raises its default to roadmap_samples.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.choice({"planner", "", "PRM*: one roadmap for all pairs; the others: one run per pair"},
             self.planner, planner_kinds());
    v.field({"path_margin", "m", "clearance required on top of safety_clearance while planning",
             FieldRule::NonNegative},
            self.path_margin);
    v.field({"resolution", "m", "accuracy of the segment clearance check", FieldRule::Positive},
            self.resolution);
    v.field({"roadmap_samples", "",
             "PRM*: milestones sampled before the places are joined in; doubled while a place "
             "is unconnected",
             FieldRule::Positive},
            self.roadmap_samples);
    v.field({"max_roadmap_samples", "",
             "PRM*: the most milestones; >= roadmap_samples (absent: at least roadmap_samples)"},
            self.max_roadmap_samples);
    v.field({"iterations_per_pair", "",
             "RRT*, Informed RRT*, BIT*: iterations per pair (the deterministic budget)",
             FieldRule::Positive},
            self.iterations_per_pair);
    v.field({"time_budget", "s",
             "wall-clock cap on connecting; a search it cuts short is not reproducible",
             FieldRule::Positive},
            self.time_budget);
    v.field({"simplify", "", "OMPL shortcutting and vertex reduction, then greedy string pulling"},
            self.simplify);
  }

  /// Throws std::invalid_argument naming the field and the bad value
  /// ("planning.resolution must be > 0, got 0").
  void validate() const;
};

/// A collision-free polyline from one point to another.
struct Leg {
  std::vector<Vector3> path;   ///< vertices, both ends included, m
  double length = 0.0;         ///< m
  double min_clearance = 0.0;  ///< certified lower bound on the clearance along it, m
};

/// Legs between every ordered pair of points; point 0 is the start.
struct ConnectionTable {
  std::size_t size = 0;
  std::vector<Leg> legs;               ///< size × size, row-major; legs[i*size+i] is empty
  Eigen::MatrixXd length;              ///< path lengths, m (symmetric, zero diagonal)
  std::size_t roadmap_milestones = 0;  ///< PRM* only
  bool cut_by_time_budget = false;
  double seconds = 0.0;  ///< wall-clock time spent connecting

  const Leg& leg(std::size_t from, std::size_t to) const { return legs[from * size + to]; }
};

/// A point no path reaches within the budget; `from` and `to` index the points given.
class UnreachableError : public std::runtime_error {
 public:
  UnreachableError(std::size_t from, std::size_t to, const std::string& what)
      : std::runtime_error(what), from_(from), to_(to) {}
  std::size_t from() const { return from_; }
  std::size_t to() const { return to_; }

 private:
  std::size_t from_;
  std::size_t to_;
};

/// The role "connect a set of points pairwise". Input: points (m, ground frame), each already a
/// valid state. Output: the table of legs. Throws UnreachableError when a pair stays unconnected.
class Connector {
 public:
  virtual ~Connector() = default;
  virtual ConnectionTable connect(const std::vector<Vector3>& points) = 0;
};

/// The connector for `params.planner`. Randomness comes from OMPL's global generator: call
/// ompl_seed() first (plan_mission() does) and keep planning on one thread.
std::unique_ptr<Connector> make_connector(const Environment& environment,
                                          const ConnectorParams& params);

/// Seeds OMPL's global random number generator (ompl::RNG::setSeed, global in OMPL 1.5). Every
/// generator OMPL creates afterwards draws its seed from it in creation order, so one call per
/// planning run, before any planner is created, makes the run reproducible. A seed of 0 becomes 1.
void ompl_seed(std::uint32_t seed);

/// The distance from a point to the nearest obstacle a valid state needs, m:
/// vehicle_radius + safety_clearance + path_margin.
double required_distance(const Environment& environment, const ConnectorParams& params);

/// The workspace the planner samples: the environment's bounds, or without them the box around
/// `points` and the obstacles, padded by 1 m.
std::pair<Vector3, Vector3> planning_bounds(const Environment& environment,
                                            const std::vector<Vector3>& points);

}  // namespace wayguide::planners
