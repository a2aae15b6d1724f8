#include "wayguide/config/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace wayguide::config {
namespace {

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, int err) {
  throw std::runtime_error("cannot " + what + " '" + path.string() + "': " + std::strerror(err));
}

std::shared_mutex& write_gate() {
  static std::shared_mutex gate;
  return gate;
}

thread_local int write_guard_depth = 0;

constexpr std::size_t kStreamBuffer = std::size_t{1} << 20;  // a streamed file's buffer, bytes

std::filesystem::path temporary_for(const std::filesystem::path& path) {
  // The temporary lives beside the target so that rename stays within one file system; the pid
  // keeps two processes writing the same folder apart.
  return path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

// Writes and flushes `contents` to `tmp`; on failure removes it and throws.
void write_whole(const std::filesystem::path& tmp, const std::string& contents) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", tmp, errno);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("write", tmp, err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail("flush", tmp, err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("close", tmp, err);
  }
}

// NAME.tmp.PID → PID, or 0 when the name is not such a temporary.
long temporary_owner(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at + 5 >= name.size()) return 0;
  const std::string digits = name.substr(at + 5);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return 0;
  return std::stol(digits);
}

}  // namespace

WriteGuard::WriteGuard() {
  if (write_guard_depth++ == 0) write_gate().lock_shared();
}

WriteGuard::~WriteGuard() {
  if (--write_guard_depth == 0) write_gate().unlock_shared();
}

void close_write_gate() {
  // A thread that holds the gate itself (an interrupt seen while it writes) must not wait on it.
  if (write_guard_depth == 0) write_gate().lock();
}

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  const WriteGuard guard;
  const std::filesystem::path tmp = temporary_for(path);
  write_whole(tmp, contents);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("rename onto", path, err);
  }
}

StreamedFile::StreamedFile(std::filesystem::path path)
    : path_(std::move(path)), tmp_(temporary_for(path_)) {
  // Under the gate: an interrupt's clean-up never removes a folder while a file appears in it.
  const WriteGuard guard;
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("create", tmp_, errno);
  buffer_.reserve(kStreamBuffer);
}

StreamedFile::~StreamedFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void StreamedFile::write(const std::string& text) {
  buffer_ += text;
  if (buffer_.size() >= kStreamBuffer) flush_buffer();
}

void StreamedFile::flush_buffer() {
  const WriteGuard guard;
  const char* data = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", tmp_, errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void StreamedFile::commit() {
  const WriteGuard guard;
  flush_buffer();
  if (::fsync(fd_) != 0) fail("flush", tmp_, errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail("close", tmp_, err);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail("rename onto", path_, err);
  }
}

void write_files_together(const std::filesystem::path& dir,
                          const std::map<std::string, std::string>& files) {
  const WriteGuard guard;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> written;  // tmp, target
  const auto remove_temporaries = [&written](std::size_t from) {
    for (std::size_t i = from; i < written.size(); ++i) ::unlink(written[i].first.c_str());
  };
  for (const auto& [name, text] : files) {
    const std::filesystem::path path = dir / name;
    try {
      std::error_code ec;
      std::filesystem::create_directories(path.parent_path(), ec);
      if (ec)
        throw std::runtime_error("cannot create the folder '" + path.parent_path().string() +
                                 "': " + ec.message());
      const std::filesystem::path tmp = temporary_for(path);
      write_whole(tmp, text);
      written.emplace_back(tmp, path);
    } catch (const std::exception& e) {
      remove_temporaries(0);
      throw std::runtime_error(std::string(e.what()) + "; no file in '" + dir.string() +
                               "' was changed");
    }
  }
  for (std::size_t i = 0; i < written.size(); ++i) {
    if (std::rename(written[i].first.c_str(), written[i].second.c_str()) == 0) continue;
    const int err = errno;
    remove_temporaries(i);
    std::string done, not_done;
    for (std::size_t k = 0; k < written.size(); ++k) {
      std::string& list = k < i ? done : not_done;
      list += (list.empty() ? "" : ", ") + written[k].second.lexically_relative(dir).string();
    }
    throw std::runtime_error("cannot rename onto '" + written[i].second.string() +
                             "': " + std::strerror(err) + "; in '" + dir.string() +
                             "', replaced: " + (done.empty() ? "none" : done) +
                             "; not replaced: " + not_done);
  }
}

void ensure_writable_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error("cannot create the output folder '" + dir.string() +
                             "': " + ec.message());
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error("the output path '" + dir.string() + "' is not a folder");
  const std::filesystem::path probe = dir / (".wayguide-write-test." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("write in the output folder", dir, errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const long pid = temporary_owner(entry.path().filename().string());
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    // A writer that still runs keeps its temporary; kill(pid, 0) fails with ESRCH for none.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (entry.is_regular_file(rm) && std::filesystem::remove(entry.path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace wayguide::config
