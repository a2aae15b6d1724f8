/// libFuzzer harness: column-mapping YAML (estimators::parse_column_mapping). Its documented
/// error is std::invalid_argument naming the file and the key.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "wayguide/estimators/log_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wayguide::estimators;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse_column_mapping(text, "fuzz/mapping.yaml").validate();
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    wayguide::fuzz::unexpected_exception("parse_column_mapping", e);
  }
  return 0;
}
