// Choosing the model structure: identify() with each candidate structure, scored on the
// validation part by the Bayesian information criterion on the tracking-error NRMSE.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators {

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
  std::optional<Identification> best;
  std::string failures;
  for (const ModelOptions& m : candidate_structures()) {
    IdentifyOptions o = options;
    o.model = m;
    StructureCandidate cand;
    cand.model = m;
    Identification fit;
    try {
      fit = identify(identification, validation, o);
    } catch (const IdentificationError& e) {
      cand.reason = e.what();
      failures += std::string(failures.empty() ? "" : "; ") + describe(m) + ": " + e.what();
      selection.candidates.push_back(cand);
      continue;
    }
    cand.fitted = true;
    cand.criterion = 0.0;
    const auto free = free_parameters(m);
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
    selection.candidates.push_back(cand);
    const StructureCandidate* chosen = best ? &selection.candidates[selection.chosen] : nullptr;
    if (chosen == nullptr || cand.identified_channels > chosen->identified_channels ||
        (cand.identified_channels == chosen->identified_channels &&
         cand.criterion < chosen->criterion)) {
      selection.chosen = selection.candidates.size() - 1;
      best = std::move(fit);
    }
  }
  if (!best) throw IdentificationError("no model structure gives a model: " + failures);
  return std::move(*best);
}

}  // namespace wayguide::estimators
