#pragma once
// Bad input refused by a reader: a config::ConfigError whose message (file:line: key: why)
// matches a pattern. The tests of each reader wrap it with the way they read their input.

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "wayguide/config/yaml_util.hpp"

namespace wayguide::testing {

/// Expects `read()` to throw config::ConfigError with a message that std::regex_search finds
/// `pattern` in; `input` is what was read, shown when it is accepted.
template <class Read>
void expect_config_error(Read&& read, const std::string& input, const std::string& pattern) {
  try {
    read();
    ADD_FAILURE() << "no error; expected " << pattern << "\n  for: " << input;
  } catch (const config::ConfigError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern)))
        << e.what() << "\n  expected: " << pattern;
  }
}

}  // namespace wayguide::testing
