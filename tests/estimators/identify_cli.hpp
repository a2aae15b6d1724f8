#pragma once
// `wayguide identify ARGS...` in this process, as the command line would run it.

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "commands.hpp"

namespace wayguide::estimators {

/// The exit status `wayguide ARGS...` gives (0 when it ran to the end), with only the identify
/// command added: ARGS start with "identify".
inline int run_cli(const std::vector<std::string>& args, std::string* err = nullptr) {
  CLI::App app("wayguide");
  const cli::Plugins plugins = cli::make_plugins();  // outlives the parse
  cli::add_identify_command(app, plugins);
  std::vector<std::string> argv = args;
  std::reverse(argv.begin(), argv.end());  // CLI11 takes a reversed vector
  if (err != nullptr) ::testing::internal::CaptureStderr();
  int rc = 0;
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    rc = e.get_exit_code();
  }
  if (err != nullptr) *err = ::testing::internal::GetCapturedStderr();
  return rc;
}

}  // namespace wayguide::estimators
