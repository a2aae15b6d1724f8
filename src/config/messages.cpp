#include "wayguide/config/messages.hpp"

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
  std::cerr << (kind == MessageKind::Note ? "wayguide: note: " : "wayguide: warning: ") << text
            << "\n";
}

}  // namespace

MessageSink set_message_sink(MessageSink sink) {
  const std::lock_guard<std::mutex> lock(sink_mutex());
  return std::exchange(current_sink(), std::move(sink));
}

void note(const std::string& text) { give(MessageKind::Note, text); }
void warning(const std::string& text) { give(MessageKind::Warning, text); }

}  // namespace wayguide::config
