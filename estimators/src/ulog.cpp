#include "wayguide/estimators/ulog.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

namespace wayguide::estimators {
namespace {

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

bool parse_basic(const std::string& s, Basic& out) {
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

struct FieldDef {
  std::string type;  ///< basic or nested format name
  std::string name;
  int array = 0;  ///< 0: scalar
};

struct FlatField {
  std::string name;
  Basic type;
  int offset;
};

struct Subscription {
  std::size_t topic = 0;  ///< index into UlogFile::topics
  std::vector<FlatField> layout;
  int size = 0;
};

class Parser {
 public:
  Parser(const std::string& bytes, std::string name) : b_(bytes), name_(std::move(name)) {}

  UlogFile run() {
    if (b_.size() < 16 || std::memcmp(b_.data(), "ULog\x01\x12\x35", 7) != 0) {
      throw LogError(name_ + ": not a ULog file (bad magic in the 16-byte header)");
    }
    out_.version = static_cast<std::uint8_t>(b_[7]);
    out_.start_timestamp_us = load<std::uint64_t>(b_.data() + 8);
    std::size_t pos = 16;
    while (pos + 3 <= b_.size()) {
      const auto size = load<std::uint16_t>(b_.data() + pos);
      const char type = b_[pos + 2];
      const std::size_t body = pos + 3;
      if (body + size > b_.size()) {
        out_.warnings.push_back("truncated last message (type '" + std::string(1, type) +
                                "') at byte " + std::to_string(pos) + " dropped");
        break;
      }
      message(type, b_.data() + body, size, pos);
      pos = body + size;
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    throw LogError(name_ + ": byte " + std::to_string(at) + ": " + why);
  }

  void message(char type, const char* p, std::size_t n, std::size_t at) {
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
        data(p, n, at);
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
        fail(at, std::string("unknown message type 0x") + hex(type));
    }
  }

  static std::string hex(char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned char>(c));
    return buf;
  }

  static int level(unsigned char c) { return (c >= '0' && c <= '7') ? c - '0' : (c <= 7 ? c : 6); }

  void format(const std::string& text, std::size_t at) {
    const auto colon = text.find(':');
    if (colon == std::string::npos) fail(at, "format message without ':'");
    const std::string fname = text.substr(0, colon);
    std::vector<FieldDef> fields;
    std::istringstream in(text.substr(colon + 1));
    std::string item;
    while (std::getline(in, item, ';')) {
      if (item.empty()) continue;
      const auto space = item.find(' ');
      if (space == std::string::npos) fail(at, "format '" + fname + "': field '" + item + "'");
      FieldDef f;
      f.type = item.substr(0, space);
      f.name = item.substr(space + 1);
      const auto br = f.type.find('[');
      if (br != std::string::npos) {
        f.array = std::atoi(f.type.c_str() + br + 1);
        f.type = f.type.substr(0, br);
      }
      fields.push_back(f);
    }
    formats_[fname] = fields;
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
    if (parse_basic(type, basic) && static_cast<int>(value_len) >= basic_size(basic)) {
      const double v = read_basic(basic, value);
      if (parameter) out_.parameters[k] = v;
      else {
        std::ostringstream s;
        s << v;
        out_.info[k] = s.str();
      }
    }
  }

  int type_size(const std::string& type, std::size_t at, int depth = 0) {
    Basic basic = Basic::Double;
    if (parse_basic(type, basic)) return basic_size(basic);
    if (depth > 16) fail(at, "nested formats deeper than 16 (a cycle?)");
    const auto it = formats_.find(type);
    if (it == formats_.end()) fail(at, "unknown type '" + type + "'");
    int size = 0;
    for (const auto& f : it->second)
      size += type_size(f.type, at, depth + 1) * std::max(f.array, 1);
    return size;
  }

  void flatten(const std::string& type, const std::string& prefix, int offset,
               std::vector<FlatField>& out, std::size_t at, int depth) {
    const auto it = formats_.find(type);
    if (it == formats_.end()) fail(at, "unknown format '" + type + "'");
    for (const auto& f : it->second) {
      const int count = std::max(f.array, 1);
      Basic basic = Basic::Double;
      const bool is_basic = parse_basic(f.type, basic);
      const int elem = type_size(f.type, at, depth + 1);
      const bool padding = f.name.rfind("_padding", 0) == 0;
      for (int i = 0; i < count; ++i) {
        const std::string name =
            prefix + f.name + (f.array > 0 ? "[" + std::to_string(i) + "]" : "");
        if (!padding && is_basic && basic != Basic::Char) {
          out.push_back({name, basic, offset + i * elem});
        } else if (!padding && !is_basic) {
          flatten(f.type, name + ".", offset + i * elem, out, at, depth + 1);
        }
      }
      offset += elem * count;
    }
  }

  void add(const char* p, std::size_t n, std::size_t at) {
    if (n < 3) fail(at, "subscription message shorter than its header");
    const int multi_id = static_cast<unsigned char>(p[0]);
    const auto msg_id = load<std::uint16_t>(p + 1);
    const std::string topic(p + 3, n - 3);
    Subscription s;
    flatten(topic, "", 0, s.layout, at, 0);
    s.size = type_size(topic, at);
    UlogTopic t;
    t.name = topic;
    t.multi_id = multi_id;
    for (const auto& f : s.layout) t.fields.push_back(f.name);
    s.topic = out_.topics.size();
    out_.topics.push_back(std::move(t));
    subscriptions_[msg_id] = std::move(s);
  }

  void data(const char* p, std::size_t n, std::size_t at) {
    if (n < 2) fail(at, "data message shorter than its id");
    const auto msg_id = load<std::uint16_t>(p);
    const auto it = subscriptions_.find(msg_id);
    if (it == subscriptions_.end())
      fail(at,
           "data for msg_id " + std::to_string(msg_id) + ", which no subscription ('A') announced");
    const Subscription& s = it->second;
    const char* payload = p + 2;
    const int payload_size = static_cast<int>(n - 2);
    std::vector<double> sample(s.layout.size(), std::nan(""));
    for (std::size_t i = 0; i < s.layout.size(); ++i) {
      const auto& f = s.layout[i];
      // Trailing padding is not written, so a payload may be shorter than its format; a
      // field that does not fit at all is an error.
      if (f.offset + basic_size(f.type) > payload_size) {
        fail(at, "field '" + f.name + "' of '" + out_.topics[s.topic].name +
                     "' runs past the end of its data message");
      }
      sample[i] = read_basic(f.type, payload + f.offset);
    }
    out_.topics[s.topic].samples.push_back(std::move(sample));
  }

  const std::string& b_;
  std::string name_;
  UlogFile out_;
  std::map<std::string, std::vector<FieldDef>> formats_;
  std::map<std::uint16_t, Subscription> subscriptions_;
};

}  // namespace

std::string UlogLoggedMessage::level_name() const {
  static const char* names[] = {"EMERGENCY", "ALERT",  "CRITICAL", "ERROR",
                                "WARNING",   "NOTICE", "INFO",     "DEBUG"};
  return (level >= 0 && level <= 7) ? names[level] : "UNKNOWN";
}

int UlogTopic::field_index(const std::string& field) const {
  const auto it = std::find(fields.begin(), fields.end(), field);
  return it == fields.end() ? -1 : static_cast<int>(it - fields.begin());
}

std::vector<double> UlogTopic::column(const std::string& field) const {
  const int i = field_index(field);
  if (i < 0) throw LogError("ULog topic '" + name + "' has no field '" + field + "'");
  std::vector<double> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s[static_cast<std::size_t>(i)]);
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

UlogFile parse_ulog(const std::string& bytes, const std::string& name) {
  return Parser(bytes, name).run();
}

UlogFile read_ulog(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LogError(file + ": cannot open the ULog file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_ulog(ss.str(), file);
}

FlightRecord flight_record_from_ulog(const UlogFile& ulog, const std::string& name) {
  const UlogTopic* lp = ulog.topic("vehicle_local_position");
  if (lp == nullptr || lp->samples.empty()) {
    throw LogError(name + ": no samples of 'vehicle_local_position' in the ULog file");
  }
  // The setpoint topic and its field names, in order of preference.
  struct SetpointSource {
    const char* topic;
    const char* x;
    const char* y;
    const char* z;
    const char* yaw;
  };
  static const SetpointSource sources[] = {
      {"vehicle_local_position_setpoint", "x", "y", "z", "yaw"},
      {"trajectory_setpoint", "position[0]", "position[1]", "position[2]", "yaw"},
      {"trajectory_setpoint", "x", "y", "z", "yaw"},
      {"position_setpoint_triplet", "current.x", "current.y", "current.z", "current.yaw"},
  };
  const UlogTopic* sp = nullptr;
  const SetpointSource* src = nullptr;
  for (const auto& s : sources) {
    const UlogTopic* t = ulog.topic(s.topic);
    if (t != nullptr && !t->samples.empty() && t->field_index(s.x) >= 0) {
      sp = t;
      src = &s;
      break;
    }
  }
  if (sp == nullptr) {
    throw LogError(name +
                   ": no position setpoint topic (vehicle_local_position_setpoint, "
                   "trajectory_setpoint or position_setpoint_triplet) with samples");
  }
  const auto t_lp = lp->column("timestamp");
  const auto t_sp = sp->column("timestamp");
  const std::string yaw_field = lp->field_index("heading") >= 0 ? "heading" : "yaw";
  std::vector<std::vector<double>> meas = {
      lp->column("x"),  lp->column("y"),  lp->column("z"), lp->column(yaw_field),
      lp->column("vx"), lp->column("vy"), lp->column("vz")};
  std::vector<std::vector<double>> set = {sp->column(src->x), sp->column(src->y),
                                          sp->column(src->z)};
  const bool sp_has_yaw = sp->field_index(src->yaw) >= 0;
  if (sp_has_yaw) set.push_back(sp->column(src->yaw));

  FlightRecord rec;
  rec.source = name + " (ULog: vehicle_local_position, " + sp->name + ")";
  std::vector<Eigen::Index> keep;
  std::size_t j = 0;
  std::size_t before_setpoint = 0, non_finite = 0;
  std::vector<double> last(set.size(), std::nan(""));
  std::vector<std::array<double, 12>> rows;
  double previous_t = -1.0;
  for (std::size_t i = 0; i < t_lp.size(); ++i) {
    // Hold the latest setpoint sample at or before this position sample; NaN fields (PX4 marks
    // unused setpoint axes NaN) keep the last finite value.
    while (j < t_sp.size() && t_sp[j] <= t_lp[i]) {
      for (std::size_t c = 0; c < set.size(); ++c) {
        if (std::isfinite(set[c][j])) last[c] = set[c][j];
      }
      ++j;
    }
    if (j == 0) {
      ++before_setpoint;
      continue;
    }
    std::array<double, 12> row{};
    row[0] = t_lp[i] * 1e-6;
    for (int c = 0; c < 7; ++c) row[1 + c] = meas[static_cast<std::size_t>(c)][i];
    for (std::size_t c = 0; c < set.size(); ++c) row[8 + c] = last[c];
    if (!sp_has_yaw) row[11] = row[4];
    bool finite = true;
    for (double v : row) finite = finite && std::isfinite(v);
    if (!finite) {
      ++non_finite;
      continue;
    }
    if (row[0] <= previous_t) continue;
    previous_t = row[0];
    rows.push_back(row);
  }
  if (before_setpoint > 0) {
    rec.warnings.push_back(std::to_string(before_setpoint) +
                           " position samples before the first setpoint dropped");
  }
  if (non_finite > 0) {
    rec.warnings.push_back(std::to_string(non_finite) +
                           " samples dropped for a non-finite position, velocity or setpoint");
  }
  if (!sp_has_yaw) rec.warnings.emplace_back("setpoint has no yaw: heading setpoint = heading");
  if (rows.size() < 10) {
    throw LogError(name + ": only " + std::to_string(rows.size()) +
                   " usable samples of vehicle_local_position with a setpoint");
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.resize(n);
  // NED → z-up: negate z and the heading (clockwise in NED).
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& r = rows[static_cast<std::size_t>(k)];
    rec.t(k) = r[0];
    rec.position.row(k) << r[1], r[2], -r[3], -r[4];
    rec.velocity.row(k) << r[5], r[6], -r[7], 0.0;
    rec.setpoint.row(k) << r[8], r[9], -r[10], -r[11];
  }
  unwrap_angle(rec.position.col(3));
  rec.velocity.col(3) = differentiate(rec.t, rec.position.col(3));
  for (Eigen::Index k = 0; k < n; ++k) {
    rec.setpoint(k, 3) =
        rec.position(k, 3) + std::remainder(rec.setpoint(k, 3) - rec.position(k, 3), 2.0 * M_PI);
  }
  rec.warnings.emplace_back("heading rate derived by central differences");
  return rec;
}

}  // namespace wayguide::estimators
