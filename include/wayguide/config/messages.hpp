#pragma once
/// @file
/// Where the libraries' notes and warnings go. Library code never writes to stderr itself: it
/// calls note() or warning(), and the sink decides. The default sink writes one line to stderr,
/// "wayguide: note: TEXT" or "wayguide: warning: TEXT"; a program that embeds wayguide (the
/// Python package, a GUI, a test) sets its own with set_message_sink().

#include <functional>
#include <string>
#include <string_view>

namespace wayguide::config {

enum class MessageKind {
  Note,     ///< something done on the user's behalf (an earlier run's leftovers removed)
  Warning,  ///< a result that stands, but not as asked (no figures, a law left out)
};

using MessageSink = std::function<void(MessageKind kind, const std::string& text)>;

/// Installs `sink` for the whole process (an empty one restores the default) and returns the
/// one it replaces. Thread-safe; a message is given to one sink, whole.
MessageSink set_message_sink(MessageSink sink);

/// Gives `text` (one line, without a trailing newline) to the sink.
void note(const std::string& text);
void warning(const std::string& text);

/// `text` safe to print on a terminal: a message may quote a hostile file (a log's header, a
/// ULog's field name), so every byte that is a control character (other than newline and tab),
/// DEL, a C1 control (U+0080–U+009F) or not part of well-formed UTF-8 is written as `\xNN`.
/// Printable ASCII and well-formed UTF-8 pass unchanged.
std::string printable(std::string_view text);

/// printable(text) cut after `most` bytes of `text` (at a character's end) with "... (N bytes)"
/// appended, for echoing a name or a value that may be of any length.
std::string shortened(std::string_view text, std::size_t most = 80);

/// For the length of a scope, `sink` receives the messages; the previous one is restored after.
class ScopedMessageSink {
 public:
  explicit ScopedMessageSink(MessageSink sink) : previous_(set_message_sink(std::move(sink))) {}
  ~ScopedMessageSink() { set_message_sink(std::move(previous_)); }
  ScopedMessageSink(const ScopedMessageSink&) = delete;
  ScopedMessageSink& operator=(const ScopedMessageSink&) = delete;

 private:
  MessageSink previous_;
};

}  // namespace wayguide::config
