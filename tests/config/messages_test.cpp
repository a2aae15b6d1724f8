// Notes and warnings of the libraries reach the sink the program set, whole, and the default
// (stderr) again once that sink's scope ends.
#include "wayguide/config/messages.hpp"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "helper_scripts.hpp"

namespace wayguide::config {
namespace {

using Message = std::pair<MessageKind, std::string>;

TEST(MessageSink, ASetSinkReceivesEveryNoteAndWarningWhole) {
  std::vector<Message> got;
  {
    const ScopedMessageSink sink(
        [&got](MessageKind k, const std::string& t) { got.emplace_back(k, t); });
    note("removed a leftover");
    warning("no figures");
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], Message(MessageKind::Note, "removed a leftover"));
  EXPECT_EQ(got[1], Message(MessageKind::Warning, "no figures"));
  // Out of the scope: the default sink, stderr, with the kind as prefix.
  ::testing::internal::CaptureStderr();
  warning("to stderr");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "wayguide: warning: to stderr\n");
  EXPECT_EQ(got.size(), 2u);
}

TEST(MessageSink, MessagesFromManyThreadsArriveOneAtATime) {
  std::vector<std::string> got;
  {
    const ScopedMessageSink sink([&got](MessageKind, const std::string& t) { got.push_back(t); });
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
      threads.emplace_back([i] {
        for (int k = 0; k < 100; ++k) note(std::to_string(i));
      });
    for (auto& t : threads) t.join();
  }
  EXPECT_EQ(got.size(), 800u);
}

TEST(MessageSink, AMissingPlottingScriptIsAWarningNotAnError) {
  std::vector<Message> got;
  const ScopedMessageSink sink(
      [&got](MessageKind k, const std::string& t) { got.emplace_back(k, t); });
  EXPECT_FALSE(cli::run_plotting_script("no_such_script.py", {"folder"}, "the CSV files"));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].first, MessageKind::Warning);
  EXPECT_NE(got[0].second.find("tools/no_such_script.py is missing"), std::string::npos)
      << got[0].second;
  EXPECT_NE(got[0].second.find("the CSV files are complete"), std::string::npos) << got[0].second;
}

TEST(Printable, KeepsTextAndUtf8AndEscapesWhatDrivesATerminal) {
  EXPECT_EQ(printable("plain, ASCII: [1, 2]\tand a\nnewline"),
            "plain, ASCII: [1, 2]\tand a\nnewline");
  EXPECT_EQ(printable("κ₀ ≥ 0, ψ̇ in rad/s, 🚁"), "κ₀ ≥ 0, ψ̇ in rad/s, 🚁");
  EXPECT_EQ(printable("\x1b[2Jcleared\r\x7f"), "\\x1B[2Jcleared\\x0D\\x7F");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  // C1 controls (0x9B is a one-byte CSI on some terminals), in UTF-8 and raw.
  EXPECT_EQ(printable("\xc2\x9b"
                      "6n \x9b"
                      "6n"),
            "\\xC2\\x9B6n \\x9B6n");
  // Not UTF-8: a lone continuation, an overlong form, a surrogate, past U+10FFFF, cut short.
  EXPECT_EQ(printable("\x80"), "\\x80");
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");
  EXPECT_EQ(printable("ok\xe2\x82"), "ok\\xE2\\x82");
  EXPECT_EQ(printable(""), "");
}

TEST(Printable, TheDefaultSinkPrintsMessagesEscaped) {
  ::testing::internal::CaptureStderr();
  warning("column '\x1b[31mred' unused");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "wayguide: warning: column '\\x1B[31mred' unused\n");
}

}  // namespace
}  // namespace wayguide::config
