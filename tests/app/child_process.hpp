#pragma once
// The real `wayguide` binary (WAYGUIDE_BINARY) as a child process, for end-to-end tests of its
// faults: started with its stderr to a file, waited for, signalled.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace wayguide::testing {

// Starts `wayguide <args>` with its output to `log`; returns the child's pid. `limit`, when
// given, runs in the child before the program starts (to set resource limits).
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log,
                   const std::function<void()>& limit = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (limit) limit();
    std::FILE* out = std::freopen(log.c_str(), "w", stderr);
    if (out == nullptr || std::freopen("/dev/null", "w", stdout) == nullptr) ::_exit(126);
    std::vector<char*> argv;
    std::string binary = WAYGUIDE_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for the child; returns its exit code, or 128 + signal when a signal ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {}
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

inline int run_to_end(const std::vector<std::string>& args, const std::filesystem::path& log,
                      const std::function<void()>& limit = {}) {
  return wait_for(spawn(args, log, limit));
}

// Every file under `root` whose name marks a writer's temporary (NAME.tmp.PID).
inline std::vector<std::filesystem::path> temporaries_under(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path());
  return out;
}

// Waits until `done()` or `seconds` pass; returns done().
inline bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return done();
}

// The pid of a process that has ended (and been reaped): no process runs under it.
inline pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// The raw wait status: an exit with 130 and death by SIGINT must be told apart here.
inline int wait_status(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {}
  return status;
}

}  // namespace wayguide::testing
