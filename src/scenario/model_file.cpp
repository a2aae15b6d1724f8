#include "wayguide/scenario/model_file.hpp"

#include "wayguide/config/yaml_util.hpp"

namespace wayguide::scenario {

using config::load_yaml_file;
using config::YamlMap;

IdentifiedModel load_model_file(const std::string& file, const ReducedModelGains& nominal) {
  const YAML::Node root = load_yaml_file(file);
  YamlMap top(root, file, "");
  IdentifiedModel m;
  m.gains = nominal;
  YamlMap channels = top.map("channels");
  static const char* kChannels[4] = {"x", "y", "z", "heading"};
  for (int i = 0; i < 4; ++i) {
    if (!channels.has(kChannels[i])) channels.fail(kChannels[i], "missing channel");
    YamlMap c = channels.map(kChannels[i]);
    if (c.has("identified") && !c.boolean("identified", true)) {
      // identify could not fit this channel: the guidance keeps its nominal gains there, and
      // its disturbance bound stays unknown (kappa0_from_rho leaves that κ(0) at zero).
      m.identified[i] = false;
      m.warnings.push_back(file + ": channel " + kChannels[i] + " was not identified (" +
                           c.string("reason", "no reason given") +
                           "): the guidance uses its nominal gains there (stiffness " +
                           std::to_string(nominal.stiffness[i]) + ", damping " +
                           std::to_string(nominal.damping[i]) + ")");
      continue;
    }
    if (!c.has("stiffness") || !c.has("damping")) c.fail_here("needs stiffness and damping");
    m.gains.stiffness[i] = c.positive("stiffness", 1.0);
    m.gains.damping[i] = c.positive("damping", 1.0);
    if (c.has("disturbance_bound")) m.channel_rho[i] = c.nonnegative("disturbance_bound", 0.0);
  }
  if (top.has("rho")) m.rho = top.nonnegative("rho", 0.0);

  return m;  // other keys are descriptive: no finish()
}

}  // namespace wayguide::scenario
