// Choosing the model structure: identify() with each candidate structure, scored on the
// validation part by the Bayesian information criterion on the tracking-error NRMSE.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "channel_signals.hpp"
#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators {
namespace {

using detail::kChannelNames;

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
  cand.stiffness_relative_error.fill(std::numeric_limits<double>::quiet_NaN());
  const auto free = free_parameters(cand.model);
  // The disturbance model's offset and three numbers a line (amplitude, phase, frequency).
  const int lines = cand.disturbance_sinusoids;
  const int p = static_cast<int>(std::count(free.begin(), free.end(), true)) +
                (lines > 0 ? 1 + 3 * lines : 0);
  const auto n = static_cast<double>(fit.validation_prediction.t.size());
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& ch = fit.channels[c];
    if (!ch.identified) continue;
    const double e = ch.validation.nrmse_tracking_error;
    cand.nrmse_tracking_error[c] = e;
    cand.stiffness_relative_error[c] = ch.standard_error[kStiffness] / ch.value[kStiffness];
    ++cand.identified_channels;
    cand.parameters += p;
    // A channel the validation cannot score (no tracking error at all) adds its penalty only.
    cand.criterion += (std::isfinite(e) && e > 0.0 ? n * std::log(e * e) : 0.0) + std::log(n) * p;
  }
}

/// Marks `cand` as giving no model, for `reason`.
void fail(StructureCandidate& cand, const std::string& reason) {
  cand.fitted = false;
  cand.reason = reason;
  cand.criterion = std::numeric_limits<double>::quiet_NaN();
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

std::string describe(const StructureCandidate& candidate) {
  std::string out = describe(candidate.model);
  const int n = candidate.disturbance_sinusoids;
  if (n > 0) out += ", " + std::to_string(n) + " disturbance line" + (n > 1 ? "s" : "");
  return out;
}

namespace {

/// Fits each of `to_fit` (structure, lines) into a new row of `selection`, on `options.jobs`
/// threads: each candidate into its own row, so the order the threads take them in changes
/// nothing. An error other than "no model" is rethrown, the first in the table's order.
void screen(const FlightRecord& identification, const FlightRecord& validation,
            const IdentifyOptions& options, const std::vector<std::pair<ModelOptions, int>>& to_fit,
            StructureSelection& selection) {
  const std::size_t first = selection.candidates.size();
  selection.candidates.resize(first + to_fit.size());
  std::vector<std::exception_ptr> errors(to_fit.size());
  const auto fit = [&](std::size_t i) {
    StructureCandidate& cand = selection.candidates[first + i];
    cand.model = to_fit[i].first;
    cand.disturbance_sinusoids = to_fit[i].second;
    IdentifyOptions o = options;
    o.model = cand.model;
    o.disturbance_sinusoids = cand.disturbance_sinusoids;
    o.max_iterations = std::min(options.max_iterations, kScreeningIterations);
    try {
      score(cand, identify(identification, validation, o));
    } catch (const IdentificationError& e) {
      fail(cand, e.what());
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < to_fit.size(); i = next++) fit(i);
  };
  std::vector<std::thread> threads;
  const auto count = std::min<std::size_t>(static_cast<std::size_t>(options.jobs), to_fit.size());
  for (std::size_t t = 1; t < count; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

/// Lines that make a gain less determined are collinear with the setpoint's own response (a
/// periodic reference: the lines then fit the dynamics, and the gains that are left predict
/// nothing on another flight), not a disturbance the setpoint holds the image of, which leaves
/// the gains better determined. A candidate with lines under which some channel's stiffness has
/// a relative standard error more than kLineInflation times the one without (`without`) gives
/// no model.
constexpr double kLineInflation = 1.5;
void refuse_collinear_lines(const StructureCandidate& without,
                            std::vector<StructureCandidate>::iterator begin,
                            std::vector<StructureCandidate>::iterator end) {
  if (!without.fitted) return;
  for (auto it = begin; it != end; ++it) {
    if (!it->fitted) continue;
    for (int c = 0; c < 4; ++c) {
      const double ratio = it->stiffness_relative_error[c] / without.stiffness_relative_error[c];
      if (!(ratio > kLineInflation)) continue;  // NaN: not identified with or without
      std::ostringstream why;
      why << "the lines make channel " << kChannelNames[c] << "'s stiffness " << ratio
          << "x less determined than without them (relative standard error "
          << it->stiffness_relative_error[c] << " against " << without.stiffness_relative_error[c]
          << "): they are collinear with the setpoint's response, not a disturbance";
      fail(*it, why.str());
      break;
    }
  }
}

}  // namespace

Identification identify_best_structure(const FlightRecord& identification,
                                       const FlightRecord& validation,
                                       const IdentifyOptions& options,
                                       StructureSelection& selection,
                                       const std::vector<ModelOptions>& structures) {
  options.validate();
  if (structures.empty()) throw std::invalid_argument("identify_best_structure: no structure");
  selection = {};
  const int lines = options.max_disturbance_sinusoids > 0 ? 0 : options.disturbance_sinusoids;
  std::vector<std::pair<ModelOptions, int>> to_fit;
  to_fit.reserve(structures.size());
  for (const ModelOptions& m : structures) to_fit.emplace_back(m, lines);
  screen(identification, validation, options, to_fit, selection);
  if (options.max_disturbance_sinusoids > 0) {
    // The lines on the first structure alone: a richer structure with lines trades its extra
    // parameters against them (on the paper mission's own log, paper+delay with two lines
    // predicted x 9 % better than paper with two, with a stiffness of 14 ± 6 against 2.8 ± 0.1,
    // and a κ(0) from its ρ̂ past what the inner loops tolerate).
    to_fit.clear();
    for (int n = 1; n <= options.max_disturbance_sinusoids; ++n) {
      to_fit.emplace_back(structures.front(), n);
    }
    screen(identification, validation, options, to_fit, selection);
    refuse_collinear_lines(selection.candidates.front(),
                           selection.candidates.end() - options.max_disturbance_sinusoids,
                           selection.candidates.end());
  }
  // The chosen candidate fitted again to convergence and its row scored on that fit, until the
  // best row is one so fitted (a refit that loses a channel hands the choice on); a refit that
  // fails leaves its row without a model.
  std::map<std::size_t, Identification> converged;
  while (const std::optional<std::size_t> chosen = best_candidate(selection.candidates)) {
    if (const auto it = converged.find(*chosen); it != converged.end()) {
      selection.chosen = *chosen;
      return std::move(it->second);
    }
    StructureCandidate& cand = selection.candidates[*chosen];
    IdentifyOptions o = options;
    o.model = cand.model;
    o.disturbance_sinusoids = cand.disturbance_sinusoids;
    try {
      Identification fit = identify(identification, validation, o);
      score(cand, fit);
      converged.emplace(*chosen, std::move(fit));
    } catch (const IdentificationError& e) {
      fail(cand, e.what());
    }
  }
  std::string failures;
  for (const StructureCandidate& cand : selection.candidates) {
    failures += std::string(failures.empty() ? "" : "; ") + describe(cand) + ": " + cand.reason;
  }
  throw IdentificationError("no model structure gives a model: " + failures);
}

Identification identify_as_asked(const FlightRecord& identification, const FlightRecord& validation,
                                 const IdentifyOptions& options, bool choose_structure,
                                 StructureSelection& selection, bool& selected) {
  selected = choose_structure || options.max_disturbance_sinusoids > 0;
  if (!selected) return identify(identification, validation, options);
  return identify_best_structure(
      identification, validation, options, selection,
      choose_structure ? candidate_structures() : std::vector<ModelOptions>{options.model});
}

}  // namespace wayguide::estimators
