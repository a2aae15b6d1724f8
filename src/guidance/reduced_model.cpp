#include "wayguide/guidance/reduced_model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {

void ReducedModelGains::validate() const {
  static const char* kNames[4] = {"x", "y", "z", "heading"};
  for (int i = 0; i < 4; ++i) {
    for (const auto& [what, value] :
         {std::pair{"stiffness", stiffness[i]}, std::pair{"damping", damping[i]}}) {
      if (!(std::isfinite(value) && value > 0.0)) {
        std::ostringstream msg;
        msg << "guidance model " << what << " of channel " << kNames[i] << " must be > 0, got "
            << value;
        throw std::invalid_argument(msg.str());
      }
    }
  }
}

}  // namespace wayguide
