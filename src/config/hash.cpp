#include "wayguide/config/hash.hpp"

#include <fmt/format.h>

#include <cstdint>

namespace wayguide::config {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace wayguide::config
