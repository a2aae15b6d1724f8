#pragma once
/// @file
/// A results folder written as one unit (`wayguide run`, `wayguide plan`). The outputs go into a
/// fresh hidden folder beside the target, `.NAME.partial.PID`, which commit() renames into place
/// in one step (over an earlier folder of results, by an atomic exchange where the file system
/// has one). A run that fails or is killed before commit() leaves the target as it was; what a
/// killed run left beside it is removed by the next run, which says so.
///
/// Where a rename cannot work (the target is a mount point, or its parent cannot be written), the
/// outputs are written in place, under a marker file `.wayguide-incomplete` that commit() removes;
/// a later run that finds the marker says that the folder holds an unfinished run's results.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "wayguide/app/folder_lock.hpp"
#include "wayguide/app/interrupt.hpp"

namespace wayguide::app {

/// The marker of a folder being written in place.
inline constexpr const char* kIncompleteMarker = ".wayguide-incomplete";

/// Given an existing folder, returns the first entry (relative path) that the command did not
/// write, or an empty path when every entry is one of its results.
using ForeignEntryFinder = std::function<std::filesystem::path(const std::filesystem::path&)>;

/// True for a writer's temporary (NAME.tmp.PID) and for the in-place marker: entries that any
/// ForeignEntryFinder may count as the command's own.
bool is_leftover_of_a_writer(const std::filesystem::path& name);

class ResultFolder {
 public:
  /// Takes the folder's lock (FolderLock: a second writer is refused, naming the first), then
  /// checks `target`: absent, empty, or a folder of the command's own results (`foreign` finds
  /// nothing else in it); otherwise throws ConfigError naming the entry that is not. `command`
  /// names the command in messages ("wayguide run"). Creates the staging folder (or, in place,
  /// the marker). Throws std::runtime_error naming the folder when it cannot be written.
  ResultFolder(std::filesystem::path target, const ForeignEntryFinder& foreign,
               std::string command);
  ~ResultFolder();  ///< not committed: removes the staging folder
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  /// Where the outputs are to be written (the staging folder, or the target itself in place).
  const std::filesystem::path& dir() const { return dir_; }
  bool in_place() const { return in_place_; }
  /// Puts the outputs in place of the target's previous content, in one step.
  void commit();
  /// What a failure before commit() leaves, for messages: "nothing was written to 'DIR'" or
  /// "'DIR' is marked incomplete".
  std::string state_after_failure() const;

 private:
  std::unique_ptr<FolderLock> lock_;  // first: released last, after the staging folder is gone
  std::filesystem::path target_;      // as the user gave it, for messages
  std::filesystem::path resolved_;    // absolute, no trailing separator
  std::filesystem::path dir_;
  std::filesystem::path created_parent_;  // the topmost folder above the target created here
  std::string command_;
  bool in_place_ = false;
  bool existed_ = false;
  bool committed_ = false;
  std::unique_ptr<InterruptCleanup> cleanup_;
};

}  // namespace wayguide::app
