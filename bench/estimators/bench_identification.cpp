// Speed of the identification: a log of N seconds at 100 Hz, four channels, the
// paper's structure (and, for comparison, feedforward-integral with delay and lag). The target
// is "well under a second" for 60 s; the log-length sweep shows how it grows.
#include <benchmark/benchmark.h>

#include "../../tests/estimators/synthetic.hpp"
#include "wayguide/estimators/preprocess.hpp"

namespace est = wayguide::estimators;

static est::FlightRecord make_log(double seconds) {
  est::testing::SyntheticFlight s;
  s.truth = {est::testing::paper_parameters(3.0, 4.5), est::testing::paper_parameters(2.5, 4.0),
             est::testing::paper_parameters(4.0, 5.0), est::testing::paper_parameters(3.0, 4.5)};
  s.duration = seconds;
  return est::testing::make_synthetic_flight(s);
}

// identify() in the benchmark's loop, its solver iterations over the channels as a counter.
static void identify_counting_iterations(
    benchmark::State& state, const std::pair<est::FlightRecord, est::FlightRecord>& parts,
    const est::IdentifyOptions& o) {
  int iterations = 0;
  for (auto _ : state) {
    const est::Identification id = est::identify(parts.first, parts.second, o);
    iterations = 0;
    for (const auto& c : id.channels) iterations += c.iterations;
    benchmark::DoNotOptimize(id);
  }
  state.counters["solver_iterations"] = iterations;
}

static void BM_IdentifyPaper(benchmark::State& state) {
  const est::FlightRecord log = make_log(static_cast<double>(state.range(0)));
  const auto parts = est::split_for_validation(log, 0.3);
  est::IdentifyOptions o;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est::identify(parts.first, parts.second, o));
  }
  state.counters["log_s"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_IdentifyPaper)
    ->Arg(15)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond);

static void BM_IdentifyPaperNoCovariance(benchmark::State& state) {
  const est::FlightRecord log = make_log(static_cast<double>(state.range(0)));
  const auto parts = est::split_for_validation(log, 0.3);
  est::IdentifyOptions o;
  o.compute_covariance = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est::identify(parts.first, parts.second, o));
  }
}
BENCHMARK(BM_IdentifyPaperNoCovariance)->Arg(60)->Unit(benchmark::kMillisecond);

static void BM_IdentifyFeedforwardIntegralDelayLag(benchmark::State& state) {
  const est::FlightRecord log = make_log(static_cast<double>(state.range(0)));
  const auto parts = est::split_for_validation(log, 0.3);
  est::IdentifyOptions o;
  o.model = {est::ModelStructure::FeedforwardIntegral, true, true};
  identify_counting_iterations(state, parts, o);
}
BENCHMARK(BM_IdentifyFeedforwardIntegralDelayLag)->Arg(60)->Unit(benchmark::kMillisecond);

// `wayguide identify`'s default: the twelve candidate structures, and the paper structure with
// one to three disturbance lines, fitted and scored on the validation part.
static void BM_IdentifyAuto(benchmark::State& state) {
  const est::FlightRecord log = make_log(static_cast<double>(state.range(0)));
  const auto parts = est::split_for_validation(log, 0.3);
  est::IdentifyOptions o;
  // As `wayguide identify` does by default: the disturbance model's lines chosen too.
  o.max_disturbance_sinusoids = est::kDefaultMaxDisturbanceSinusoids;
  for (auto _ : state) {
    est::StructureSelection selection;
    benchmark::DoNotOptimize(est::identify_best_structure(parts.first, parts.second, o, selection));
  }
  state.counters["log_s"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_IdentifyAuto)->Arg(15)->Arg(60)->Unit(benchmark::kMillisecond);

// Each candidate of `--model auto` alone (index into candidate_structures()), to see where its
// time goes.
static void BM_IdentifyCandidate(benchmark::State& state) {
  const est::FlightRecord log = make_log(15.0);
  const auto parts = est::split_for_validation(log, 0.3);
  est::IdentifyOptions o;
  o.model = est::candidate_structures()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(est::describe(o.model));
  identify_counting_iterations(state, parts, o);
}
BENCHMARK(BM_IdentifyCandidate)->DenseRange(0, 11)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
