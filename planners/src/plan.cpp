#include "wayguide/planners/plan.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "wayguide/planners/clearance.hpp"

namespace wayguide::planners {
namespace {

using Clock = std::chrono::steady_clock;

std::string describe(const PlanProblem& problem, std::size_t index) {
  std::ostringstream out;
  const Place& place = problem.places[index];
  out << "place " << index + 1;
  if (!place.name.empty()) out << " '" << place.name << "'";
  out << " at (" << place.pose.position_g.x() << ", " << place.pose.position_g.y() << ", "
      << place.pose.position_g.z() << ")";
  return out.str();
}

std::string describe_point(const PlanProblem& problem, std::size_t point) {
  if (point == 0) {
    std::ostringstream out;
    out << "the start (" << problem.start.position_g.x() << ", " << problem.start.position_g.y()
        << ", " << problem.start.position_g.z() << ")";
    return out.str();
  }
  return describe(problem, point - 1);
}

void check_point(const PlanProblem& problem, const PlanOptions& options, const Vector3& p,
                 const std::string& what) {
  const Environment& env = problem.environment;
  if (!p.allFinite()) throw std::invalid_argument(what + " is not finite");
  const auto [low, high] = planning_bounds(env, {p});
  if (env.bounds && !env.inside_bounds(p)) {
    std::ostringstream msg;
    msg << what << " is outside environment.bounds [" << low.transpose() << "] .. ["
        << high.transpose() << "]";
    throw std::invalid_argument(msg.str());
  }
  if (env.obstacles.empty()) return;
  const std::size_t k = nearest_obstacle(env, p);
  const double distance = signed_distance(env.obstacles[k], p);
  const double needed = required_distance(env, options.connector);
  if (distance < needed) {
    std::ostringstream msg;
    msg << what;
    if (distance < 0.0)
      msg << " is inside obstacle " << k << " (" << obstacle_kind(env.obstacles[k]) << ")";
    else
      msg << " is " << distance << " m from obstacle " << k << " ("
          << obstacle_kind(env.obstacles[k]) << ")";
    msg << "; it needs at least " << needed << " m (vehicle_radius " << env.vehicle_radius
        << " + safety_clearance " << env.safety_clearance << " + planning.path_margin "
        << options.connector.path_margin << ")";
    throw std::invalid_argument(msg.str());
  }
}

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

const char* to_string(IntermediateHeading mode) {
  return choice_name(intermediate_headings(), mode);
}

void PlanOptions::validate() const {
  connector.validate();
  ordering.validate();
  if (!(std::isfinite(max_step_length) && max_step_length >= 0.0)) {
    std::ostringstream msg;
    msg << "planning.max_step_length must be >= 0 (0: no limit), got " << max_step_length;
    throw std::invalid_argument(msg.str());
  }
  if (!(std::isfinite(max_heading_step) && max_heading_step >= 0.0)) {
    std::ostringstream msg;
    msg << "planning.max_heading_step must be >= 0 (0: no limit), got " << max_heading_step;
    throw std::invalid_argument(msg.str());
  }
}

std::vector<SequenceWaypoint> split_long_steps(const Waypoint& start,
                                               const std::vector<SequenceWaypoint>& sequence,
                                               double max_step_length, double max_heading_step,
                                               std::size_t max_waypoints) {
  const auto parts_of = [&](const Waypoint& from, const Waypoint& to) {
    double parts = 1.0;
    if (max_step_length > 0.0)
      parts = std::max(
          parts, std::ceil((to.position_g - from.position_g).norm() / max_step_length - 1e-9));
    if (max_heading_step > 0.0)
      parts = std::max(
          parts, std::ceil(std::abs(wrap(to.heading - from.heading)) / max_heading_step - 1e-9));
    return parts;
  };
  // Counted first: a place 5000 km away at 1 m a step would be millions of waypoints.
  double total = 0.0;
  Waypoint previous = start;
  for (const SequenceWaypoint& w : sequence) {
    total += parts_of(previous, w.waypoint);
    previous = w.waypoint;
  }
  if (!(total <= static_cast<double>(max_waypoints))) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "the planned route splits into " << total << " waypoints (steps of at most "
        << max_step_length << " m and " << max_heading_step
        << " rad), more than limits.max_waypoints = " << max_waypoints
        << "; raise planning.max_step_length or limits.max_waypoints";
    throw std::invalid_argument(msg.str());
  }
  std::vector<SequenceWaypoint> out;
  out.reserve(static_cast<std::size_t>(total));
  previous = start;
  for (const SequenceWaypoint& w : sequence) {
    const Vector3 step = w.waypoint.position_g - previous.position_g;
    const double turn = wrap(w.waypoint.heading - previous.heading);
    const auto count = static_cast<std::size_t>(parts_of(previous, w.waypoint));
    for (std::size_t k = 1; k < count; ++k) {
      const double f = static_cast<double>(k) / static_cast<double>(count);
      SequenceWaypoint inserted;
      inserted.waypoint.position_g = previous.position_g + f * step;
      inserted.waypoint.heading = wrap(previous.heading + f * turn);
      out.push_back(inserted);
    }
    out.push_back(w);
    previous = w.waypoint;
  }
  return out;
}

std::vector<Waypoint> PlanResult::waypoints() const {
  std::vector<Waypoint> out;
  out.reserve(sequence.size());
  for (const SequenceWaypoint& w : sequence) out.push_back(w.waypoint);
  return out;
}

void validate_problem(const PlanProblem& problem, const PlanOptions& options) {
  options.validate();
  problem.environment.validate();
  if (problem.places.empty()) throw std::invalid_argument("places: the list of places is empty");
  if (!(std::isfinite(problem.acceptance_radius) && problem.acceptance_radius > 0.0))
    throw std::invalid_argument("waypoints.acceptance_radius must be > 0");
  check_point(problem, options, problem.start.position_g, describe_point(problem, 0));
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < problem.places.size(); ++i) {
    const Place& place = problem.places[i];
    if (!std::isfinite(place.pose.heading))
      throw std::invalid_argument(describe(problem, i) + ": the heading is not finite");
    check_point(problem, options, place.pose.position_g, describe(problem, i));
    if (!place.name.empty()) {
      const auto [it, fresh] = names.emplace(place.name, i);
      if (!fresh)
        throw std::invalid_argument("places: " + describe(problem, i) + " has the same name as " +
                                    describe(problem, it->second));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double gap = (place.pose.position_g - problem.places[j].pose.position_g).norm();
      if (gap < 2.0 * problem.acceptance_radius) {
        std::ostringstream msg;
        msg << "places: " << describe(problem, i) << " overlaps " << describe(problem, j) << " ("
            << gap << " m apart, less than twice the acceptance radius "
            << problem.acceptance_radius << " m)";
        throw std::invalid_argument(msg.str());
      }
    }
  }
  if (problem.final_place && *problem.final_place >= problem.places.size()) {
    std::ostringstream msg;
    msg << "places.final: index " << *problem.final_place + 1 << " is not one of the "
        << problem.places.size() << " places";
    throw std::invalid_argument(msg.str());
  }
}

std::vector<SequenceWaypoint> trackable_sequence(const PlanProblem& problem,
                                                 const std::vector<std::size_t>& order,
                                                 const std::vector<Leg>& legs,
                                                 IntermediateHeading mode) {
  std::vector<SequenceWaypoint> out;
  double heading = problem.start.heading;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Place& place = problem.places[order[k]];
    const std::vector<Vector3>& path = legs[k].path;
    for (std::size_t v = 1; v + 1 < path.size(); ++v) {
      SequenceWaypoint w;
      w.waypoint.position_g = path[v];
      if (mode == IntermediateHeading::NextPlace) {
        heading = place.pose.heading;
      } else {
        const Eigen::Vector2d along = (path[v] - path[v - 1]).head<2>();
        // A vertical segment has no direction of travel: keep the heading held so far.
        if (along.norm() > 1e-6) heading = std::atan2(along.y(), along.x());
      }
      w.waypoint.heading = wrap(heading);
      out.push_back(w);
    }
    SequenceWaypoint w;
    w.waypoint = place.pose;
    w.place = order[k];
    heading = place.pose.heading;
    out.push_back(w);
  }
  return out;
}

PlanResult plan_mission(const PlanProblem& problem, const PlanOptions& options) {
  validate_problem(problem, options);
  const auto started = Clock::now();
  ompl_seed(options.seed);

  std::vector<Vector3> points{problem.start.position_g};
  for (const Place& place : problem.places) points.push_back(place.pose.position_g);

  PlanResult result;
  result.seed = options.seed;
  result.planner = to_string(options.connector.planner);
  result.required_clearance = problem.environment.safety_clearance + options.connector.path_margin;

  ConnectionTable table;
  try {
    table = make_connector(problem.environment, options.connector)->connect(points);
  } catch (const UnreachableError& e) {
    std::ostringstream msg;
    msg << "no collision-free path from " << describe_point(problem, e.from()) << " to "
        << describe_point(problem, e.to()) << " was found (" << e.what()
        << "); check that it is not walled in, or raise planning.max_roadmap_samples, "
           "planning.iterations_per_pair or planning.time_budget";
    throw UnreachableError(e.from(), e.to(), msg.str());
  }
  result.connect_seconds = table.seconds;
  result.roadmap_milestones = table.roadmap_milestones;
  result.cut_by_time_budget = table.cut_by_time_budget;

  const auto order_started = Clock::now();
  std::optional<std::size_t> final_node;
  if (problem.final_place) final_node = *problem.final_place + 1;
  const Ordering ordering = order_visits(table.length, final_node, options.ordering);
  result.order_seconds = std::chrono::duration<double>(Clock::now() - order_started).count();

  // The straight-line bound: no path is shorter than the straight segment between its ends, so
  // no order's total is shorter than the best order over straight-line distances.
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd straight(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      straight(i, j) =
          (points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).norm();
  const Ordering straight_best = points.size() - 1 <= options.ordering.exact_limit
                                     ? order_exact(straight, final_node)
                                     : order_heuristic(straight, final_node);
  result.straight_lower_bound = straight_best.cost;
  result.straight_length_in_order = order_cost(straight, ordering.order);
  result.exact = ordering.exact;
  result.total_length = ordering.cost;

  std::size_t previous = 0;
  for (std::size_t node : ordering.order) {
    result.order.push_back(node - 1);
    result.legs.push_back(table.leg(previous, node));
    previous = node;
  }
  result.sequence = split_long_steps(
      problem.start,
      trackable_sequence(problem, result.order, result.legs, options.intermediate_heading),
      options.max_step_length, options.max_heading_step, options.max_waypoints);

  // What the vehicle flies is the straight segment between consecutive waypoints: certify those.
  result.min_segment_clearance = std::numeric_limits<double>::infinity();
  Vector3 from = problem.start.position_g;
  for (const SequenceWaypoint& w : result.sequence) {
    result.min_segment_clearance =
        std::min(result.min_segment_clearance,
                 segment_clearance(problem.environment, from, w.waypoint.position_g,
                                   options.connector.resolution));
    from = w.waypoint.position_g;
  }
  if (result.min_segment_clearance < result.required_clearance - options.connector.resolution)
    throw std::logic_error("internal error: the waypoint sequence lost the planned clearance");
  result.total_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

std::string plan_table_markdown(const PlanProblem& problem, const PlanResult& result,
                                bool reproducible) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "# Planned mission\n\n";
  out << "| # | place | position (m) | heading (rad) | leg length (m) | straight line (m) | "
         "waypoints |\n|---|---|---|---|---|---|---|\n";
  Vector3 from = problem.start.position_g;
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    const Place& place = problem.places[result.order[k]];
    const Vector3& p = place.pose.position_g;
    out << "| " << k + 1 << " | "
        << (place.name.empty() ? std::to_string(result.order[k] + 1) : place.name) << " | ("
        << p.x() << ", " << p.y() << ", " << p.z() << ") | " << place.pose.heading << " | "
        << result.legs[k].length << " | " << (p - from).norm() << " | "
        << result.legs[k].path.size() - 1 << " |\n";
    from = p;
  }
  out << "\n| quantity | value |\n|---|---|\n";
  out << "| total path length | " << result.total_length << " m |\n";
  out << "| straight lines in the same order | " << result.straight_length_in_order << " m |\n";
  out << "| straight-line lower bound (best order) | " << result.straight_lower_bound << " m ("
      << 100.0 * (result.total_length / result.straight_lower_bound - 1.0) << " % above) |\n";
  out << "| ordering | " << (result.exact ? "exact (Held-Karp)" : "heuristic (NN + 2-opt + Or-opt)")
      << " |\n";
  out << "| waypoints (places + bends) | " << result.sequence.size() << " |\n";
  out << "| min clearance along the segments | " << result.min_segment_clearance
      << " m (planned for " << result.required_clearance << " m) |\n";
  out << "| planner | " << result.planner;
  if (result.roadmap_milestones > 0) out << ", " << result.roadmap_milestones << " milestones";
  out << ", seed " << result.seed << " |\n";
  if (!reproducible) {
    out << "| planning time | " << result.total_seconds << " s (connecting "
        << result.connect_seconds << " s, ordering " << result.order_seconds << " s) |\n";
  }
  if (result.cut_by_time_budget)
    out << "\nThe time budget cut the search short: this plan may not be reproducible.\n";
  return out.str();
}

}  // namespace wayguide::planners
