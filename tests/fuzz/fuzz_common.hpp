#pragma once
/// @file
/// What every harness shares: a reader must either return or throw its documented error type.
/// Any other exception escaping a reader is a finding (its message would not name the file and
/// line), so it aborts like a crash and libFuzzer saves the input.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace wayguide::fuzz {

[[noreturn]] inline void unexpected_exception(const char* reader, const std::exception& e) {
  std::fprintf(stderr, "%s threw an undocumented exception: %s\n", reader, e.what());
  std::abort();
}

/// A harness's own check of what a reader returned failed: a finding like a crash.
[[noreturn]] inline void broken_invariant(const char* what) {
  std::fprintf(stderr, "broken invariant: %s\n", what);
  std::abort();
}

}  // namespace wayguide::fuzz
