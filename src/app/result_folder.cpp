#include "wayguide/app/result_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "wayguide/config/atomic_file.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/yaml_util.hpp"

namespace wayguide::app {

using config::ConfigError;
using config::write_file_atomically;
using config::WriteGuard;
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The stem of the hidden folders beside the target: its name, cut short so that the suffixes
// still fit in a file name.
std::string sibling_stem(const fs::path& resolved) {
  std::string name = resolved.filename().string();
  if (name.size() > 120) name.resize(120);
  return "." + name;
}

std::string own_pid() { return std::to_string(static_cast<long>(::getpid())); }

// `.NAME.<kind>.PID` → PID when a process with that pid no longer runs, else 0.
long dead_owner(const std::string& entry, const std::string& prefix) {
  if (entry.compare(0, prefix.size(), prefix) != 0) return 0;
  const std::string digits = entry.substr(prefix.size());
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return 0;
  const long pid = std::stol(digits);
  if (pid <= 0 || pid == static_cast<long>(::getpid())) return 0;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH ? pid : 0;
}

void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// What killed runs left beside `resolved`: their staging folders are removed, and the previous
// results that a run killed half-way through replacing them had moved aside are put back.
void clean_up_after_killed_runs(const fs::path& parent, const fs::path& resolved,
                                const fs::path& target, const std::string& command) {
  const std::string stem = sibling_stem(resolved);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    std::error_code rm;
    if (dead_owner(name, stem + ".partial.") != 0) {
      fs::remove_all(entry.path(), rm);
      config::note("removed " + quoted(entry.path()) + ", the unfinished output of a " + command +
                   " into " + quoted(target) + " that was killed");
    } else if (dead_owner(name, stem + ".old.") != 0) {
      if (!fs::exists(resolved) && std::rename(entry.path().c_str(), resolved.c_str()) == 0) {
        config::note("put back the results of " + quoted(target) + " that a killed " + command +
                     " had moved aside to replace them");
      } else {
        fs::remove_all(entry.path(), rm);
      }
    }
  }
}

}  // namespace

bool is_leftover_of_a_writer(const fs::path& name) {
  const std::string s = name.filename().string();
  if (s == kIncompleteMarker) return true;
  const std::size_t at = s.rfind(".tmp.");
  return at != std::string::npos && at + 5 < s.size() &&
         s.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

ResultFolder::ResultFolder(fs::path target, const ForeignEntryFinder& foreign, std::string command)
    : target_(std::move(target)), command_(std::move(command)) {
  std::error_code ec;
  // Symbolic links are followed: the staging folder goes beside the real folder, and the link
  // stays a link.
  resolved_ = resolve_output_folder(target_, ec);
  if (ec) throw std::runtime_error("cannot resolve the output folder " + quoted(target_));
  const fs::path parent = resolved_.parent_path();
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec) && p != p.parent_path();
       p = p.parent_path())
    created_parent_ = p;
  fs::create_directories(parent, ec);
  if (ec)
    throw std::runtime_error("cannot create the output folder " + quoted(target_) + ": " +
                             ec.message());
  lock_ = std::make_unique<FolderLock>(resolved_, command_);
  const fs::file_status status = fs::status(resolved_, ec);
  existed_ = fs::exists(status);
  if (existed_ && !fs::is_directory(status))
    throw std::runtime_error("the output path " + quoted(target_) + " is not a folder");
  if (existed_) {
    const fs::path entry = foreign(resolved_);
    if (!entry.empty())
      throw ConfigError("the output folder " + quoted(target_) + " holds " + quoted(entry) +
                        ", which " + command_ +
                        " did not write; it replaces only a folder of its own results: choose "
                        "another output folder, or move " +
                        quoted(entry) + " away");
    if (fs::exists(resolved_ / kIncompleteMarker))
      config::note(quoted(target_) + " holds the results of a " + command_ +
                   " that did not finish; they are replaced");
  }
  clean_up_after_killed_runs(parent, resolved_, target_, command_);
  existed_ = fs::exists(resolved_);

  cleanup_ = std::make_unique<InterruptCleanup>([this] {
    // Interrupted after the rename, before the process ended: the folder is whole and new.
    if (committed_) return quoted(target_) + " holds the complete results of this " + command_;
    if (in_place_) return quoted(target_) + " is incomplete (marked by " + kIncompleteMarker + ")";
    std::error_code rm;
    fs::remove_all(dir_, rm);
    return state_after_failure();
  });

  // A mount point (or the root) cannot be renamed over: such a folder is written in place.
  // Nor is the current folder (or one above it) swapped away under the user's feet.
  bool renamable = resolved_.has_relative_path();
  const fs::path cwd = fs::current_path(ec);
  if (!ec && renamable) {
    const fs::path rel = cwd.lexically_relative(resolved_);
    if (!rel.empty() && *rel.begin() != "..") renamable = false;
  }
  if (existed_ && renamable) {
    struct stat own {
    }, above{};
    renamable = ::stat(resolved_.c_str(), &own) == 0 && ::stat(parent.c_str(), &above) == 0 &&
                own.st_dev == above.st_dev;
  }
  if (renamable) {
    const fs::path staging = parent / (sibling_stem(resolved_) + ".partial." + own_pid());
    const WriteGuard guard;
    if (::mkdir(staging.c_str(), 0755) == 0) {
      dir_ = staging;
      return;
    }
    const int err = errno;
    // Where the parent is not writable but the folder is, the folder is written in place.
    if (!existed_ || (err != EACCES && err != EPERM && err != EROFS))
      throw std::runtime_error("cannot write the output folder " + quoted(target_) +
                               ": cannot create " + quoted(staging) +
                               " beside it: " + std::strerror(err));
  }
  {
    const WriteGuard guard;  // an interrupt sees both or neither
    in_place_ = true;
    dir_ = resolved_;
  }
  fs::create_directories(resolved_, ec);
  if (ec)
    throw std::runtime_error("cannot create the output folder " + quoted(target_) + ": " +
                             ec.message());
  write_file_atomically(resolved_ / kIncompleteMarker,
                        "A " + command_ + " (process " + own_pid() +
                            ") is writing this folder in place. If this file is still here, that "
                            "run did not finish and the files beside it do not belong "
                            "together.\n");
  const WriteGuard guard;
  for (const auto& entry : fs::directory_iterator(resolved_, ec)) {
    if (entry.path().filename() == kIncompleteMarker) continue;
    std::error_code rm;
    fs::remove_all(entry.path(), rm);
    if (rm)
      throw std::runtime_error("cannot remove " + quoted(entry.path()) +
                               " of the previous results: " + rm.message());
  }
  config::note(quoted(target_) +
               " cannot be replaced in one step (a mount point, or its parent is not writable); "
               "it is written in place and marked incomplete until done");
}

ResultFolder::~ResultFolder() {
  if (!committed_) {
    const WriteGuard guard;
    std::error_code ec;
    if (!in_place_ && !dir_.empty()) fs::remove_all(dir_, ec);
    // The folders above the target that this run created, where they stayed empty.
    if (!created_parent_.empty())
      for (fs::path p = resolved_.parent_path(); p != created_parent_.parent_path() && !p.empty();
           p = p.parent_path())
        if (!fs::remove(p, ec)) break;
  }
  cleanup_.reset();
}

void ResultFolder::commit() {
  const WriteGuard guard;
  if (in_place_) {
    std::error_code ec;
    fs::remove(resolved_ / kIncompleteMarker, ec);
    if (ec)
      throw std::runtime_error("cannot remove the marker " + quoted(resolved_ / kIncompleteMarker) +
                               ": " + ec.message());
    committed_ = true;
    sync_folder(resolved_);
    return;
  }
  const fs::path parent = resolved_.parent_path();
  const auto fail = [this](const std::string& what, int err) {
    throw std::runtime_error("cannot " + what + ": " + std::strerror(err) + "; " +
                             state_after_failure());
  };
  if (!fs::exists(resolved_)) {
    if (std::rename(dir_.c_str(), resolved_.c_str()) != 0)
      fail("rename " + quoted(dir_) + " to " + quoted(target_), errno);
    committed_ = true;
    sync_folder(parent);
    return;
  }
  if (::renameat2(AT_FDCWD, dir_.c_str(), AT_FDCWD, resolved_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    sync_folder(parent);
    std::error_code ec;
    fs::remove_all(dir_, ec);  // now the previous results
    return;
  }
  const int err = errno;
  if (err != EINVAL && err != ENOSYS && err != EOPNOTSUPP)
    fail("exchange " + quoted(dir_) + " with " + quoted(target_), err);
  // No atomic exchange on this file system: the previous results move aside for a moment (a run
  // killed in that moment has them put back by the next one).
  const fs::path old = parent / (sibling_stem(resolved_) + ".old." + own_pid());
  if (std::rename(resolved_.c_str(), old.c_str()) != 0)
    fail("move the previous results of " + quoted(target_) + " aside", errno);
  if (std::rename(dir_.c_str(), resolved_.c_str()) != 0) {
    const int e = errno;
    std::rename(old.c_str(), resolved_.c_str());
    fail("rename " + quoted(dir_) + " to " + quoted(target_), e);
  }
  committed_ = true;
  sync_folder(parent);
  std::error_code ec;
  fs::remove_all(old, ec);
}

std::string ResultFolder::state_after_failure() const {
  if (in_place_)
    return quoted(target_) +
           " is incomplete: it holds part of this run's results, under the "
           "marker " +
           kIncompleteMarker;
  return "nothing was written to " + quoted(target_) +
         (existed_ ? " (its previous results are as they were)" : "");
}

}  // namespace wayguide::app
