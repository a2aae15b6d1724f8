#include "wayguide/guidance/guidance.hpp"

namespace wayguide {

const std::vector<SignalInfo>& Guidance::signals() const {
  static const std::vector<SignalInfo> none;
  return none;
}

double signal_value(const std::vector<SignalInfo>& info, const SignalValues& values,
                    std::string_view name) {
  for (std::size_t i = 0; i < info.size() && i < values.size; ++i)
    if (info[i].name == name) return values.value[i];
  throw std::out_of_range("the guidance law logs no signal '" + std::string(name) + "'");
}

}  // namespace wayguide
