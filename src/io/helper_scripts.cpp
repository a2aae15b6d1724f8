#include <system_error>

#include "wayguide/io/subprocess.hpp"

namespace wayguide::io {

std::filesystem::path helper_script(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path().parent_path() / "share" / "wayguide" / "tools" / name;
    if (fs::exists(installed, ec)) return installed;
  }
  fs::path source = fs::path(WAYGUIDE_SOURCE_DIR) / "tools" / name;
  if (fs::exists(source, ec)) return source;
  return {};
}

}  // namespace wayguide::io
