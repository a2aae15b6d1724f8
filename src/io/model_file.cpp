#include "wayguide/io/model_file.hpp"

#include "wayguide/io/yaml_util.hpp"

namespace wayguide::io {

IdentifiedModel load_model_file(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  YamlMap top(root, file, "");
  IdentifiedModel m;
  YamlMap channels = top.map("channels");
  static const char* kChannels[4] = {"x", "y", "z", "heading"};
  for (int i = 0; i < 4; ++i) {
    if (!channels.has(kChannels[i])) channels.fail(kChannels[i], "missing channel");
    YamlMap c = channels.map(kChannels[i]);
    if (!c.has("stiffness") || !c.has("damping")) c.fail_here("needs stiffness and damping");
    m.gains.stiffness[i] = c.positive("stiffness", 1.0);
    m.gains.damping[i] = c.positive("damping", 1.0);
    if (c.has("disturbance_bound")) m.channel_rho[i] = c.nonnegative("disturbance_bound", 0.0);
  }
  if (top.has("rho")) m.rho = top.nonnegative("rho", 0.0);
  return m;  // other keys are descriptive: no finish()
}

}  // namespace wayguide::io
