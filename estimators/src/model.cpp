#include "wayguide/estimators/model.hpp"

#include <stdexcept>

namespace wayguide::estimators {

const char* to_string(ModelStructure structure) {
  switch (structure) {
    case ModelStructure::Paper:
      return "paper";
    case ModelStructure::Feedforward:
      return "feedforward";
    case ModelStructure::FeedforwardIntegral:
      return "feedforward-integral";
  }
  return "?";
}

ModelStructure parse_model_structure(const std::string& name) {
  if (name == "paper") return ModelStructure::Paper;
  if (name == "feedforward") return ModelStructure::Feedforward;
  if (name == "feedforward-integral") return ModelStructure::FeedforwardIntegral;
  throw std::invalid_argument("unknown model structure '" + name +
                              "' (known: paper, feedforward, feedforward-integral)");
}

const char* parameter_name(int index) {
  static const char* names[kParameterCount] = {
      "stiffness", "damping", "integral", "velocity_feedforward", "acceleration_feedforward",
      "delay_s",   "lag_s"};
  return (index >= 0 && index < kParameterCount) ? names[index] : "?";
}

std::array<bool, kParameterCount> free_parameters(const ModelOptions& options) {
  std::array<bool, kParameterCount> f{};
  f[kStiffness] = true;
  f[kDamping] = true;
  f[kIntegral] = options.structure == ModelStructure::FeedforwardIntegral;
  f[kVelocityFeedforward] = options.structure != ModelStructure::Paper;
  f[kAccelerationFeedforward] = options.structure != ModelStructure::Paper;
  f[kDelay] = options.delay;
  f[kLag] = options.lag;
  return f;
}

std::string describe(const ModelOptions& options) {
  return std::string(to_string(options.structure)) + (options.delay ? "+delay" : "") +
         (options.lag ? "+lag" : "");
}

std::array<bool, kStateCount> used_states(const ModelOptions& options) {
  std::array<bool, kStateCount> s{};
  s[kQ] = true;
  s[kQDot] = true;
  s[kZ] = options.structure == ModelStructure::FeedforwardIntegral;
  s[kA] = options.lag;
  return s;
}

}  // namespace wayguide::estimators
