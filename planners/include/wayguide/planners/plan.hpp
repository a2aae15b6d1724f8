#pragma once
/// @file
/// From an unordered set of places among obstacles to the paper's trackable waypoint sequence
/// (Fig. 1): connect every pair (connector.hpp), order the visits (ordering.hpp), and turn the
/// ordered legs into waypoints (x, y, z, ψ): the places with their headings, plus one waypoint
/// where a leg bends.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wayguide/fields.hpp"
#include "wayguide/guidance/place.hpp"
#include "wayguide/planners/connector.hpp"
#include "wayguide/planners/ordering.hpp"

namespace wayguide::planners {

/// Heading of the waypoints where a leg bends.
enum class IntermediateHeading {
  NextPlace,        ///< hold the heading of the place the leg leads to
  TravelDirection,  ///< face along the segment that arrives at the waypoint
};
const char* to_string(IntermediateHeading mode);

/// The headings' names in files: the one list that to_string() and the
/// `planning.intermediate_heading` key read.
inline const FieldChoices<IntermediateHeading>& intermediate_headings() {
  static const FieldChoices<IntermediateHeading> headings = {
      {"next_place", IntermediateHeading::NextPlace},
      {"travel_direction", IntermediateHeading::TravelDirection}};
  return headings;
}

struct PlanOptions {
  ConnectorParams connector;
  OrderingParams ordering;
  IntermediateHeading intermediate_heading = IntermediateHeading::NextPlace;
  /// Longest step between consecutive waypoints, m, and largest heading change, rad: longer
  /// segments are split evenly (position and heading interpolated, the shorter way round). The
  /// guidance stops at every waypoint and its reference filter takes a step per waypoint, so
  /// this keeps each step near the paper's 1 m and π/6 (docs/model.md §4), where the AGSMC's adaptive
  /// gains stay tame; 0 disables the split.
  double max_step_length = 1.0;
  double max_heading_step = 0.5;
  /// The most waypoints the split sequence may have (a scenario's `limits.max_waypoints`):
  /// more is an error before they are made.
  std::size_t max_waypoints = 100000;
  std::uint32_t seed = 1;  ///< OMPL's generator is seeded with it at the start of plan_mission()

  /// The keys of a scenario's `planning` section, once (wayguide/fields.hpp), in the order the
  /// reader reads them: the seed, the connector's and the ordering's fields (one flat section),
  /// then the sequence's. The reader and the table in docs/planning.md follow from it;
  /// max_waypoints is the scenario's limits.max_waypoints, not a key of its own.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"seed", "", "seeds OMPL's generator (0 counts as 1)"}, self.seed);
    ConnectorParams::visit_fields(self.connector, v);
    OrderingParams::visit_fields(self.ordering, v);
    v.choice({"intermediate_heading", "",
              "heading where a leg bends: the next place's, or along the arriving segment"},
             self.intermediate_heading, intermediate_headings());
    v.field({"max_step_length", "m", "longer steps are split evenly; 0: no split",
             FieldRule::NonNegative},
            self.max_step_length);
    v.field({"max_heading_step", "rad", "larger heading changes are split evenly; 0: no split",
             FieldRule::NonNegative},
            self.max_heading_step);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

struct PlanProblem {
  Environment environment;
  Waypoint start;                          ///< the vehicle's initial pose
  std::vector<Place> places;               ///< to visit, in no particular order
  std::optional<std::size_t> final_place;  ///< index into `places` of a fixed last place
  double acceptance_radius = 0.10;  ///< m, the supervisor's; places closer than twice it overlap
  /// Where the ground frame's origin lies on the earth, for the .plan and WPL files `wayguide
  /// plan` writes: the mission file's home, or `planning.home` (default: PX4's simulation home).
  GeodeticPoint home{47.397742, 8.545594, 488.0};
};

/// One waypoint of the trackable sequence.
struct SequenceWaypoint {
  Waypoint waypoint;
  std::optional<std::size_t> place;  ///< index into PlanProblem::places; empty where a leg bends
};

struct PlanResult {
  std::vector<std::size_t> order;  ///< indices into PlanProblem::places, in visiting order
  std::vector<Leg> legs;           ///< legs[k] ends at places[order[k]]
  std::vector<SequenceWaypoint> sequence;
  double total_length = 0.0;              ///< m
  double straight_length_in_order = 0.0;  ///< straight lines along the same order, m
  double straight_lower_bound = 0.0;   ///< best order over straight lines (no path is shorter), m
  double min_segment_clearance = 0.0;  ///< certified, over consecutive waypoints, m
  double required_clearance = 0.0;     ///< safety_clearance + path_margin, m
  bool exact = false;
  std::string planner;
  std::uint32_t seed = 1;
  std::size_t roadmap_milestones = 0;
  bool cut_by_time_budget = false;
  double connect_seconds = 0.0;
  double order_seconds = 0.0;
  double total_seconds = 0.0;

  std::vector<Waypoint> waypoints() const;
};

/// Bad input, before anything is planned: a place outside the bounds or too near an obstacle (or
/// inside one), overlapping places, duplicate names, a bad fixed final place. Throws
/// std::invalid_argument naming the place, where it is and why.
void validate_problem(const PlanProblem& problem, const PlanOptions& options);

/// Plans. Throws std::invalid_argument for bad input and UnreachableError (message naming both
/// places) when a pair stays unconnected within the budget.
PlanResult plan_mission(const PlanProblem& problem, const PlanOptions& options);

/// The ordered legs as waypoints (exposed for tests): after each leg's interior vertices comes the
/// place it leads to.
std::vector<SequenceWaypoint> trackable_sequence(const PlanProblem& problem,
                                                 const std::vector<std::size_t>& order,
                                                 const std::vector<Leg>& legs,
                                                 IntermediateHeading mode);

/// Splits every step longer than `max_step_length` (m) or turning more than `max_heading_step`
/// (rad) into equal parts; the inserted waypoints lie on the segment, so its clearance holds.
/// A limit of 0 is no limit. Throws std::invalid_argument, before splitting, when the result
/// would hold more than `max_waypoints`.
std::vector<SequenceWaypoint> split_long_steps(
    const Waypoint& start, const std::vector<SequenceWaypoint>& sequence, double max_step_length,
    double max_heading_step, std::size_t max_waypoints = std::numeric_limits<std::size_t>::max());

/// The table of `wayguide plan`: order, leg lengths, totals against the straight-line bound,
/// planning time, exact or heuristic (Markdown).
std::string plan_table_markdown(const PlanProblem& problem, const PlanResult& result,
                                bool reproducible = false);

}  // namespace wayguide::planners
