#pragma once
/// @file
/// Running a helper program without a shell: the program and each argument are passed to
/// posix_spawn as a vector, so no path or name is ever parsed as shell syntax.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace wayguide::config {

/// Where a child's standard streams go. An empty optional leaves the stream shared with this
/// process; a path sends it to that file (created or truncated).
struct SpawnOptions {
  std::optional<std::filesystem::path> stdout_file;
  std::optional<std::filesystem::path> stderr_file;
  /// Redirects the child's standard input from /dev/null (a helper never waits for a keyboard).
  bool stdin_null = true;
};

/// Runs `argv[0]` (an absolute path, or a name looked up on PATH) with the arguments `argv[1..]`
/// and waits for it. Returns the exit status (0 to 255), or 128 + N when signal N ended it.
/// Throws std::runtime_error naming the program and the system's reason when it cannot be started.
int run_program(const std::vector<std::string>& argv, const SpawnOptions& options = {});

}  // namespace wayguide::config
