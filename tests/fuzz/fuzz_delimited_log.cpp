/// libFuzzer harness: delimited text logs (estimators::parse_delimited_log) through the three
/// presets, wayguide's timeseries.csv, the ACSL log and the NanoBench log; the first byte picks
/// the preset, the rest is the log. Bad input must be a LogError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/estimators/log_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wayguide::estimators;
  if (size == 0) return 0;
  static const ColumnMapping presets[3] = {mapping_preset("wayguide"), mapping_preset("acsl"),
                                           mapping_preset("nanobench")};
  const ColumnMapping& mapping = presets[data[0] % 3];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    (void)parse_delimited_log(text, "fuzz.csv", mapping);
  } catch (const LogError&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_delimited_log", e);
  }
  return 0;
}
