#pragma once
/// @file
/// Result files that are whole or absent: written to a temporary name beside the target, flushed,
/// and renamed over it (POSIX rename is atomic within a file system). Every such write holds the
/// process's write gate, which an interrupt (io/interrupt.hpp) closes before it exits, so that a
/// signal never stops a write half-way.

#include <filesystem>
#include <map>
#include <string>

namespace wayguide::config {

/// Writes `contents` to `path` atomically; throws std::runtime_error naming the path and the
/// system's reason on failure (the previous file, if any, is left untouched, and no temporary is
/// left behind).
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

/// Writes the files `dir/<name>` (names may hold subfolders) as one: every file is first written
/// whole to a temporary beside its target, and only when all of them are written are they renamed
/// into place. On a failure while writing, the temporaries are removed and no target is changed;
/// the message says so. A failure among the renames (rare: they need no space) says which files
/// were replaced and which were not.
void write_files_together(const std::filesystem::path& dir,
                          const std::map<std::string, std::string>& files);

/// A file written piece by piece (a time series streamed as it is flown) that is whole or absent
/// all the same: the pieces go to a temporary beside `path`, and commit() flushes it and renames
/// it into place. Destroyed without commit(), it removes the temporary. Throws
/// std::runtime_error naming the path and the system's reason when a write fails.
class StreamedFile {
 public:
  explicit StreamedFile(std::filesystem::path path);
  ~StreamedFile();
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;

  /// Appends `text`; buffered, written to the temporary about every megabyte.
  void write(const std::string& text);
  /// Flushes, closes and renames the temporary onto the path.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  void flush_buffer();
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::string buffer_;
  int fd_ = -1;
};

/// Creates `dir` (and parents) and checks that a file can be created in it; throws
/// std::runtime_error naming the folder otherwise. Call before a run starts.
void ensure_writable_directory(const std::filesystem::path& dir);

/// Removes the temporaries (`NAME.tmp.PID`) that a killed writer left in `dir` (not below it):
/// those of processes that no longer run. Returns how many it removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// Holds the process's write gate open for the current thread while it lives (re-entrant):
/// a file written, or a folder renamed, under a WriteGuard is never cut short by an interrupt.
class WriteGuard {
 public:
  WriteGuard();
  ~WriteGuard();
  WriteGuard(const WriteGuard&) = delete;
  WriteGuard& operator=(const WriteGuard&) = delete;
};

/// Closes the write gate for good: waits for every write in progress to end and blocks every
/// later one. Called once, by the interrupt handler, right before the process exits.
void close_write_gate();

}  // namespace wayguide::config
