// Planning time in the forest (experiments/forest/scenario.yaml) for 5, 10 and 20 places, and the
// ordering's share of it. Places beyond the scenario's 8 are drawn (seeded) in its free space.
// Figures: docs/planning.md.
#include <benchmark/benchmark.h>

#include <random>

#include "wayguide/planners/scenario_planning.hpp"

namespace {

using namespace wayguide;
using namespace wayguide::planners;

struct Forest {
  PlanProblem problem;
  PlanOptions options;
};

const Forest& forest() {
  static const Forest f = [] {
    const scenario::Scenario s = scenario::load_scenario(WAYGUIDE_FOREST_SCENARIO);
    Forest out;
    out.problem = problem_from_scenario(s, out.options);
    return out;
  }();
  return f;
}

PlanProblem with_places(std::size_t count) {
  PlanProblem p = forest().problem;
  p.places.clear();
  std::mt19937 rng(2021);
  const auto [low, high] = *p.environment.bounds;
  std::uniform_real_distribution<double> ux(low.x() + 0.5, high.x() - 0.5);
  std::uniform_real_distribution<double> uy(low.y() + 0.5, high.y() - 0.5);
  std::uniform_real_distribution<double> uz(1.0, 3.0);
  const double needed = required_distance(p.environment, forest().options.connector) + 0.2;
  while (p.places.size() < count) {
    const Vector3 q(ux(rng), uy(rng), uz(rng));
    bool ok = p.environment.distance(q) > needed && (q - p.start.position_g).norm() > 1.0;
    for (const Place& other : p.places) ok = ok && (q - other.pose.position_g).norm() > 1.0;
    if (ok) p.places.push_back({"p" + std::to_string(p.places.size() + 1), {q, 0.0}});
  }
  return p;
}

void report(benchmark::State& state, double connect, double order, double total, bool exact) {
  const double runs = static_cast<double>(state.iterations());
  state.counters["connect_ms"] = 1e3 * connect / runs;
  state.counters["order_ms"] = 1e3 * order / runs;
  state.counters["order_share_pct"] = 100.0 * order / total;
  state.counters["exact"] = exact ? 1 : 0;
}

void BM_PlanForestPlaces(benchmark::State& state) {
  const PlanProblem problem = with_places(static_cast<std::size_t>(state.range(0)));
  const PlanOptions& options = forest().options;
  double connect = 0, order = 0, total = 0;
  bool exact = false;
  for (auto _ : state) {
    const PlanResult r = plan_mission(problem, options);
    connect += r.connect_seconds;
    order += r.order_seconds;
    total += r.total_seconds;
    exact = r.exact;
    benchmark::DoNotOptimize(r.total_length);
  }
  report(state, connect, order, total, exact);
}
BENCHMARK(BM_PlanForestPlaces)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_PlanShippedForest(benchmark::State& state) {
  double connect = 0, order = 0, total = 0;
  bool exact = false;
  for (auto _ : state) {
    const PlanResult r = plan_mission(forest().problem, forest().options);
    connect += r.connect_seconds;
    order += r.order_seconds;
    total += r.total_seconds;
    exact = r.exact;
  }
  report(state, connect, order, total, exact);
}
BENCHMARK(BM_PlanShippedForest)->Unit(benchmark::kMillisecond);

// The ordering alone on a random Euclidean matrix: Held–Karp up to 12, the heuristic at 20.
void BM_Ordering(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool exact = state.range(1) != 0;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 12.0);
  std::vector<Vector3> p(n + 1);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  Eigen::MatrixXd c(static_cast<Eigen::Index>(n + 1), static_cast<Eigen::Index>(n + 1));
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; j <= n; ++j)
      c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (p[i] - p[j]).norm();
  for (auto _ : state) {
    const Ordering o = exact ? order_exact(c) : order_heuristic(c);
    benchmark::DoNotOptimize(o.cost);
  }
}
BENCHMARK(BM_Ordering)
    ->Args({8, 1})
    ->Args({12, 1})
    ->Args({12, 0})
    ->Args({20, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
