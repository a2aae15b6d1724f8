#include "wayguide/config/messages.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <utility>

#include "wayguide/config/yaml_util.hpp"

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

}  // namespace

std::string shortened(std::string_view text, std::size_t most) {
  if (text.size() <= most) return printable(text);
  std::size_t cut = 0;
  while (cut < most) {
    const std::size_t n = std::max<std::size_t>(1, utf8_sequence_length(text, cut));
    if (cut + n > most) break;
    cut += n;
  }
  return printable(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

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
    // A well-formed non-ASCII character, unless it is a C1 control (U+0080–U+009F: C2 80–9F).
    if (const std::size_t n = c >= 0x80 ? utf8_sequence_length(text, i) : 0;
        n > 0 && !(c == 0xC2 && static_cast<unsigned char>(text[i + 1]) <= 0x9F)) {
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
