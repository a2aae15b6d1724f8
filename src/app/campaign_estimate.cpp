#include <time.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <utility>
#include <vector>

#include "wayguide/app/campaign.hpp"
#include "wayguide/app/run.hpp"

namespace wayguide::app {

namespace {

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The longest a run of this scenario flies, s, and whether that is its time limit rather than a
// fixed length.
std::pair<double, bool> planned_length(const scenario::Scenario& sc) {
  if (sc.sim.end.mode == EndCondition::Mode::FixedDuration) return {sc.sim.end.duration, false};
  return {sc.sim.end.time_limit, true};
}

scenario::Scenario scenario_of(const CampaignCombination& combo) {
  return combo.resolved ? combo.resolved->copy()
                        : scenario::parse_scenario(combo.yaml, combo.scenario_file);
}

}  // namespace

CampaignEstimate estimate_campaign(const Campaign& campaign,
                                   const scenario::GuidanceRegistry& registry, double sample_s) {
  CampaignEstimate estimate;
  std::map<std::string, std::size_t> law_index;
  for (const CampaignRun& run : campaign.runs) {
    if (law_index.count(run.method)) {
      ++estimate.laws[law_index[run.method]].runs;
      continue;
    }
    law_index[run.method] = estimate.laws.size();
    CampaignEstimate::Law law;
    law.name = run.method;
    law.runs = 1;
    law.cpu_per_simulated_s = std::nan("");
    try {
      scenario::Scenario sc = scenario_of(campaign.combinations.at(run.combination));
      sc.sim.seed = run.seed;
      const double length = planned_length(sc).first;
      sc.sim.end.mode = EndCondition::Mode::FixedDuration;
      sc.sim.end.duration = std::min(sample_s, length);
      const double start = thread_cpu_seconds();
      Flight flight(sc, run.method, registry);
      const RunResult result = flight.fly();
      const double cpu = thread_cpu_seconds() - start;
      if (result.metrics.flight_time_s > 0.0)
        law.cpu_per_simulated_s = cpu / result.metrics.flight_time_s;
      else law.error = "the sample flew no time";
    } catch (const std::exception& e) {
      law.error = e.what();
    }
    estimate.laws.push_back(law);
  }
  // Each combination's planned length, once (NaN: its scenario does not parse; no run counted).
  std::vector<std::pair<double, bool>> lengths;
  lengths.reserve(campaign.combinations.size());
  for (const CampaignCombination& combo : campaign.combinations) {
    try {
      lengths.push_back(planned_length(scenario_of(combo)));
    } catch (const std::exception&) {
      lengths.emplace_back(std::nan(""), false);
    }
  }
  for (const CampaignRun& run : campaign.runs) {
    const CampaignEstimate::Law& law = estimate.laws[law_index[run.method]];
    const auto [length, at_limit] = lengths.at(run.combination);
    if (!std::isfinite(law.cpu_per_simulated_s) || !std::isfinite(length)) continue;
    estimate.cpu_s += law.cpu_per_simulated_s * length;
    estimate.upper_bound = estimate.upper_bound || at_limit;
  }
  return estimate;
}

}  // namespace wayguide::app
