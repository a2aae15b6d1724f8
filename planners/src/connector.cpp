#include "wayguide/planners/connector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "wayguide/planners/clearance.hpp"

namespace wayguide::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;

/// OMPL informs on every planner call; keep its console to warnings while we plan, and restore
/// the caller's level afterwards (the level is OMPL's, global).
class QuietOmpl {
 public:
  QuietOmpl() : previous_(ompl::msg::getLogLevel()) {
    if (previous_ < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }
  ~QuietOmpl() { ompl::msg::setLogLevel(previous_); }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  ompl::msg::LogLevel previous_;
};

Vector3 to_vector(const ob::State* state) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1], v[2]};
}

void from_vector(const Vector3& p, ob::State* state) {
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  v[0] = p.x();
  v[1] = p.y();
  v[2] = p.z();
}

/// What planning treats as free space; shared by the validity checker and the motion validator.
struct FreeSpace {
  const Environment* environment = nullptr;
  Vector3 low = Vector3::Zero();
  Vector3 high = Vector3::Zero();
  double required_clearance = 0.0;  ///< from the vehicle's sphere, m
  double resolution = 0.001;

  bool inside(const Vector3& p) const {
    return (p.array() >= low.array()).all() && (p.array() <= high.array()).all();
  }
  bool valid(const Vector3& p) const {
    return inside(p) && environment->clearance(p) >= required_clearance;
  }
  bool segment_valid(const Vector3& a, const Vector3& b) const {
    // The bounds are a box: a segment between two points inside stays inside.
    return inside(a) && inside(b) &&
           segment_is_clear(*environment, a, b, required_clearance, resolution);
  }
};

class ClearanceValidityChecker final : public ob::StateValidityChecker {
 public:
  ClearanceValidityChecker(const ob::SpaceInformationPtr& si, const FreeSpace& free)
      : ob::StateValidityChecker(si), free_(free) {}
  bool isValid(const ob::State* state) const override { return free_.valid(to_vector(state)); }
  double clearance(const ob::State* state) const override {
    return free_.environment->clearance(to_vector(state)) - free_.required_clearance;
  }

 private:
  FreeSpace free_;
};

/// Exact motion check (clearance.hpp) in place of OMPL's discrete one.
class SegmentMotionValidator final : public ob::MotionValidator {
 public:
  SegmentMotionValidator(const ob::SpaceInformationPtr& si, const FreeSpace& free)
      : ob::MotionValidator(si), free_(free) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = free_.segment_valid(to_vector(s1), to_vector(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Vector3 a = to_vector(s1);
    const Vector3 b = to_vector(s2);
    if (free_.segment_valid(a, b)) {
      ++valid_;
      return true;
    }
    // Bisect for the last fraction of the motion that is still valid.
    double lo = 0.0, hi = 1.0;
    const double length = (b - a).norm();
    while ((hi - lo) * length > free_.resolution) {
      const double mid = 0.5 * (lo + hi);
      (free_.segment_valid(a, a + mid * (b - a)) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) from_vector(a + lo * (b - a), last_valid.first);
    last_valid.second = lo;
    ++invalid_;
    return false;
  }

 private:
  FreeSpace free_;
};

/// PRM* with its milestone insertion and graph opened up, so that all pairs can be answered from
/// one roadmap without PRM::solve(), which plans on a second thread against the clock.
class Roadmap final : public og::PRM {
 public:
  explicit Roadmap(const ob::SpaceInformationPtr& si) : og::PRM(si, /*starStrategy=*/true) {}
  Vertex add(const ob::State* state) { return addMilestone(si_->cloneState(state)); }
  bool connected(Vertex a, Vertex b) { return sameComponent(a, b); }
  const Graph& graph() const { return g_; }
  const ob::State* state(Vertex v) const { return stateProperty_[v]; }
  double weight(const Edge& e) const { return weightProperty_[e].value(); }
};

struct Workspace {
  ob::SpaceInformationPtr si;
  FreeSpace free;
};

Workspace make_workspace(const Environment& environment, const ConnectorParams& params,
                         const std::vector<Vector3>& points) {
  Workspace w;
  const auto [low, high] = planning_bounds(environment, points);
  w.free.environment = &environment;
  w.free.low = low;
  w.free.high = high;
  w.free.required_clearance = environment.safety_clearance + params.path_margin;
  w.free.resolution = params.resolution;

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int k = 0; k < 3; ++k) {
    bounds.setLow(static_cast<unsigned>(k), low[k]);
    bounds.setHigh(static_cast<unsigned>(k), high[k]);
  }
  space->setBounds(bounds);
  w.si = std::make_shared<ob::SpaceInformation>(space);
  w.si->setStateValidityChecker(std::make_shared<ClearanceValidityChecker>(w.si, w.free));
  w.si->setMotionValidator(std::make_shared<SegmentMotionValidator>(w.si, w.free));
  w.si->setup();
  return w;
}

ob::ProblemDefinitionPtr length_problem(const ob::SpaceInformationPtr& si) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));  // never "good enough": use the whole budget
  pdef->setOptimizationObjective(objective);
  return pdef;
}

double polyline_length(const std::vector<Vector3>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

/// Simplifies (OMPL shortcutting and vertex reduction, then greedy string pulling: from each kept
/// vertex jump to the farthest one a straight valid segment reaches) and certifies the result.
Leg finish_leg(const Workspace& w, std::vector<Vector3> vertices, bool simplify) {
  if (simplify && vertices.size() > 2) {
    og::PathGeometric path(w.si);
    ob::State* s = w.si->allocState();
    for (const Vector3& p : vertices) {
      from_vector(p, s);
      path.append(s);
    }
    w.si->freeState(s);
    og::PathSimplifier simplifier(w.si);
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.reduceVertices(path);
    simplifier.collapseCloseVertices(path);
    vertices.clear();
    for (std::size_t k = 0; k < path.getStateCount(); ++k)
      vertices.push_back(to_vector(path.getState(static_cast<unsigned>(k))));

    std::vector<Vector3> pulled{vertices.front()};
    std::size_t i = 0;
    while (i + 1 < vertices.size()) {
      std::size_t j = vertices.size() - 1;
      while (j > i + 1 && !w.free.segment_valid(vertices[i], vertices[j])) --j;
      pulled.push_back(vertices[j]);
      i = j;
    }
    vertices = std::move(pulled);
  }
  Leg leg;
  leg.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < vertices.size(); ++k) {
    const double clearance =
        segment_clearance(*w.free.environment, vertices[k - 1], vertices[k], w.free.resolution);
    if (!w.free.segment_valid(vertices[k - 1], vertices[k])) {
      std::ostringstream msg;
      msg << "internal error: a planned segment failed re-validation (clearance " << clearance
          << " m, required " << w.free.required_clearance << " m)";
      throw std::logic_error(msg.str());
    }
    leg.min_clearance = std::min(leg.min_clearance, clearance);
  }
  leg.length = polyline_length(vertices);
  leg.path = std::move(vertices);
  return leg;
}

void store_pair(ConnectionTable& table, std::size_t i, std::size_t j, Leg leg) {
  Leg reverse = leg;
  std::reverse(reverse.path.begin(), reverse.path.end());
  table.length(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = leg.length;
  table.length(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = leg.length;
  table.legs[i * table.size + j] = std::move(leg);
  table.legs[j * table.size + i] = std::move(reverse);
}

ConnectionTable empty_table(std::size_t n) {
  ConnectionTable table;
  table.size = n;
  table.legs.resize(n * n);
  table.length = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  return table;
}

void check_points(const Workspace& w, const std::vector<Vector3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!w.free.valid(points[i])) {
      std::ostringstream msg;
      msg << "point " << i << " (" << points[i].transpose()
          << ") is not a valid state: outside the bounds or nearer than "
          << w.free.required_clearance << " m to an obstacle";
      throw std::invalid_argument(msg.str());
    }
  }
}

class RoadmapConnector final : public Connector {
 public:
  RoadmapConnector(const Environment& environment, const ConnectorParams& params)
      : environment_(environment), params_(params) {}

  ConnectionTable connect(const std::vector<Vector3>& points) override {
    const QuietOmpl quiet;
    const auto started = Clock::now();
    const auto deadline = started + std::chrono::duration<double>(params_.time_budget);
    const std::size_t n = points.size();
    ConnectionTable table = empty_table(n);
    if (n < 2) return table;
    Workspace w = make_workspace(environment_, params_, points);
    check_points(w, points);

    Roadmap roadmap(w.si);
    roadmap.setProblemDefinition(length_problem(w.si));
    roadmap.setup();
    bool out_of_time = false;
    const auto grow_to = [&](std::size_t milestones) {
      roadmap.growRoadmap(ob::PlannerTerminationCondition([&] {
        if (Clock::now() > deadline) out_of_time = true;
        return out_of_time || roadmap.milestoneCount() >= milestones;
      }));
    };

    std::size_t target = params_.roadmap_samples;
    grow_to(target);
    std::vector<Roadmap::Vertex> place_vertex;
    ob::State* s = w.si->allocState();
    for (const Vector3& p : points) {
      from_vector(p, s);
      place_vertex.push_back(roadmap.add(s));
    }
    w.si->freeState(s);
    const auto first_unconnected = [&]() -> std::optional<std::size_t> {
      for (std::size_t i = 1; i < n; ++i)
        if (!roadmap.connected(place_vertex[0], place_vertex[i])) return i;
      return std::nullopt;
    };
    while (first_unconnected() && !out_of_time && target < params_.max_roadmap_samples) {
      target = std::min(2 * target, params_.max_roadmap_samples);
      grow_to(target + n);
    }
    table.roadmap_milestones = roadmap.milestoneCount();
    table.cut_by_time_budget = out_of_time;
    if (const auto i = first_unconnected()) {
      std::ostringstream msg;
      msg << "no path joins point " << *i << " to the start within "
          << (out_of_time ? "the time budget" : "the roadmap budget") << " ("
          << table.roadmap_milestones << " PRM* milestones)";
      throw UnreachableError(0, *i, msg.str());
    }

    const Roadmap::Graph& g = roadmap.graph();
    const std::size_t vertices = boost::num_vertices(g);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // Dijkstra from place i over the roadmap (edge weights are the segment lengths).
      std::vector<double> dist(vertices, std::numeric_limits<double>::infinity());
      std::vector<std::size_t> previous(vertices, vertices);
      using Item = std::pair<double, std::size_t>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
      dist[place_vertex[i]] = 0.0;
      queue.emplace(0.0, place_vertex[i]);
      while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > dist[v]) continue;
        for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
          const std::size_t u = boost::target(*e, g);
          const double candidate = d + roadmap.weight(*e);
          if (candidate < dist[u]) {
            dist[u] = candidate;
            previous[u] = v;
            queue.emplace(candidate, u);
          }
        }
      }
      for (std::size_t j = i + 1; j < n; ++j) {
        std::vector<Vector3> vertices_ij;
        for (std::size_t v = place_vertex[j]; v != vertices; v = previous[v]) {
          vertices_ij.push_back(to_vector(roadmap.state(v)));
          if (v == place_vertex[i]) break;
        }
        std::reverse(vertices_ij.begin(), vertices_ij.end());
        // Keep the exact endpoints even when the roadmap merged them with nearby milestones.
        vertices_ij.front() = points[i];
        vertices_ij.back() = points[j];
        if (vertices_ij.size() < 2) vertices_ij = {points[i], points[j]};
        store_pair(table, i, j, finish_leg(w, std::move(vertices_ij), params_.simplify));
      }
    }
    table.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return table;
  }

 private:
  const Environment& environment_;
  ConnectorParams params_;
};

class PairwiseConnector final : public Connector {
 public:
  PairwiseConnector(const Environment& environment, const ConnectorParams& params)
      : environment_(environment), params_(params) {}

  ConnectionTable connect(const std::vector<Vector3>& points) override {
    const QuietOmpl quiet;
    const auto started = Clock::now();
    const auto deadline = started + std::chrono::duration<double>(params_.time_budget);
    const std::size_t n = points.size();
    ConnectionTable table = empty_table(n);
    if (n < 2) return table;
    Workspace w = make_workspace(environment_, params_, points);
    check_points(w, points);

    ob::State* a = w.si->allocState();
    ob::State* b = w.si->allocState();
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        // A direct segment needs no search.
        if (w.free.segment_valid(points[i], points[j])) {
          store_pair(table, i, j, finish_leg(w, {points[i], points[j]}, false));
          continue;
        }
        from_vector(points[i], a);
        from_vector(points[j], b);
        auto pdef = length_problem(w.si);
        pdef->setStartAndGoalStates(a, b, 1e-9);
        const auto planner = make_planner(w.si);
        planner->setProblemDefinition(pdef);
        planner->setup();
        bool out_of_time = false;
        planner->solve(ob::PlannerTerminationCondition([&] {
          if (Clock::now() > deadline) out_of_time = true;
          return out_of_time || iterations(*planner) >= params_.iterations_per_pair;
        }));
        table.cut_by_time_budget = table.cut_by_time_budget || out_of_time;
        if (!pdef->hasExactSolution()) {
          w.si->freeState(a);
          w.si->freeState(b);
          std::ostringstream msg;
          msg << "no path joins point " << i << " to point " << j << " within "
              << (out_of_time ? "the time budget" : "the iteration budget") << " ("
              << params_.iterations_per_pair << " " << to_string(params_.planner) << " iterations)";
          throw UnreachableError(i, j, msg.str());
        }
        const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
        std::vector<Vector3> vertices;
        for (std::size_t k = 0; k < path->getStateCount(); ++k)
          vertices.push_back(to_vector(path->getState(static_cast<unsigned>(k))));
        vertices.front() = points[i];
        vertices.back() = points[j];
        store_pair(table, i, j, finish_leg(w, std::move(vertices), params_.simplify));
      }
    }
    w.si->freeState(a);
    w.si->freeState(b);
    table.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return table;
  }

 private:
  ob::PlannerPtr make_planner(const ob::SpaceInformationPtr& si) const {
    switch (params_.planner) {
      case PlannerKind::RrtStar:
        return std::make_shared<og::RRTstar>(si);
      case PlannerKind::InformedRrtStar:
        return std::make_shared<og::InformedRRTstar>(si);
      case PlannerKind::BitStar:
        return std::make_shared<og::BITstar>(si);
      case PlannerKind::PrmStar:
        break;
    }
    throw std::logic_error("PairwiseConnector: not a single-query planner");
  }

  static std::size_t iterations(const ob::Planner& planner) {
    if (const auto* rrt = dynamic_cast<const og::RRTstar*>(&planner)) return rrt->numIterations();
    if (const auto* bit = dynamic_cast<const og::BITstar*>(&planner)) return bit->numIterations();
    return 0;
  }

  const Environment& environment_;
  ConnectorParams params_;
};

}  // namespace

const char* to_string(PlannerKind kind) {
  const char* name = choice_name(planner_kinds(), kind);
  return *name != '\0' ? name : "unknown";
}

PlannerKind planner_kind_from_string(const std::string& name) {
  std::string names;
  for (const auto& [n, kind] : planner_kinds()) {
    if (name == n) return kind;
    names += (names.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("planning.planner must be one of " + names + "; got '" + name + "'");
}

void ConnectorParams::validate() const {
  validate_fields(*this, "planning");
  // The rule that ties the roadmap's ceiling to its start.
  if (max_roadmap_samples < roadmap_samples) {
    std::ostringstream msg;
    msg << "planning.max_roadmap_samples must be >= roadmap_samples, got "
        << static_cast<double>(max_roadmap_samples);
    throw std::invalid_argument(msg.str());
  }
}

std::unique_ptr<Connector> make_connector(const Environment& environment,
                                          const ConnectorParams& params) {
  params.validate();
  if (params.planner == PlannerKind::PrmStar)
    return std::make_unique<RoadmapConnector>(environment, params);
  return std::make_unique<PairwiseConnector>(environment, params);
}

void ompl_seed(std::uint32_t seed) {
  // OMPL reports a re-seed after its first generator as an error, although the re-seed does
  // restart the seed sequence; keep that message off the console.
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed == 0 ? 1u : seed);
  ompl::msg::setLogLevel(level);
}

double required_distance(const Environment& environment, const ConnectorParams& params) {
  return environment.vehicle_radius + environment.safety_clearance + params.path_margin;
}

std::pair<Vector3, Vector3> planning_bounds(const Environment& environment,
                                            const std::vector<Vector3>& points) {
  if (environment.bounds) return *environment.bounds;
  Vector3 low = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 high = -low;
  const auto include = [&](const Vector3& p) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  };
  for (const Vector3& p : points) include(p);
  for (const Obstacle& o : environment.obstacles) {
    if (const auto* b = std::get_if<BoxObstacle>(&o)) {
      include(b->min_corner);
      include(b->max_corner);
    } else if (const auto* c = std::get_if<CylinderObstacle>(&o)) {
      include(Vector3(c->center_xy.x() - c->radius, c->center_xy.y() - c->radius, c->z_min));
      include(Vector3(c->center_xy.x() + c->radius, c->center_xy.y() + c->radius, c->z_max));
    } else if (const auto* s = std::get_if<SphereObstacle>(&o)) {
      include(s->center - Vector3::Constant(s->radius));
      include(s->center + Vector3::Constant(s->radius));
    }
  }
  return {low - Vector3::Constant(1.0), high + Vector3::Constant(1.0)};
}

}  // namespace wayguide::planners
