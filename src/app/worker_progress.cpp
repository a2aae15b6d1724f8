#include "worker_progress.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "wayguide/config/csv.hpp"

namespace wayguide::app {

namespace fs = std::filesystem;

namespace {

// The file's bytes from `from` on; empty when it cannot be read (not yet there, or just replaced).
std::string read_from(const fs::path& file, std::uintmax_t from) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  in.seekg(static_cast<std::streamoff>(from));
  if (!in) return {};
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The file's inode, or 0 when it is not there.
std::uintmax_t file_id(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return 0;
  return static_cast<std::uintmax_t>(st.st_ino);
}

}  // namespace

WorkerProgress::WorkerProgress(std::vector<fs::path> dirs) {
  workers_.reserve(dirs.size());
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    Worker w;
    w.dir = std::move(dirs[k]);
    w.shard = k;
    workers_.push_back(std::move(w));
  }
}

std::size_t WorkerProgress::count_lines(Worker& w, const std::string& text) const {
  std::size_t used = 0;
  for (;;) {
    const std::size_t end = text.find('\n', used);
    if (end == std::string::npos) return used;  // a line still being written waits
    const std::vector<std::string> fields = config::split_csv_line(text.substr(used, end - used));
    used = end + 1;
    if (w.status_column < 0) {
      const auto at = std::find(fields.begin(), fields.end(), "status");
      w.status_column = at == fields.end() ? static_cast<long>(fields.size())
                                           : static_cast<long>(at - fields.begin());
      continue;
    }
    // The run index is the first field; a row of another shard (a resumed attempt's) is skipped.
    if (fields.empty() || fields.front().size() > 18 || !config::is_digits(fields.front()))
      continue;
    const std::size_t run = std::stoull(fields.front());
    if (run % workers_.size() != w.shard) continue;
    ++w.done;
    const auto status = static_cast<std::size_t>(w.status_column);
    if (status < fields.size() && fields[status] != "completed") ++w.failed;
  }
}

void WorkerProgress::poll(const std::vector<bool>& exited) {
  for (std::size_t k = 0; k < workers_.size(); ++k) {
    Worker& w = workers_[k];
    if (w.final) continue;
    const fs::path journal = w.dir / "journal.csv";
    const std::uintmax_t id = file_id(journal);
    if (id == 0) {
      // No journal: not started yet, or finished (runs.csv written, the journal removed).
      if (k < exited.size() && exited[k]) {
        w.done = w.failed = 0;
        w.status_column = -1;
        w.offset = 0;
        count_lines(w, read_from(w.dir / "runs.csv", 0));
        w.final = true;
      }
      continue;
    }
    if (id != w.journal_id) {  // a new journal: count it from its start
      w.journal_id = id;
      w.offset = 0;
      w.done = w.failed = 0;
      w.status_column = -1;
    }
    const std::string text = read_from(journal, w.offset);
    if (file_id(journal) != id) continue;  // replaced while read: read the new one next time
    w.offset += count_lines(w, text);
  }
}

std::size_t WorkerProgress::done() const {
  std::size_t n = 0;
  for (const Worker& w : workers_) n += w.done;
  return n;
}

std::size_t WorkerProgress::failed() const {
  std::size_t n = 0;
  for (const Worker& w : workers_) n += w.failed;
  return n;
}

}  // namespace wayguide::app
