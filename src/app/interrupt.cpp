#include "wayguide/app/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <system_error>
#include <thread>

#include "wayguide/config/atomic_file.hpp"

namespace wayguide::app {

using config::close_write_gate;
namespace {

// The handler only writes the signal's number into this pipe; everything else happens on the
// watcher thread, where it is safe to lock, allocate and remove files.
int signal_pipe[2] = {-1, -1};

extern "C" void on_signal(int signo) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(signo);
  [[maybe_unused]] const ssize_t n = ::write(signal_pipe[1], &byte, 1);
  errno = saved;
}

struct Cleanups {
  std::mutex mutex;
  std::size_t next_id = 0;
  std::map<std::size_t, std::function<std::string()>> callbacks;
};

Cleanups& cleanups() {
  static Cleanups c;
  return c;
}

void write_all(const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(STDERR_FILENO, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void watch() {
  unsigned char signo = 0;
  for (;;) {
    const ssize_t n = ::read(signal_pipe[0], &signo, 1);
    if (n == 1) break;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::pause();
  }
  close_write_gate();
  std::string message =
      std::string("wayguide: interrupted by ") + (signo == SIGINT    ? "SIGINT"
                                                  : signo == SIGTERM ? "SIGTERM"
                                                                     : "a signal");
  {
    Cleanups& c = cleanups();
    c.mutex.lock();  // held to the end: nothing registers or unregisters any more
    for (auto it = c.callbacks.rbegin(); it != c.callbacks.rend(); ++it) {
      try {
        const std::string note = it->second();
        if (!note.empty()) message += "; " + note;
      } catch (const std::exception& e) {
        message += std::string("; a clean-up failed: ") + e.what();
      }
    }
  }
  write_all(message + "\n");
  ::_exit(128 + signo);
}

}  // namespace

bool install_interrupt_handling() {
  if (signal_pipe[0] >= 0) return true;
  if (::pipe2(signal_pipe, O_CLOEXEC) != 0) return false;
  try {
    std::thread(watch).detach();
  } catch (const std::system_error&) {
    ::close(signal_pipe[0]);
    ::close(signal_pipe[1]);
    signal_pipe[0] = signal_pipe[1] = -1;
    return false;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  return true;
}

InterruptCleanup::InterruptCleanup(std::function<std::string()> on_interrupt) {
  Cleanups& c = cleanups();
  const std::lock_guard<std::mutex> lock(c.mutex);
  id_ = c.next_id++;
  c.callbacks.emplace(id_, std::move(on_interrupt));
}

InterruptCleanup::~InterruptCleanup() {
  Cleanups& c = cleanups();
  const std::lock_guard<std::mutex> lock(c.mutex);
  c.callbacks.erase(id_);
}

}  // namespace wayguide::app
