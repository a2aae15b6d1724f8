#include "wayguide/estimators/ulog.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>

namespace wayguide::estimators {
namespace {

/// The largest body a ULog message can have: its size field has 16 bits. No format whose size is
/// larger can be logged, so every size and offset is bounded by this before it is used.
constexpr std::uint64_t kMaxMessage = 65535;
/// Formats nest a few levels in PX4 (position_setpoint_triplet → position_setpoint); a chain longer
/// than this is hostile and would only deepen the recursion.
constexpr int kMaxDepth = 32;
/// field_names() refuses to build more than this many bytes of names.
constexpr std::size_t kMaxNameBytes = std::size_t{16} << 20;

enum class Basic {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float,
  Double,
  Bool,
  Char
};

int basic_size(Basic b) {
  switch (b) {
    case Basic::Int8:
    case Basic::UInt8:
    case Basic::Bool:
    case Basic::Char:
      return 1;
    case Basic::Int16:
    case Basic::UInt16:
      return 2;
    case Basic::Int32:
    case Basic::UInt32:
    case Basic::Float:
      return 4;
    case Basic::Int64:
    case Basic::UInt64:
    case Basic::Double:
      return 8;
  }
  return 0;
}

bool parse_basic(std::string_view s, Basic& out) {
  static const std::pair<const char*, Basic> table[] = {
      {"int8_t", Basic::Int8},     {"uint8_t", Basic::UInt8},   {"int16_t", Basic::Int16},
      {"uint16_t", Basic::UInt16}, {"int32_t", Basic::Int32},   {"uint32_t", Basic::UInt32},
      {"int64_t", Basic::Int64},   {"uint64_t", Basic::UInt64}, {"float", Basic::Float},
      {"double", Basic::Double},   {"bool", Basic::Bool},       {"char", Basic::Char}};
  for (const auto& [name, b] : table) {
    if (s == name) {
      out = b;
      return true;
    }
  }
  return false;
}

template <typename T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // ULog is little-endian, as every PX4 target and this machine
  return v;
}

double read_basic(Basic b, const char* p) {
  switch (b) {
    case Basic::Int8:
      return load<std::int8_t>(p);
    case Basic::UInt8:
      return load<std::uint8_t>(p);
    case Basic::Bool:
      return load<std::uint8_t>(p) != 0 ? 1.0 : 0.0;
    case Basic::Char:
      return load<char>(p);
    case Basic::Int16:
      return load<std::int16_t>(p);
    case Basic::UInt16:
      return load<std::uint16_t>(p);
    case Basic::Int32:
      return load<std::int32_t>(p);
    case Basic::UInt32:
      return load<std::uint32_t>(p);
    case Basic::Int64:
      return static_cast<double>(load<std::int64_t>(p));
    case Basic::UInt64:
      return static_cast<double>(load<std::uint64_t>(p));
    case Basic::Float:
      return load<float>(p);
    case Basic::Double:
      return load<double>(p);
  }
  return 0.0;
}

bool is_padding(const std::string& field_name) { return field_name.rfind("_padding", 0) == 0; }

}  // namespace

namespace detail {

struct UlogField {
  std::string type;  ///< basic or nested format name, as written
  std::string name;
  bool array = false;
  std::uint64_t count = 1;  ///< elements, 1..kMaxMessage
  bool basic = false;
  Basic basic_type = Basic::UInt8;
  const UlogFormat* nested = nullptr;  ///< set when resolved, for a non-basic type
  std::uint64_t offset = 0;            ///< bytes from the start of the format, set when resolved
  std::uint64_t element_size = 0;      ///< set when resolved
  /// Whether the reader decodes it: not padding, not char (text), not a nested type that holds
  /// nothing numeric.
  bool numeric = false;
};

struct UlogFormat {
  std::string name;
  std::string text;  ///< the whole 'F' message, to tell a repeated definition from a changed one
  std::vector<UlogField> fields;
  enum class State { Unresolved, Resolving, Resolved } state = State::Unresolved;
  std::uint64_t size = 0;    ///< bytes, <= kMaxMessage
  std::uint64_t extent = 0;  ///< end of the last numeric byte: a data payload must be this long
};

struct UlogData {
  std::string file;
  std::string bytes;
  std::map<std::string, UlogFormat, std::less<>> formats;
};

}  // namespace detail

namespace {

using detail::UlogData;
using detail::UlogField;
using detail::UlogFormat;

struct Location {
  Basic type = Basic::UInt8;
  std::uint64_t offset = 0;
};

/// Parses "index]" after a '['; false unless a decimal number < count.
bool parse_index(std::string_view text, std::uint64_t count, std::uint64_t& index) {
  if (text.size() < 2 || text.back() != ']') return false;
  text.remove_suffix(1);
  if (text.size() > 6) return false;
  index = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    index = index * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return index < count;
}

/// Finds `path` ("x", "current.x", "accel[1]", "a[2].b") in `format` without building any name.
bool locate(const UlogFormat* format, std::string_view path, Location& out) {
  std::uint64_t base = 0;
  for (int depth = 0; format != nullptr && depth <= kMaxDepth; ++depth) {
    const auto dot = path.find('.');
    std::string_view token = path.substr(0, dot);
    const auto bracket = token.find('[');
    const std::string_view field_name = token.substr(0, bracket);
    const UlogField* field = nullptr;
    for (const auto& f : format->fields) {
      if (f.numeric && f.name == field_name) {
        field = &f;
        break;
      }
    }
    if (field == nullptr || field->array != (bracket != std::string_view::npos)) return false;
    std::uint64_t index = 0;
    if (field->array && !parse_index(token.substr(bracket + 1), field->count, index)) return false;
    const std::uint64_t offset = base + field->offset + index * field->element_size;
    if (dot == std::string_view::npos) {
      if (!field->basic) return false;
      out = {field->basic_type, offset};
      return true;
    }
    if (field->basic) return false;
    format = field->nested;
    base = offset;
    path.remove_prefix(dot + 1);
  }
  return false;
}

void append_names(const UlogFormat& format, const std::string& prefix,
                  std::vector<std::string>& out, std::size_t& bytes, const std::string& what) {
  for (const auto& f : format.fields) {
    if (!f.numeric) continue;
    for (std::uint64_t i = 0; i < f.count; ++i) {
      std::string name = prefix + f.name + (f.array ? "[" + std::to_string(i) + "]" : "");
      if (f.basic) {
        bytes += name.size() + sizeof(std::string);
        if (bytes > kMaxNameBytes) {
          throw LogError(what + ": its field names take more than " +
                         std::to_string(kMaxNameBytes >> 20) + " MiB");
        }
        out.push_back(std::move(name));
      } else {
        append_names(*f.nested, name + ".", out, bytes, what);
      }
    }
  }
}

}  // namespace

class UlogParser {
 public:
  UlogParser(std::string bytes, const std::string& name) : data_(std::make_shared<UlogData>()) {
    data_->file = name;
    data_->bytes = std::move(bytes);
  }

  UlogFile run() {
    const std::string& b = data_->bytes;
    out_.file = data_->file;
    if (b.size() < 16 || std::memcmp(b.data(), "ULog\x01\x12\x35", 7) != 0) {
      throw LogError(data_->file + ": not a ULog file (bad magic in the 16-byte header)");
    }
    out_.version = static_cast<std::uint8_t>(b[7]);
    out_.start_timestamp_us = load<std::uint64_t>(b.data() + 8);
    std::size_t pos = 16;
    // pos <= b.size() throughout, and every size below is at most 65535: no sum can wrap.
    while (b.size() - pos >= 3) {
      const std::size_t size = load<std::uint16_t>(b.data() + pos);
      const char type = b[pos + 2];
      const std::size_t body = pos + 3;
      if (size > b.size() - body) {
        out_.warnings.push_back("truncated last message (type '" + printable(type) + "') at byte " +
                                std::to_string(pos) + " dropped");
        break;
      }
      message(type, body, size, pos);
      pos = body + size;
    }
    for (auto& t : out_.topics) t.data_ = data_;
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    throw LogError(data_->file + ": byte " + std::to_string(at) + ": " + why);
  }

  void message(char type, std::size_t body, std::size_t n, std::size_t at) {
    const char* p = data_->bytes.data() + body;
    switch (type) {
      case 'B':
        break;  // flag bits: appended data is read sequentially like the rest
      case 'F':
        format(std::string(p, n), at);
        break;
      case 'I':
        info(p, n, at, false);
        break;
      case 'M':
        if (n > 1) info(p + 1, n - 1, at, false);
        break;
      case 'P':
        info(p, n, at, true);
        break;
      case 'Q':
        if (n > 1) info(p + 1, n - 1, at, true);
        break;
      case 'A':
        add(p, n, at);
        break;
      case 'R':
        break;
      case 'D':
        data(body, n, at);
        break;
      case 'L': {
        if (n < 9) fail(at, "logging message shorter than its header");
        UlogLoggedMessage m;
        m.level = level(static_cast<unsigned char>(p[0]));
        m.timestamp_us = load<std::uint64_t>(p + 1);
        m.message.assign(p + 9, n - 9);
        out_.messages.push_back(m);
        break;
      }
      case 'C': {
        if (n < 11) fail(at, "tagged logging message shorter than its header");
        UlogLoggedMessage m;
        m.level = level(static_cast<unsigned char>(p[0]));
        m.timestamp_us = load<std::uint64_t>(p + 3);
        m.message.assign(p + 11, n - 11);
        out_.messages.push_back(m);
        break;
      }
      case 'S':
        break;
      case 'O':
        ++out_.dropouts;
        break;
      default:
        fail(at, "unknown message type 0x" + hex(type));
    }
  }

  static std::string hex(char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned char>(c));
    return buf;
  }

  static std::string printable(char c) {
    return (c >= 0x20 && c < 0x7f) ? std::string(1, c) : "0x" + hex(c);
  }

  static int level(unsigned char c) { return (c >= '0' && c <= '7') ? c - '0' : (c <= 7 ? c : 6); }

  // A format message: "name:type field;type[N] field;..." (fields parsed here, sizes resolved
  // when a subscription needs them).
  void format(const std::string& text, std::size_t at) {
    const auto colon = text.find(':');
    if (colon == std::string::npos) fail(at, "format message without ':'");
    const std::string fname = text.substr(0, colon);
    if (fname.empty()) fail(at, "format message without a name");
    const auto existing = data_->formats.find(fname);
    if (existing != data_->formats.end()) {
      if (existing->second.text == text) return;
      fail(at, "format '" + fname + "' defined a second time, differently");
    }
    UlogFormat f;
    f.name = fname;
    f.text = text;
    // A field is addressed by its name: of two with one name the second could not be found
    // (found by fuzz_ulog). A set, since a 64 KB format holds thousands of fields.
    std::set<std::string> names;  // copies: the fields vector moves its strings as it grows
    std::size_t begin = colon + 1;
    while (begin < text.size()) {
      auto end = text.find(';', begin);
      if (end == std::string::npos) end = text.size();
      const std::string item = text.substr(begin, end - begin);
      begin = end + 1;
      if (item.empty()) continue;
      f.fields.push_back(field(fname, item, at));
      if (!names.insert(f.fields.back().name).second)
        fail(at, "format '" + fname + "': field '" + f.fields.back().name + "' appears twice");
    }
    data_->formats.emplace(fname, std::move(f));
  }

  UlogField field(const std::string& fname, const std::string& item, std::size_t at) const {
    const auto space = item.find(' ');
    if (space == std::string::npos || space == 0 || space + 1 == item.size()) {
      fail(at, "format '" + fname + "': field '" + item + "' is not 'type name'");
    }
    UlogField f;
    f.type = item.substr(0, space);
    f.name = item.substr(space + 1);
    // '.', '[' and ']' address nested and array fields: a name holding one could not be found.
    if (f.name.find_first_of(".[]") != std::string::npos) {
      fail(at, "format '" + fname + "': field name '" + f.name + "' contains '.', '[' or ']'");
    }
    const auto br = f.type.find('[');
    if (br != std::string::npos) {
      const std::string digits = f.type.substr(br + 1, f.type.size() - br - 2);
      bool ok =
          f.type.back() == ']' && !digits.empty() && digits.size() <= 5 &&
          std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (ok) f.count = std::stoull(digits);
      if (!ok || f.count < 1 || f.count > kMaxMessage) {
        fail(at, "format '" + fname + "': field '" + f.name + "': array length '" +
                     f.type.substr(br) + "' is not 1.." + std::to_string(kMaxMessage) +
                     " (no ULog message holds more)");
      }
      f.array = true;
      f.type = f.type.substr(0, br);
    }
    f.basic = parse_basic(f.type, f.basic_type);
    return f;
  }

  // The size, offsets and extent of `name`, computed once (memoised in the format itself).
  UlogFormat& resolve(const std::string& name, std::size_t at, int depth) {
    const auto it = data_->formats.find(name);
    if (it == data_->formats.end()) fail(at, "unknown type '" + name + "'");
    UlogFormat& format = it->second;
    if (format.state == UlogFormat::State::Resolved) return format;
    if (format.state == UlogFormat::State::Resolving) {
      fail(at, "format '" + name + "' contains itself");
    }
    if (depth > kMaxDepth) {
      fail(at, "formats nested deeper than " + std::to_string(kMaxDepth) + " at '" + name + "'");
    }
    format.state = UlogFormat::State::Resolving;
    std::uint64_t offset = 0;
    for (auto& f : format.fields) {
      if (f.basic) {
        f.element_size = static_cast<std::uint64_t>(basic_size(f.basic_type));
      } else {
        const UlogFormat& nested = resolve(f.type, at, depth + 1);
        f.nested = &nested;
        f.element_size = nested.size;
      }
      f.offset = offset;
      // Both factors are at most kMaxMessage and the offset is too: no overflow in 64 bits.
      offset += f.element_size * f.count;
      if (offset > kMaxMessage) {
        fail(at, "format '" + name + "' is larger than " + std::to_string(kMaxMessage) +
                     " bytes (at field '" + f.name + "'): no ULog message holds it");
      }
      const bool decoded =
          !is_padding(f.name) && (f.basic ? f.basic_type != Basic::Char : f.nested->extent > 0);
      f.numeric = decoded;
      if (decoded) {
        const std::uint64_t last = f.offset + (f.count - 1) * f.element_size;
        format.extent =
            std::max(format.extent, last + (f.basic ? f.element_size : f.nested->extent));
      }
    }
    format.size = offset;
    format.state = UlogFormat::State::Resolved;
    return format;
  }

  void info(const char* p, std::size_t n, std::size_t at, bool parameter) {
    if (n < 1) fail(at, "info message without key");
    const std::size_t key_len = static_cast<unsigned char>(p[0]);
    if (1 + key_len > n) fail(at, "info key runs past its message");
    const std::string key(p + 1, key_len);
    const char* value = p + 1 + key_len;
    const std::size_t value_len = n - 1 - key_len;
    const auto space = key.find(' ');
    const std::string type = space == std::string::npos ? key : key.substr(0, space);
    const std::string k = space == std::string::npos ? key : key.substr(space + 1);
    Basic basic = Basic::Double;
    const auto br = type.find('[');
    if (br != std::string::npos && type.substr(0, br) == "char") {
      if (!parameter) out_.info[k] = std::string(value, value_len);
      return;
    }
    if (parse_basic(type, basic) && value_len >= static_cast<std::size_t>(basic_size(basic))) {
      const double v = read_basic(basic, value);
      if (parameter) {
        out_.parameters[k] = v;
      } else {
        std::ostringstream s;
        s << v;
        out_.info[k] = s.str();
      }
    }
  }

  void add(const char* p, std::size_t n, std::size_t at) {
    if (n < 3) fail(at, "subscription message shorter than its header");
    const int multi_id = static_cast<unsigned char>(p[0]);
    const auto msg_id = load<std::uint16_t>(p + 1);
    UlogTopic t;
    t.name.assign(p + 3, n - 3);
    t.multi_id = multi_id;
    t.format_ = &resolve(t.name, at, 0);
    subscriptions_[msg_id] = out_.topics.size();
    out_.topics.push_back(std::move(t));
  }

  void data(std::size_t body, std::size_t n, std::size_t at) {
    if (n < 2) fail(at, "data message shorter than its id");
    const auto msg_id = load<std::uint16_t>(data_->bytes.data() + body);
    const auto it = subscriptions_.find(msg_id);
    if (it == subscriptions_.end()) {
      fail(at,
           "data for msg_id " + std::to_string(msg_id) + ", which no subscription ('A') announced");
    }
    UlogTopic& topic = out_.topics[it->second];
    // Trailing padding is not written, so a payload may be shorter than its format; one that
    // does not hold every numeric field is an error.
    if (n - 2 < topic.format_->extent) {
      fail(at, "data message of '" + topic.name + "' has " + std::to_string(n - 2) +
                   " bytes; its fields need " + std::to_string(topic.format_->extent));
    }
    topic.messages_.push_back(body + 2);
  }

  std::shared_ptr<UlogData> data_;
  UlogFile out_;
  std::map<std::uint16_t, std::size_t> subscriptions_;  ///< msg_id → index into out_.topics
};

std::string UlogLoggedMessage::level_name() const {
  static const char* names[] = {"EMERGENCY", "ALERT",  "CRITICAL", "ERROR",
                                "WARNING",   "NOTICE", "INFO",     "DEBUG"};
  return (level >= 0 && level <= 7) ? names[level] : "UNKNOWN";
}

bool UlogTopic::has_field(const std::string& field) const {
  Location where;
  return format_ != nullptr && locate(format_, field, where);
}

std::vector<double> UlogTopic::column(const std::string& field) const {
  Location where;
  if (format_ == nullptr || !locate(format_, field, where)) {
    throw LogError((data_ ? data_->file + ": " : std::string()) + "ULog topic '" + name +
                   "' has no field '" + field + "'");
  }
  // Every payload is at least format_->extent bytes (checked when read), and the field lies
  // inside the extent.
  const char* bytes = data_->bytes.data();
  std::vector<double> out;
  out.reserve(messages_.size());
  for (const std::size_t payload : messages_) {
    out.push_back(read_basic(where.type, bytes + payload + where.offset));
  }
  return out;
}

std::vector<std::string> UlogTopic::field_names() const {
  std::vector<std::string> out;
  if (format_ == nullptr) return out;
  std::size_t bytes = 0;
  append_names(*format_, "", out, bytes,
               (data_ ? data_->file + ": " : std::string()) + "ULog topic '" + name + "'");
  return out;
}

const UlogTopic* UlogFile::topic(const std::string& name, int multi_id) const {
  for (const auto& t : topics) {
    if (t.name == name && t.multi_id == multi_id) return &t;
  }
  return nullptr;
}

std::string UlogFile::messages_text() const {
  std::string out;
  for (const auto& m : messages) {
    const auto seconds = static_cast<long long>(m.timestamp_us / 1000000ULL);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld ", seconds / 3600, (seconds / 60) % 60,
                  seconds % 60);
    out += buf + m.level_name() + ": " + m.message + "\n";
  }
  return out;
}

UlogFile parse_ulog(std::string bytes, const std::string& name) {
  return UlogParser(std::move(bytes), name).run();
}

UlogFile read_ulog(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw LogError(file + ": cannot open the ULog file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw LogError(file + ": cannot tell the size of the ULog file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw LogError(file + ": cannot read the ULog file");
  return parse_ulog(std::move(bytes), file);
}

}  // namespace wayguide::estimators
