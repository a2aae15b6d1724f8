/// libFuzzer harness: PX4 ULog files (estimators::parse_ulog, then every topic's field names and
/// columns, then the flight record built from it). Bad input must be a LogError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/estimators/ulog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wayguide::estimators;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const UlogFile ulog = parse_ulog(std::move(bytes), "fuzz.ulg");
    (void)ulog.messages_text();
    // Decode a bounded number of columns, so that one input stays cheap.
    std::size_t columns = 0;
    for (const UlogTopic& topic : ulog.topics) {
      for (const std::string& field : topic.field_names()) {
        if (!topic.has_field(field)) wayguide::fuzz::broken_invariant("a listed field not found");
        (void)topic.column(field);
        if (++columns >= 256) break;
      }
      if (columns >= 256) break;
    }
    (void)flight_record_from_ulog(ulog, "fuzz.ulg");
  } catch (const LogError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_ulog", e);
  }
  return 0;
}
