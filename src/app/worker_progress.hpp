#pragma once
/// @file
/// Where a campaign's worker processes stand, read from their folders: each worker appends one
/// flushed line per finished run to its journal.csv, and once it has finished it has written
/// runs.csv and removed the journal. Private to the app library (run_campaign_in_processes).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace wayguide::app {

class WorkerProgress {
 public:
  /// One folder per worker: worker k (from 1) flies shard k of `dirs.size()`, the runs whose
  /// index i has i % dirs.size() == k − 1.
  explicit WorkerProgress(std::vector<std::filesystem::path> dirs);

  /// Reads what the workers have written since the last call: only the new whole lines of a
  /// journal, and a journal that was replaced (as a worker does when it starts) again from its
  /// start. `exited[k]`: worker k + 1 has ended, so its runs.csv, when its journal is gone, is
  /// its final count. Only rows of a worker's own shard count (a resumed worker's folder starts
  /// with the whole earlier attempt). A file that cannot be read yet counts as nothing done.
  void poll(const std::vector<bool>& exited);

  std::size_t done() const;    ///< finished runs over all workers
  std::size_t failed() const;  ///< of those, runs whose status is not `completed`

 private:
  struct Worker {
    std::filesystem::path dir;
    std::size_t shard = 0;  ///< from 0
    std::size_t done = 0;
    std::size_t failed = 0;
    bool final = false;             ///< runs.csv read: the counts are the worker's last
    std::uintmax_t journal_id = 0;  ///< the inode of the journal read so far (0: none)
    std::uintmax_t offset = 0;      ///< bytes of it read, whole lines
    long status_column = -1;        ///< from its header; -1 before the header is read
  };
  // Counts the whole lines of `text` (a header first when w.offset is 0); returns the bytes used.
  std::size_t count_lines(Worker& w, const std::string& text) const;
  std::vector<Worker> workers_;
};

}  // namespace wayguide::app
