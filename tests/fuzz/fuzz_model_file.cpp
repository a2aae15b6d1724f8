/// libFuzzer harness: the identified-model file (scenario::load_model_file). It reads only from a path,
/// so each input is written to a per-process temporary file first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/model_file.hpp"

namespace {

const std::string& temp_path() {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("wayguide-fuzz-model-" + std::to_string(::getpid()) + ".yaml"))
                                      .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(temp_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)wayguide::scenario::load_model_file(temp_path());
  } catch (const wayguide::config::ConfigError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("load_model_file", e);
  }
  return 0;
}
