// Choosing the model structure: identify() with each candidate structure, scored on the
// validation part by the Bayesian information criterion on the tracking-error NRMSE.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators {
namespace {

/// Levenberg–Marquardt iterations per channel a candidate is screened with. The structures that
/// trade parameters along a flat valley (feed-forward against a lag) otherwise crawl to the
/// limit for a cost change of a few tenths of a percent, which does not move the criterion.
constexpr int kScreeningIterations = 25;

/// Scores `fit` as the candidate of its structure.
void score(StructureCandidate& cand, const Identification& fit) {
  cand.fitted = true;
  cand.reason.clear();
  cand.criterion = 0.0;
  cand.identified_channels = 0;
  cand.parameters = 0;
  cand.nrmse_tracking_error.fill(std::numeric_limits<double>::quiet_NaN());
  const auto free = free_parameters(cand.model);
  const int p = static_cast<int>(std::count(free.begin(), free.end(), true));
  const auto n = static_cast<double>(fit.validation_prediction.t.size());
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& ch = fit.channels[c];
    if (!ch.identified) continue;
    const double e = ch.validation.nrmse_tracking_error;
    cand.nrmse_tracking_error[c] = e;
    ++cand.identified_channels;
    cand.parameters += p;
    // A channel the validation cannot score (no tracking error at all) adds its penalty only.
    cand.criterion += (std::isfinite(e) && e > 0.0 ? n * std::log(e * e) : 0.0) + std::log(n) * p;
  }
}

/// The best fitted candidate: the most channels, then the smallest criterion, then the simpler.
std::optional<std::size_t> best_candidate(const std::vector<StructureCandidate>& candidates) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const StructureCandidate& c = candidates[i];
    if (!c.fitted) continue;
    const StructureCandidate* b = best ? &candidates[*best] : nullptr;
    if (b == nullptr || c.identified_channels > b->identified_channels ||
        (c.identified_channels == b->identified_channels && c.criterion < b->criterion)) {
      best = i;
    }
  }
  return best;
}

}  // namespace

std::vector<ModelOptions> candidate_structures() {
  std::vector<ModelOptions> out;
  for (ModelStructure s :
       {ModelStructure::Paper, ModelStructure::Feedforward, ModelStructure::FeedforwardIntegral}) {
    for (const auto& [delay, lag] : {std::pair{false, false}, std::pair{true, false},
                                     std::pair{false, true}, std::pair{true, true}}) {
      ModelOptions m;
      m.structure = s;
      m.delay = delay;
      m.lag = lag;
      out.push_back(m);
    }
  }
  return out;
}

Identification identify_best_structure(const FlightRecord& identification,
                                       const FlightRecord& validation,
                                       const IdentifyOptions& options,
                                       StructureSelection& selection) {
  selection = {};
  const auto fail = [](StructureCandidate& cand, const IdentificationError& e) {
    cand.fitted = false;
    cand.reason = e.what();
    cand.criterion = std::numeric_limits<double>::quiet_NaN();
  };
  options.validate();
  const std::vector<ModelOptions> structures = candidate_structures();
  selection.candidates.resize(structures.size());
  std::vector<std::exception_ptr> errors(structures.size());
  // Each candidate is fitted alone into its own row, so the order the threads take them in
  // changes nothing; an error other than "no model" is rethrown, the first in the table's order.
  const auto screen = [&](std::size_t i) {
    StructureCandidate& cand = selection.candidates[i];
    cand.model = structures[i];
    IdentifyOptions o = options;
    o.model = structures[i];
    o.max_iterations = std::min(options.max_iterations, kScreeningIterations);
    try {
      score(cand, identify(identification, validation, o));
    } catch (const IdentificationError& e) {
      fail(cand, e);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < structures.size(); i = next++) screen(i);
  };
  std::vector<std::thread> threads;
  const auto extra =
      std::min<std::size_t>(static_cast<std::size_t>(options.jobs), structures.size());
  for (std::size_t t = 1; t < extra; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // The chosen structure fitted again to convergence, its row scored on that fit; should that
  // fit fail, the next best is tried.
  while (const std::optional<std::size_t> chosen = best_candidate(selection.candidates)) {
    StructureCandidate& cand = selection.candidates[*chosen];
    IdentifyOptions o = options;
    o.model = cand.model;
    try {
      Identification fit = identify(identification, validation, o);
      score(cand, fit);
      selection.chosen = *chosen;
      return fit;
    } catch (const IdentificationError& e) {
      fail(cand, e);
    }
  }
  std::string failures;
  for (const StructureCandidate& cand : selection.candidates) {
    failures +=
        std::string(failures.empty() ? "" : "; ") + describe(cand.model) + ": " + cand.reason;
  }
  throw IdentificationError("no model structure gives a model: " + failures);
}

}  // namespace wayguide::estimators
