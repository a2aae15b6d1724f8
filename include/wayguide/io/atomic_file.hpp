#pragma once
/// @file
/// Result files that are whole or absent: written to a temporary name beside the target, flushed,
/// and renamed over it (POSIX rename is atomic within a file system).

#include <filesystem>
#include <string>

namespace wayguide::io {

/// Writes `contents` to `path` atomically; throws std::runtime_error naming the path and the
/// system's reason on failure (the previous file, if any, is left untouched).
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

/// Creates `dir` (and parents) and checks that a file can be created in it; throws
/// std::runtime_error naming the folder otherwise. Call before a run starts.
void ensure_writable_directory(const std::filesystem::path& dir);

}  // namespace wayguide::io
