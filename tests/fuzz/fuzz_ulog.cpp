/// libFuzzer harness: PX4 ULog files (estimators::parse_ulog, then the flight record built from
/// it). Bad input must be a LogError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/estimators/ulog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wayguide::estimators;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const UlogFile ulog = parse_ulog(bytes, "fuzz.ulg");
    (void)ulog.messages_text();
    (void)flight_record_from_ulog(ulog, "fuzz.ulg");
  } catch (const LogError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_ulog", e);
  }
  return 0;
}
