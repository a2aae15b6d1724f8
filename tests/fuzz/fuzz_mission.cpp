/// libFuzzer harness: ground-station missions, QGroundControl .plan (JSON) and QGC WPL 110 text
/// (scenario::parse_qgc_plan / parse_qgc_wpl); the first byte picks the reader. Bad input must be
/// a MissionFileError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/scenario/mission_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wayguide::scenario;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (data[0] % 2 == 0) {
      (void)parse_qgc_plan(text, "fuzz.plan");
    } else {
      (void)parse_qgc_wpl(text, "fuzz.waypoints");
    }
  } catch (const MissionFileError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_qgc_mission", e);
  }
  return 0;
}
