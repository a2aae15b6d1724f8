#include "wayguide/config/number_format.hpp"

#include <fmt/format.h>

namespace wayguide::config {

std::string format_number(double value) { return fmt::format("{}", value); }

}  // namespace wayguide::config
