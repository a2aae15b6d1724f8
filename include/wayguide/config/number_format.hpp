#pragma once
/// @file
/// How every result and model file writes a double: the shortest text that reads back to the
/// same value, so files written and read again lose nothing.

#include <string>

namespace wayguide::config {

/// Shortest round-trip text of a double; non-finite values become "" (CSV) by the callers.
std::string format_number(double value);

}  // namespace wayguide::config
