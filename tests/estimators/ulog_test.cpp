// The ULog reader against malformed and hostile files: nested and array fields, checked sizes,
// checked timestamps, and every file of tests/data/hostile/ read in a child process whose CPU time
// and peak memory are measured.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "wayguide/estimators/ulog.hpp"

namespace wayguide::estimators {
namespace {

namespace fs = std::filesystem;

const std::string kData = WAYGUIDE_TEST_DATA_DIR;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

template <typename T>
void put(std::string& out, T value) {
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));
  out.append(buf, sizeof(T));
}

// A ULog file written message by message, as PX4's logger writes it.
struct UlogWriter {
  std::string bytes = std::string("ULog\x01\x12\x35\x01", 8) + std::string(8, '\0');
  void message(char type, const std::string& body) {
    put<std::uint16_t>(bytes, static_cast<std::uint16_t>(body.size()));
    bytes.push_back(type);
    bytes += body;
  }
  void format(const std::string& text) { message('F', text); }
  void subscribe(std::uint16_t id, const std::string& topic) {
    std::string body(1, '\0');
    put<std::uint16_t>(body, id);
    message('A', body + topic);
  }
  void data(std::uint16_t id, const std::string& payload) {
    std::string body;
    put<std::uint16_t>(body, id);
    message('D', body + payload);
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const LogError& e) {
    return e.what();
  }
  return "";
}

// A hovering flight with position and setpoint at 100 Hz; `stamp(k)` gives sample k's time, µs.
std::string flight(int samples, const std::function<std::uint64_t(int)>& stamp) {
  UlogWriter w;
  w.format(
      "vehicle_local_position:uint64_t timestamp;float x;float y;float z;float heading;"
      "float vx;float vy;float vz;");
  w.format("vehicle_local_position_setpoint:uint64_t timestamp;float x;float y;float z;float yaw;");
  w.subscribe(0, "vehicle_local_position");
  w.subscribe(1, "vehicle_local_position_setpoint");
  for (int k = 0; k < samples; ++k) {
    std::string lp;
    put<std::uint64_t>(lp, stamp(k));
    for (float v : {0.01f * static_cast<float>(k), 0.0f, -1.0f, 0.0f, 1.0f, 0.0f, 0.0f}) {
      put<float>(lp, v);
    }
    w.data(0, lp);
    std::string sp;
    put<std::uint64_t>(sp, stamp(k));
    for (float v : {1.0f, 0.0f, -1.0f, 0.0f}) put<float>(sp, v);
    w.data(1, sp);
  }
  return w.bytes;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& needle) {
  for (const auto& l : lines) {
    if (l.find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(UlogReader, NestedAndArrayFieldsAreAddressedByDottedNames) {
  UlogWriter w;
  w.format("vec3:float[3] v;uint8_t[4] _padding0;");
  w.format("imu:uint64_t timestamp;int16_t[2] accel;vec3[2] axes;char[4] label;double d;");
  w.subscribe(7, "imu");
  std::string p;
  put<std::uint64_t>(p, 1000);
  put<std::int16_t>(p, -3);
  put<std::int16_t>(p, 4);
  for (int a = 0; a < 2; ++a) {
    for (int i = 0; i < 3; ++i) put<float>(p, static_cast<float>(10 * a + i));
    p += std::string(4, '\0');
  }
  p += "abcd";
  put<double>(p, 2.5);
  w.data(7, p);
  const UlogFile u = parse_ulog(w.bytes, "nested.ulg");
  const UlogTopic* t = u.topic("imu");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->size(), 1u);
  EXPECT_EQ(t->column("accel[1]").front(), 4.0);
  EXPECT_EQ(t->column("axes[1].v[2]").front(), 12.0);
  EXPECT_EQ(t->column("d").front(), 2.5);
  EXPECT_FALSE(t->has_field("accel"));     // an array needs an index
  EXPECT_FALSE(t->has_field("accel[2]"));  // out of range
  EXPECT_FALSE(t->has_field("axes[0]"));   // a nested type is not a number
  EXPECT_FALSE(t->has_field("label[0]"));  // text is not decoded
  EXPECT_FALSE(t->has_field("axes[0]._padding0[0]"));
  const std::vector<std::string> expected = {
      "timestamp",    "accel[0]",     "accel[1]",     "axes[0].v[0]", "axes[0].v[1]",
      "axes[0].v[2]", "axes[1].v[0]", "axes[1].v[1]", "axes[1].v[2]", "d"};
  EXPECT_EQ(t->field_names(), expected);
}

TEST(UlogReader, FieldNamesOfTheSampleStartWithTimestamp) {
  const UlogFile u = read_ulog(kData + "/px4-ulog/sample_log_small.ulg");
  const auto names = u.topic("vehicle_local_position")->field_names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "timestamp");
  EXPECT_NE(std::find(names.begin(), names.end(), "vx"), names.end());
}

TEST(UlogReader, ArrayLengthOutsideOneTo65535IsAnErrorNamingFormatAndField) {
  for (const std::string length : {"0", "65536", "2147483648", "-1", "3x", ""}) {
    UlogWriter w;
    w.format("T:float[" + length + "] samples;");
    const std::string e = error_of([&] { parse_ulog(w.bytes, "arrays.ulg"); });
    EXPECT_NE(e.find("arrays.ulg: byte 16: format 'T': field 'samples': array length"),
              std::string::npos)
        << length << ": " << e;
  }
}

// Found by fuzz_ulog: a field named "v3:float[3] " was listed by field_names() but could not be
// looked up, since '[' starts an index.
TEST(UlogReader, AFieldNameWithAPathCharacterIsAnError) {
  for (const std::string name : {"a.b", "v3:float[3] ", "x]"}) {
    UlogWriter w;
    w.format("T:float " + name + ";");
    const std::string e = error_of([&] { parse_ulog(w.bytes, "names.ulg"); });
    EXPECT_NE(e.find("names.ulg: byte 16: format 'T': field name '" + name +
                     "' contains '.', '[' or ']'"),
              std::string::npos)
        << e;
  }
}

// Found by fuzz_ulog: of two fields named 'yawspeed' (one an array) the second was listed by
// field_names() but could not be looked up.
TEST(UlogReader, AFieldNameGivenTwiceInAFormatIsAnError) {
  UlogWriter w;
  w.format("T:uint64_t timestamp;float[2] yawspeed;float yawspeed;");
  const std::string e = error_of([&] { parse_ulog(w.bytes, "twice.ulg"); });
  EXPECT_NE(e.find("twice.ulg: byte 16: format 'T': field 'yawspeed' appears twice"),
            std::string::npos)
      << e;
}

TEST(UlogReader, FormatLargerThanAMessageIsAnErrorBeforeAnyAllocation) {
  UlogWriter w;
  w.format("P:uint8_t[60000] _padding0;");
  w.format("T:P[2] p;float x;");
  w.subscribe(0, "T");
  const std::string e = error_of([&] { parse_ulog(w.bytes, "big.ulg"); });
  EXPECT_NE(e.find("big.ulg"), std::string::npos) << e;
  EXPECT_NE(e.find("format 'T' is larger than 65535 bytes"), std::string::npos) << e;
}

TEST(UlogReader, AFormatThatContainsItselfIsAnError) {
  UlogWriter w;
  w.format("A:uint64_t timestamp;B b;");
  w.format("B:A a;");
  w.subscribe(0, "A");
  const std::string e = error_of([&] { parse_ulog(w.bytes, "cycle.ulg"); });
  EXPECT_NE(e.find("cycle.ulg"), std::string::npos) << e;
  EXPECT_NE(e.find("contains itself"), std::string::npos) << e;
}

TEST(UlogReader, AFormatRedefinedDifferentlyIsAnError) {
  UlogWriter w;
  w.format("T:float x;");
  w.format("T:float x;");  // the same again is harmless
  w.format("T:double x;");
  const std::string e = error_of([&] { parse_ulog(w.bytes, "twice.ulg"); });
  EXPECT_NE(e.find("twice.ulg"), std::string::npos) << e;
  EXPECT_NE(e.find("defined a second time"), std::string::npos) << e;
}

TEST(UlogReader, ADataMessageShorterThanItsFieldsIsAnError) {
  UlogWriter w;
  w.format("T:uint64_t timestamp;float x;uint8_t[3] _padding0;");
  w.subscribe(0, "T");
  std::string p;
  put<std::uint64_t>(p, 5);
  put<float>(p, 1.0f);
  w.data(0, p);                // trailing padding not written: fine
  w.data(0, p.substr(0, 10));  // x cut short
  const std::string e = error_of([&] { parse_ulog(w.bytes, "short.ulg"); });
  EXPECT_NE(e.find("short.ulg"), std::string::npos) << e;
  EXPECT_NE(e.find("has 10 bytes; its fields need 12"), std::string::npos) << e;
}

TEST(UlogReader, AMissingFieldErrorNamesTheFile) {
  // The hostile file holds its 'y' as a second 'x': refused where the format is read.
  const std::string file = kData + "/hostile/ulog-missing-field-error-without-file.ulg";
  EXPECT_EQ(error_of([&] { read_ulog(file); }),
            file + ": byte 131: format 'vehicle_local_position': field 'x' appears twice");
  // A format without 'y' reads; asking for 'y' names the file and the field it lacks.
  UlogWriter w;
  w.format("vehicle_local_position:uint64_t timestamp;float x;float z;");
  w.subscribe(0, "vehicle_local_position");
  std::string sample;
  put<std::uint64_t>(sample, 1000);
  put<float>(sample, 1.0f);
  put<float>(sample, -1.0f);
  w.data(0, sample);
  const UlogFile u = parse_ulog(w.bytes, "no-y.ulg");
  ASSERT_NE(u.topic("vehicle_local_position"), nullptr);
  EXPECT_EQ(error_of([&] { (void)u.topic("vehicle_local_position")->column("y"); }),
            "no-y.ulg: ULog topic 'vehicle_local_position' has no field 'y'");
}

TEST(UlogTimestamps, OneSampleFarInTheFutureIsDroppedWithAWarningNamingItsTime) {
  const auto bytes = flight(100, [](int k) {
    return k == 50 ? std::uint64_t{1000000000000} : std::uint64_t{1000000} + 10000u * k;
  });
  const FlightRecord r = flight_record_from_ulog(parse_ulog(bytes, "future.ulg"), "future.ulg");
  EXPECT_EQ(r.size(), 99);
  EXPECT_TRUE(any_contains(r.warnings,
                           "future.ulg: vehicle_local_position: 1 sample(s) stamped "
                           "far ahead of the samples around them dropped (first: "
                           "1e+06 s)"));
  EXPECT_LT(r.duration(), 1.0);
}

TEST(UlogTimestamps, ASampleGoingBackIsDroppedWithAWarningNamingTheTimes) {
  const auto bytes = flight(100, [](int k) {
    return std::uint64_t{1000000} + 10000u * static_cast<unsigned>(k == 60 ? 30 : k);
  });
  const FlightRecord r = flight_record_from_ulog(parse_ulog(bytes, "back.ulg"), "back.ulg");
  EXPECT_EQ(r.size(), 99);
  EXPECT_TRUE(any_contains(r.warnings,
                           "1 sample(s) whose timestamp is not after the one before "
                           "dropped (first: 1.3 s after 1.59 s)"));
}

TEST(UlogTimestamps, AGapOfMoreThanAMinuteIsAnErrorNamingBothTimes) {
  const auto bytes = flight(100, [](int k) {
    return std::uint64_t{1000000} + 10000u * k + (k >= 50 ? std::uint64_t{3600000000} : 0);
  });
  const UlogFile u = parse_ulog(bytes, "gap.ulg");
  const std::string e = error_of([&] { flight_record_from_ulog(u, "gap.ulg"); });
  EXPECT_NE(e.find("gap.ulg: vehicle_local_position: timestamps jump from 1.49 s to 3601.5 s"),
            std::string::npos)
      << e;
}

TEST(UlogTimestamps, MostSamplesGoingBackIsAnError) {
  const auto bytes = flight(100, [](int k) {
    return k < 20 ? std::uint64_t{50000000} + 10000u * k : std::uint64_t{1000000} + 10000u * k;
  });
  const UlogFile u = parse_ulog(bytes, "clock.ulg");
  const std::string e = error_of([&] { flight_record_from_ulog(u, "clock.ulg"); });
  EXPECT_NE(e.find("clock.ulg: vehicle_local_position: timestamps go back in time"),
            std::string::npos)
      << e;
}

// What happened when a child process read one file.
struct ChildRead {
  int exit_code = -1;  // 0 clean read, 1 LogError, 2 another exception, 128 + N signal N
  std::string message;
  double cpu_s = 0.0;
  long max_rss_kb = 0;
};

ChildRead run_in_child(const std::function<std::string()>& work);

ChildRead read_in_child(const std::string& file, bool idle = false) {
  return run_in_child([&]() -> std::string {
    if (idle) return "clean read";
    const UlogFile u = read_ulog(file);
    const FlightRecord r = flight_record_from_ulog(u, file);
    std::string message = "clean read: " + std::to_string(r.size()) + " samples";
    for (const auto& w : r.warnings) message += "\n" + w;
    return message;
  });
}

// Runs `work` in a forked child; exit 0 with its text, 1 with a LogError's, 2 with another
// exception's.
ChildRead run_in_child(const std::function<std::string()>& work) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(kSanitized ? 60 : 10);  // a hang ends as SIGALRM, not as a stuck test
    int code = 0;
    std::string message;
    try {
      message = work();
    } catch (const LogError& e) {
      code = 1;
      message = e.what();
    } catch (const std::exception& e) {
      code = 2;
      message = e.what();
    }
    (void)!::write(fds[1], message.data(), message.size());
    ::_exit(code);
  }
  ::close(fds[1]);
  ChildRead out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.message.append(buf, n);
  ::close(fds[0]);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0) {}
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  out.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  out.max_rss_kb = usage.ru_maxrss;
  return out;
}

struct Hostile {
  const char* file;
  const char* expected;  // in the error; nullptr: a clean read
};

// Every file of tests/data/hostile/ (README.md there says what each does to a naive reader).
const Hostile kHostile[] = {
    {"ulog-negative-offset-segv.ulg", "array length '[1000000]' is not 1..65535"},
    {"ulog-padding-2e9-hang.ulg", "array length '[2147483647]' is not 1..65535"},
    {"ulog-wide-nesting-hang.ulg", "format 'L2' is larger than 65535 bytes"},
    {"ulog-float-array-2e7-1.8GB.ulg", "array length '[20000000]' is not 1..65535"},
    {"ulog-float-array-2e9-oom.ulg", "array length '[2000000000]' is not 1..65535"},
    {"ulog-nested-1e9-fields-oom.ulg", "format 'Q' is larger than 65535 bytes"},
    {"ulog-many-subscriptions-oom.ulg", "no samples of 'vehicle_local_position'"},
    {"ulog-one-future-timestamp-oom.ulg", nullptr},
    {"ulog-x-only-nan-model.ulg", nullptr},
    {"ulog-missing-field-error-without-file.ulg", "field 'x' appears twice"},
};

TEST(UlogHostileFiles, EachIsReadWithinASecondAndAFewMegabytesToAnErrorNamingTheFile) {
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kData + "/hostile")) {
    files += entry.path().extension() == ".ulg" ? 1 : 0;
  }
  ASSERT_EQ(files, std::size(kHostile)) << "a file in tests/data/hostile/ without a case here";
  const ChildRead idle = read_in_child("", true);
  // Release: 1 s and 8 MB above an idle child; ASan's redzones and quarantine need more.
  const double max_cpu_s = kSanitized ? 10.0 : 1.0;
  const long max_extra_kb = kSanitized ? 200 * 1024 : 8 * 1024;
  for (const auto& h : kHostile) {
    const std::string file = kData + "/hostile/" + h.file;
    const ChildRead r = read_in_child(file);
    SCOPED_TRACE(std::string(h.file) + ": " + r.message);
    std::printf("%-42s exit %d, %.3f s CPU, %ld kB above an idle child\n", h.file, r.exit_code,
                r.cpu_s, r.max_rss_kb - idle.max_rss_kb);
    EXPECT_LT(r.cpu_s, max_cpu_s);
    EXPECT_LT(r.max_rss_kb - idle.max_rss_kb, max_extra_kb);
    if (h.expected == nullptr) {
      EXPECT_EQ(r.exit_code, 0);
    } else {
      EXPECT_EQ(r.exit_code, 1);
      EXPECT_EQ(r.message.rfind(file + ": ", 0), 0u) << "the error does not start with the file";
      EXPECT_NE(r.message.find(h.expected), std::string::npos);
    }
  }
}

TEST(UlogHostileFiles, EveryBitFlipOfEveryLengthFieldIsReadInBoundedMemory) {
  const std::string seed = kData + "/../fuzz/corpus/ulog/triplet.ulg";
  std::string bytes;
  {
    std::ifstream in(seed, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  const ChildRead idle = read_in_child("", true);
  const ChildRead r = run_in_child([&]() -> std::string {
    std::size_t reads = 0, errors = 0;
    for (std::size_t pos = 16; pos + 3 <= bytes.size();) {
      const std::size_t size =
          static_cast<unsigned char>(bytes[pos]) |
          (static_cast<std::size_t>(static_cast<unsigned char>(bytes[pos + 1])) << 8);
      for (int bit = 0; bit < 16; ++bit) {
        std::string flipped = bytes;
        flipped[pos + static_cast<std::size_t>(bit / 8)] ^= static_cast<char>(1 << (bit % 8));
        ++reads;
        try {
          const UlogFile u = parse_ulog(flipped, "flipped.ulg");
          for (const auto& t : u.topics) {
            for (const auto& f : t.field_names()) (void)t.column(f);
          }
        } catch (const LogError&) {
          ++errors;
        }
      }
      pos += 3 + size;
    }
    return std::to_string(reads) + " reads, " + std::to_string(errors) + " errors";
  });
  SCOPED_TRACE(r.message);
  std::printf("%s: %.3f s CPU, %ld kB above an idle child\n", r.message.c_str(), r.cpu_s,
              r.max_rss_kb - idle.max_rss_kb);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_LT(r.cpu_s, kSanitized ? 20.0 : 2.0);
  EXPECT_LT(r.max_rss_kb - idle.max_rss_kb, kSanitized ? 200 * 1024 : 8 * 1024);
}

TEST(UlogHostileFiles, TheFutureTimestampIsAWarningAndTheRestOfTheLogIsKept) {
  const std::string file = kData + "/hostile/ulog-one-future-timestamp-oom.ulg";
  const FlightRecord r = flight_record_from_ulog(read_ulog(file), file);
  EXPECT_EQ(r.size(), 5999);
  EXPECT_TRUE(any_contains(r.warnings, "1 sample(s) stamped far ahead"));
  EXPECT_LT(r.duration(), 3600.0);
}

}  // namespace
}  // namespace wayguide::estimators

namespace wayguide::estimators {
namespace {

// The fuzzer's ULog seeds (tests/fuzz/make_corpus.py) must read, so that fuzzing starts deep in
// the reader: each gives the outcome it was written for.
TEST(UlogFuzzSeeds, EachReadsToTheOutcomeItWasWrittenFor) {
  const std::string dir = kData + "/../fuzz/corpus/ulog/";
  const auto record = [&](const std::string& f) {
    return flight_record_from_ulog(read_ulog(dir + f), f);
  };
  EXPECT_EQ(record("flight.ulg").size(), 20);
  EXPECT_EQ(record("truncated.ulg").size(), 20);  // the last setpoint is cut
  EXPECT_EQ(record("triplet.ulg").size(), 15);
  EXPECT_NE(record("triplet.ulg").source.find("position_setpoint_triplet"), std::string::npos);
  EXPECT_EQ(record("trajectory.ulg").size(), 12);
  EXPECT_EQ(record("time-jump.ulg").size(), 19);
  EXPECT_EQ(record("time-back.ulg").size(), 19);
  EXPECT_NE(error_of([&] { record("time-gap.ulg"); }).find("timestamps jump"), std::string::npos);
  const UlogFile triplet = read_ulog(dir + "triplet.ulg");
  ASSERT_NE(triplet.topic("sensor_combined", 1), nullptr);
  EXPECT_EQ(triplet.topic("sensor_combined", 1)->column("accel[2]").back(), -3.0);
  ASSERT_NE(triplet.topic("wind"), nullptr);
  EXPECT_FLOAT_EQ(static_cast<float>(triplet.topic("wind")->column("s[1].gyro_rad[2]").back()),
                  0.3f);
  const UlogFile limits = read_ulog(dir + "limits.ulg");
  ASSERT_NE(limits.topic("n29"), nullptr);
  std::string deepest;
  for (int d = 0; d < 29; ++d) deepest += "inner.";
  EXPECT_EQ(limits.topic("n29")->column(deepest + "x"), std::vector<double>{2.0});
}

}  // namespace
}  // namespace wayguide::estimators
