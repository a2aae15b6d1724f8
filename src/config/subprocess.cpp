#include "wayguide/config/subprocess.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace wayguide::config {
namespace {

// posix_spawn's file actions, released on every path out.
class FileActions {
 public:
  FileActions() {
    if (const int rc = posix_spawn_file_actions_init(&actions_); rc != 0)
      throw std::runtime_error(std::string("posix_spawn_file_actions_init: ") + std::strerror(rc));
  }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;

  void open(int fd, const std::string& path, int flags) {
    if (const int rc = posix_spawn_file_actions_addopen(&actions_, fd, path.c_str(), flags, 0644);
        rc != 0)
      throw std::runtime_error("cannot redirect to " + path + ": " + std::strerror(rc));
  }
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_{};
};

}  // namespace

int run_program(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty() || argv.front().empty())
    throw std::invalid_argument("run_program: no program to run");
  FileActions actions;
  if (options.stdin_null) actions.open(0, "/dev/null", O_RDONLY);
  if (options.stdout_file)
    actions.open(1, options.stdout_file->string(), O_WRONLY | O_CREAT | O_TRUNC);
  if (options.stderr_file)
    actions.open(2, options.stderr_file->string(), O_WRONLY | O_CREAT | O_TRUNC);

  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  pid_t pid = 0;
  // posix_spawnp looks a bare name up on PATH and takes a path with a slash as it is.
  if (const int rc =
          posix_spawnp(&pid, argv.front().c_str(), actions.get(), nullptr, args.data(), environ);
      rc != 0)
    throw std::runtime_error("cannot run " + argv.front() + ": " + std::strerror(rc));

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error("waiting for " + argv.front() + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

}  // namespace wayguide::config
