#include "wayguide/config/messages.hpp"

#include <cstddef>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <utility>

namespace wayguide::config {
namespace {

std::mutex& sink_mutex() {
  static std::mutex m;
  return m;
}

MessageSink& current_sink() {
  static MessageSink sink;
  return sink;
}

void give(MessageKind kind, const std::string& text) {
  const std::lock_guard<std::mutex> lock(sink_mutex());
  if (const MessageSink& sink = current_sink()) {
    sink(kind, text);
    return;
  }
  std::cerr << (kind == MessageKind::Note ? "wayguide: note: " : "wayguide: warning: ")
            << printable(text) << "\n";
}

// The length of the well-formed UTF-8 sequence of a non-ASCII character at `s[i]` (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF), 0 when there is none.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 3;
    if (lead == 0xE0) lo = 0xA0;
    if (lead == 0xED) hi = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 4;
    if (lead == 0xF0) lo = 0x90;
    if (lead == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  if (lead == 0xC2 && byte(i + 1) <= 0x9F) return 0;  // a C1 control, U+0080–U+009F
  return n;
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\t' || (c >= 0x20 && c < 0x7F)) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    char escaped[5];
    std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned>(c));
    out += escaped;
    ++i;
  }
  return out;
}

MessageSink set_message_sink(MessageSink sink) {
  const std::lock_guard<std::mutex> lock(sink_mutex());
  return std::exchange(current_sink(), std::move(sink));
}

void note(const std::string& text) { give(MessageKind::Note, text); }
void warning(const std::string& text) { give(MessageKind::Warning, text); }

}  // namespace wayguide::config
