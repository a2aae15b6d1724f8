#pragma once
/// @file
/// One writer per results folder. A command that writes a folder (run, campaign, identify, plan)
/// first takes an advisory lock (flock) on a lock file beside it, `.NAME.lock`, holding the
/// writer's pid and command. A second command on the same folder is refused at once, naming the
/// holder, instead of mixing its files with the first's. The lock goes with the process (flock
/// is released when the holder exits, however it ends); the file stays, empty of meaning.
///
/// Within one process the lock is shared: a campaign shard that runs a campaign into the same
/// folder takes it again without waiting on itself.

#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

namespace wayguide::app {

/// `folder` as one path names it for every writer: absolute, symbolic links followed, no
/// trailing separator. `ec` is set when it cannot be resolved.
std::filesystem::path resolve_output_folder(const std::filesystem::path& folder,
                                            std::error_code& ec);

class FolderLock {
 public:
  /// Takes the lock of `folder` for `command` ("wayguide campaign"), creating the folder's parent
  /// if needed. Throws config::ConfigError ("the output folder 'DIR' is being written by another
  /// wayguide campaign (pid 1234) ...") when another process holds it, and std::runtime_error
  /// when the parent cannot be created. A folder whose parent cannot be written (written in
  /// place, e.g. a mount point) is not locked.
  FolderLock(const std::filesystem::path& folder, const std::string& command);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  struct Held;  ///< one open lock file of this process

 private:
  std::shared_ptr<Held> held_;
};

}  // namespace wayguide::app
