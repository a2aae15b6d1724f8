/// libFuzzer harness: PX4 ULog files (estimators::parse_ulog, then every topic's field names and
/// columns, then the flight record built from it). Bad input must be a LogError.
///
/// A ULog is a chain of length-prefixed messages, so a byte inserted into a message shifts every
/// message after it and the reader stops at the first broken header: plain byte mutations rarely
/// reach a format's array lengths. The custom mutator below is structure-aware: most of the time
/// it mutates the body of one message (with libFuzzer's own mutations and dictionary) and writes
/// the message's length again, sets an array length in a format to a value at a bound, or
/// duplicates or drops a whole message; the rest of the time it
/// mutates the raw bytes, length fields included.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "wayguide/estimators/ulog.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

struct Message {
  std::size_t begin = 0;  // of the 3-byte header
  std::size_t body = 0;   // bytes after the header
  char type = 0;
};

std::vector<Message> split(const std::uint8_t* data, std::size_t size) {
  std::vector<Message> out;
  std::size_t pos = 16;
  while (size >= pos + 3) {
    const std::size_t n = data[pos] | (static_cast<std::size_t>(data[pos + 1]) << 8);
    if (n > size - pos - 3) break;
    out.push_back({pos, n, static_cast<char>(data[pos + 2])});
    pos += 3 + n;
  }
  return out;
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  const std::vector<Message> messages = split(data, size);
  if (size < 16 || messages.empty() || rng() % 5 == 0)
    return LLVMFuzzerMutate(data, size, max_size);
  // Formats and subscriptions hold the sizes and names; pick them half of the time.
  std::vector<std::size_t> definitions;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i].type == 'F' || messages[i].type == 'A') definitions.push_back(i);
  }
  const std::size_t k = (!definitions.empty() && rng() % 2 == 0)
                            ? definitions[rng() % definitions.size()]
                            : rng() % messages.size();
  const Message& m = messages[k];
  if (m.body == 0) return LLVMFuzzerMutate(data, size, max_size);
  const std::size_t end = m.begin + 3 + m.body;
  std::vector<std::uint8_t> out(data, data + m.begin);
  const unsigned action = rng() % 8;
  if (action == 2 && m.type == 'F') {
    // A format's array lengths are length fields too: set one to a value at a bound.
    static const char* const lengths[] = {"0",          "1",         "255",     "256",
                                          "65535",      "65536",     "1000000", "2147483647",
                                          "2147483648", "4294967296"};
    std::string body(reinterpret_cast<const char*>(data) + m.begin + 3, m.body);
    std::vector<std::size_t> opens;
    for (std::size_t i = 0; i < body.size(); ++i) {
      if (body[i] == '[') opens.push_back(i);
    }
    const std::size_t open = opens.empty() ? 0 : opens[rng() % opens.size()];
    const std::size_t close = opens.empty() ? std::string::npos : body.find(']', open);
    if (close != std::string::npos) {
      body.replace(open + 1, close - open - 1, lengths[rng() % std::size(lengths)]);
      out.push_back(static_cast<std::uint8_t>(body.size() & 0xff));
      out.push_back(static_cast<std::uint8_t>(body.size() >> 8));
      out.push_back('F');
      out.insert(out.end(), body.begin(), body.end());
      out.insert(out.end(), data + end, data + size);
      if (body.size() <= 65535 && out.size() <= max_size) {
        std::memcpy(data, out.data(), out.size());
        return out.size();
      }
    }
    return LLVMFuzzerMutate(data, size, max_size);
  }
  if (action == 0) {         // drop the message
  } else if (action == 1) {  // repeat it
    for (int copy = 0; copy < 2; ++copy) out.insert(out.end(), data + m.begin, data + end);
  } else {
    std::vector<std::uint8_t> body(data + m.begin + 3, data + end);
    const std::size_t room = max_size > size - m.body ? max_size - (size - m.body) : 0;
    const std::size_t capacity = std::min<std::size_t>(65535, std::max(room, body.size()));
    body.resize(std::max<std::size_t>(capacity, 1));
    const std::size_t n = LLVMFuzzerMutate(body.data(), m.body, capacity);
    out.push_back(static_cast<std::uint8_t>(n & 0xff));
    out.push_back(static_cast<std::uint8_t>(n >> 8));
    out.push_back(static_cast<std::uint8_t>(m.type));
    out.insert(out.end(), body.begin(), body.begin() + static_cast<std::ptrdiff_t>(n));
  }
  out.insert(out.end(), data + end, data + size);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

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
        if (!topic.has_field(field)) {
          wayguide::fuzz::broken_invariant(("listed field '" + field + "' not found").c_str());
        }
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
