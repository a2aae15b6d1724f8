#pragma once
/// @file
/// SIGINT and SIGTERM as a clean stop. A watcher thread waits for the signal; when it comes, it
/// closes the write gate (io/atomic_file.hpp: no file is left half-written), runs the clean-ups
/// that the running command registered (each removes what it must and says what state is kept),
/// prints one message and ends the process with 128 + the signal's number (130 for SIGINT, 143
/// for SIGTERM).

#include <functional>
#include <string>

namespace wayguide::app {

/// Installs the handlers for SIGINT and SIGTERM and starts the watcher thread. Call once, before
/// any other thread starts. Returns false, leaving the signals' default action, when the watcher
/// thread cannot be started.
bool install_interrupt_handling();

/// While it lives, `on_interrupt` runs on an interrupt (with every write stopped) and returns
/// what it wants said, e.g. "nothing was written to 'DIR'". Clean-ups run newest first. The
/// callback must not write files through io/atomic_file.hpp (the gate is closed).
class InterruptCleanup {
 public:
  explicit InterruptCleanup(std::function<std::string()> on_interrupt);
  ~InterruptCleanup();
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;

 private:
  std::size_t id_;
};

}  // namespace wayguide::app
