#include "wayguide/app/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

#include "wayguide/app/interrupt.hpp"
#include "wayguide/config/yaml_util.hpp"

namespace wayguide::app {

namespace fs = std::filesystem;

struct FolderLock::Held {
  fs::path file;
  int fd = -1;
  // An interrupt ends the process without the destructors: the lock file is removed then too.
  std::unique_ptr<InterruptCleanup> on_interrupt;
  ~Held() {
    on_interrupt.reset();
    if (fd < 0) return;
    // Removed while still held, then released: a process that opened this file meanwhile finds,
    // once it has the lock, that the path no longer names it, and starts again (below).
    if (!file.empty()) ::unlink(file.c_str());
    ::close(fd);
  }
};

namespace {

// The locks this process holds, by folder: taken again, a lock is shared, not waited on.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<fs::path, std::weak_ptr<FolderLock::Held>>& registry() {
  static std::map<fs::path, std::weak_ptr<FolderLock::Held>> held;
  return held;
}

std::string holder_of(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  std::string holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
  return holder.empty() ? std::string("another process") : holder;
}

}  // namespace

fs::path resolve_output_folder(const fs::path& folder, std::error_code& ec) {
  fs::path p = fs::weakly_canonical(fs::absolute(folder, ec), ec).lexically_normal();
  while (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p;
}

FolderLock::FolderLock(const fs::path& folder, const std::string& command) {
  std::error_code resolving;
  fs::path target = resolve_output_folder(folder, resolving);
  if (resolving) target = fs::absolute(folder).lexically_normal();
  const std::lock_guard<std::mutex> guard(registry_mutex());
  auto& held = registry();
  if (auto it = held.find(target); it != held.end()) {
    if ((held_ = it->second.lock())) return;
  }
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) {
    throw std::runtime_error("cannot create the output folder '" + folder.string() +
                             "': " + ec.message());
  }
  const fs::path file = target.parent_path() / ("." + target.filename().string() + ".lock");
  std::shared_ptr<Held> h;
  for (int attempt = 0; attempt < 100 && !h; ++attempt) {
    auto candidate = std::make_shared<Held>();
    candidate->file = file;
    candidate->fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (candidate->fd < 0) {
      // A parent that cannot be written: the folder is written in place, unlocked.
      candidate->file.clear();
      held_ = std::move(candidate);
      return;
    }
    if (::flock(candidate->fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = holder_of(candidate->fd);
      candidate->file.clear();  // not ours to remove
      if (err == EWOULDBLOCK) {
        throw config::ConfigError("the output folder '" + folder.string() +
                                  "' is being written by " + holder +
                                  "; wait for it to finish, or choose another output folder "
                                  "(lock " +
                                  file.string() + ")");
      }
      throw std::runtime_error("cannot lock the output folder '" + folder.string() + "' (" +
                               file.string() + "): " + std::strerror(err));
    }
    // Locked: but is it still the file at the path (its holder may have removed it between our
    // open and our lock)?
    struct stat at_path {};
    struct stat opened {};
    if (::stat(file.c_str(), &at_path) == 0 && ::fstat(candidate->fd, &opened) == 0 &&
        at_path.st_ino == opened.st_ino && at_path.st_dev == opened.st_dev) {
      h = std::move(candidate);
    } else {
      candidate->file.clear();
    }
  }
  if (!h) throw std::runtime_error("cannot lock the output folder '" + folder.string() + "'");
  h->on_interrupt = std::make_unique<InterruptCleanup>([f = h->file] {
    ::unlink(f.c_str());
    return std::string();
  });
  const std::string holder = command + " (pid " + std::to_string(::getpid()) + ")\n";
  if (::ftruncate(h->fd, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(h->fd, holder.data(), holder.size(), 0);
  }
  held[target] = h;
  held_ = std::move(h);
}

FolderLock::~FolderLock() {
  const std::lock_guard<std::mutex> guard(registry_mutex());
  held_.reset();
}

}  // namespace wayguide::app
