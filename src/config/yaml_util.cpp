#include "wayguide/config/yaml_util.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace wayguide::config {
namespace {

std::string heading_error(double value) {
  return fmt::format(
      "a heading of {:g} rad is past the ±{:g} rad a heading may have (a double "
      "holds no direction to a nanoradian there); give it within [-pi, pi]",
      value, kMaxHeadingRad);
}

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string location(const std::string& file, const YAML::Node& node) {
  std::ostringstream out;
  out << file;
  if (node.IsDefined() && node.Mark().line >= 0) out << ":" << node.Mark().line + 1;
  return out.str();
}

// A tiny expression reader for angles: [-]NUMBER or [-][NUMBER*]pi[/NUMBER].
bool parse_pi_expression(const std::string& text, double& value) {
  std::string s;
  for (char c : text)
    if (c != ' ') s += c;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    if (s[0] == '-') sign = -1.0;
    s.erase(0, 1);
  }
  const auto pos = s.find("pi");
  if (pos == std::string::npos) return false;
  double factor = 1.0;
  if (pos > 0) {
    if (s[pos - 1] != '*') return false;
    try {
      std::size_t used = 0;
      factor = std::stod(s.substr(0, pos - 1), &used);
      if (used != pos - 1) return false;
    } catch (...) {
      return false;
    }
  }
  double divisor = 1.0;
  const std::string rest = s.substr(pos + 2);
  if (!rest.empty()) {
    if (rest[0] != '/') return false;
    try {
      std::size_t used = 0;
      divisor = std::stod(rest.substr(1), &used);
      if (used != rest.size() - 1 || divisor == 0.0) return false;
    } catch (...) {
      return false;
    }
  }
  value = sign * factor * 3.14159265358979323846 / divisor;
  return true;
}

// Sees the parser's events, not the loaded tree: yaml-cpp keeps only the first of two equal
// keys, and an alias shared many times is walked once here, as it is written.
// It also refuses a sequence at a bounded path once it passes its bound, before the rest of the
// text is parsed and before any tree is built.
class DuplicateKeyChecker final : public YAML::EventHandler {
 public:
  DuplicateKeyChecker(std::string file, const std::vector<SequenceBound>& bounds)
      : file_(std::move(file)), bounds_(bounds) {
    for (const SequenceBound& b : bounds_)
      bounded_depth_ = std::max<std::size_t>(
          bounded_depth_,
          1 + static_cast<std::size_t>(std::count(b.path.begin(), b.path.end(), '.')));
  }

  void OnDocumentStart(const YAML::Mark& /*mark*/) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { node(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { node(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& value) override {
    node(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {
    node(mark, nullptr);
    const SequenceBound* bound = nullptr;
    if (frames_.size() <= bounded_depth_) {
      const std::string at = path();
      for (const SequenceBound& b : bounds_)
        if (b.path == at) bound = &b;
    }
    frames_.emplace_back(false);
    frames_.back().bound = bound;
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                  YAML::EmitterStyle::value /*style*/) override {
    node(mark, nullptr);
    frames_.emplace_back(true);
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  struct Frame {
    explicit Frame(bool mapping) : is_map(mapping) {}
    bool is_map = false;
    bool expecting_key = true;
    std::string key = "?";            // the key whose value comes next (maps)
    std::size_t index = 0;            // the index of the next item (sequences)
    std::map<std::string, int> seen;  // key -> its line (0-based)
    const SequenceBound* bound = nullptr;
  };

  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.is_map) out += (out.empty() ? "" : ".") + f.key;
      else out += "[" + std::to_string(f.index == 0 ? 0 : f.index - 1) + "]";
    }
    return out;
  }

  // Every node, key or value, passes here before its own children.
  void node(const YAML::Mark& mark, const std::string* scalar) {
    if (frames_.empty()) return;
    Frame& parent = frames_.back();
    if (!parent.is_map) {
      if (parent.bound && parent.index == parent.bound->max_items) {
        const SequenceBound& b = *parent.bound;
        throw ConfigError(fmt::format(
            "{}:{}: {}: more than {} = {} {} (raise it in {}); not read "
            "further",
            file_, mark.line + 1, b.path, b.limit, b.max_items, b.items, b.raise_where));
      }
      ++parent.index;
      return;
    }
    if (!parent.expecting_key) {
      parent.expecting_key = true;
      return;
    }
    parent.expecting_key = false;
    parent.key = scalar ? *scalar : "?";
    if (!scalar) return;  // a complex key: YamlMap rejects it where keys are read
    const auto [it, inserted] = parent.seen.emplace(*scalar, mark.line);
    if (!inserted) {
      std::ostringstream msg;
      msg << file_ << ":" << mark.line + 1 << ": " << path() << ": duplicate key (first at line "
          << it->second + 1 << "); a key may appear only once in a mapping";
      throw ConfigError(msg.str());
    }
  }

  std::string file_;
  const std::vector<SequenceBound>& bounds_;
  std::size_t bounded_depth_ = 0;  // the most maps above a bounded sequence
  std::vector<Frame> frames_;
};

}  // namespace

void reject_duplicate_keys(const std::string& text, const std::string& file,
                           const std::vector<SequenceBound>& bounds) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DuplicateKeyChecker checker(file, bounds);
  parser.HandleNextDocument(checker);  // YAML::Load reads the first document only
}

YAML::Node parse_yaml_text(const std::string& text, const std::string& file,
                           const std::vector<SequenceBound>& bounds) {
  YAML::Node root;
  try {
    // The event pass first: it holds no tree, so a bound it enforces costs no memory.
    reject_duplicate_keys(text, file, bounds);
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp stops at 500 nested levels with the message "bad file".
    throw ConfigError(
        fmt::format("{}:{}: lists or mappings nested {} levels deep, as deep as "
                    "the YAML reader goes; no scenario, campaign or model needs "
                    "more than a few",
                    file, e.mark.line + 1, e.depth()));
  } catch (const YAML::Exception& e) {
    std::ostringstream msg;
    msg << file << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg;
    throw ConfigError(msg.str());
  }
  return root;
}

std::string read_input_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open the file");
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (in.read(chunk.data(), chunk.size()) || in.gcount() > 0) {
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > kMaxInputFileBytes)
      throw ConfigError(file + ": larger than " + std::to_string(kMaxInputFileBytes >> 20) +
                        " MiB, more than any scenario, campaign, model or mission file holds "
                        "(a device, or the wrong file?); not read further");
    text.append(chunk.data(), got);
  }
  if (in.bad()) throw ConfigError(file + ": cannot read the file");
  return text;
}

YAML::Node load_yaml_file(const std::string& file, const std::vector<SequenceBound>& bounds) {
  return parse_yaml_text(read_input_file(file), file, bounds);
}

double parse_heading(const YAML::Node& value, const std::string& where) {
  const double v = parse_number(value, where);
  if (!(std::abs(v) <= kMaxHeadingRad)) throw ConfigError(where + ": " + heading_error(v));
  return v;
}

double parse_number(const YAML::Node& value, const std::string& where) {
  if (!value.IsScalar()) throw ConfigError(where + ": expected a number");
  const std::string& text = value.Scalar();
  double v = 0.0;
  bool ok = false;
  try {
    std::size_t used = 0;
    v = std::stod(text, &used);
    ok = used == text.size();
  } catch (...) {
    ok = false;
  }
  if (!ok) ok = parse_pi_expression(text, v);
  if (!ok) throw ConfigError(where + ": expected a number, got '" + text + "'");
  if (!std::isfinite(v)) throw ConfigError(where + ": must be finite, got " + text);
  return v;
}

std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  // RFC 3629's table: the lead byte gives the length, and the range of the second byte rules
  // out the overlong forms (E0, F0), the surrogates (ED) and what lies past U+10FFFF (F4).
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;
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
    return 0;  // a continuation byte, an overlong two-byte lead (C0, C1), or F5 and above
  }
  if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

std::size_t first_invalid_utf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string::npos;
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    fail_here("expected a mapping of keys to values");
}

std::string YamlMap::where(const YAML::Node& node) const { return location(file_, node); }

void YamlMap::fail(const std::string& key, const std::string& message) const {
  YAML::Node at = (node_.IsMap() && node_[key]) ? node_[key] : node_;
  throw ConfigError(where(at) + ": " + join_path(path_, key) + ": " + message);
}

void YamlMap::fail_here(const std::string& message) const {
  throw ConfigError(where(node_) + ": " + (path_.empty() ? std::string("<top>") : path_) + ": " +
                    message);
}

bool YamlMap::has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

std::optional<YAML::Node> YamlMap::get(const std::string& key) {
  if (std::find(used_.begin(), used_.end(), key) == used_.end()) used_.push_back(key);
  if (!node_.IsMap()) return std::nullopt;
  const YAML::Node value = node_[key];
  if (!value.IsDefined() || value.IsNull()) return std::nullopt;
  return value;
}

double YamlMap::to_number(const YAML::Node& value, const std::string& key) const {
  return parse_number(value, where(value) + ": " + join_path(path_, key));
}

double YamlMap::number(const std::string& key, double fallback) {
  const std::optional<YAML::Node> v = get(key);
  return v ? to_number(*v, key) : fallback;
}

double YamlMap::heading(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(std::abs(v) <= kMaxHeadingRad)) fail(key, heading_error(v));
  return v;
}

double YamlMap::positive(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0.0)) {
    std::ostringstream msg;
    msg << "must be > 0, got " << v;
    fail(key, msg.str());
  }
  return v;
}

double YamlMap::nonnegative(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v >= 0.0)) {
    std::ostringstream msg;
    msg << "must be >= 0, got " << v;
    fail(key, msg.str());
  }
  return v;
}

bool YamlMap::boolean(const std::string& key, bool fallback) {
  const std::optional<YAML::Node> v = get(key);
  if (!v) return fallback;
  if (!v->IsScalar()) fail(key, "expected true or false");
  const std::string s = v->Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  fail(key, "expected true or false, got '" + s + "'");
}

std::string YamlMap::string(const std::string& key, const std::string& fallback) {
  const std::optional<YAML::Node> v = get(key);
  if (!v) return fallback;
  if (!v->IsScalar()) fail(key, "expected a string");
  if (v->Scalar().size() > kMaxTextBytes)
    fail(key, fmt::format("{} bytes of text, more than the {} any name, label or path needs",
                          v->Scalar().size(), kMaxTextBytes));
  // Text goes on into JSON and CSV files, which hold UTF-8 only: a bad byte is an error here,
  // with the file and line, not a failed write after the flights.
  if (const std::size_t bad = first_invalid_utf8(v->Scalar()); bad != std::string::npos) {
    std::ostringstream msg;
    msg << "is not UTF-8 text (byte " << bad << " is 0x" << std::hex
        << static_cast<int>(static_cast<unsigned char>(v->Scalar()[bad])) << ")";
    fail(key, msg.str());
  }
  return v->Scalar();
}

std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            std::initializer_list<const char*> allowed) {
  return choice(key, fallback, std::vector<std::string>(allowed.begin(), allowed.end()));
}

std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) {
  std::string s = string(key, fallback);
  for (const std::string& a : allowed)
    if (s == a) return s;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of " + list + ", got '" + s + "'");
}

std::uint64_t YamlMap::unsigned_integer(const std::string& key, std::uint64_t fallback) {
  const std::optional<YAML::Node> v = get(key);
  if (!v) return fallback;
  if (!v->IsScalar()) fail(key, "expected a non-negative integer");
  const std::string s = v->Scalar();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    fail(key, "expected a non-negative integer, got '" + s + "'");
  try {
    return std::stoull(s);
  } catch (...) {
    fail(key, "integer out of range: '" + s + "'");
  }
}

Eigen::VectorXd YamlMap::vector(const std::string& key, const Eigen::VectorXd& fallback, int n) {
  const std::optional<YAML::Node> v = get(key);
  if (!v) return fallback;
  Eigen::VectorXd out(n);
  if (v->IsScalar()) {
    out.setConstant(to_number(*v, key));
    return out;
  }
  if (!v->IsSequence() || static_cast<int>(v->size()) != n) {
    std::ostringstream msg;
    msg << "expected a list of " << n << " numbers (or one number for all)";
    fail(key, msg.str());
  }
  for (int i = 0; i < n; ++i)
    out[i] = parse_number((*v)[static_cast<std::size_t>(i)],
                          where((*v)[static_cast<std::size_t>(i)]) + ": " + join_path(path_, key) +
                              "[" + std::to_string(i) + "]");
  return out;
}

Eigen::VectorXd YamlMap::positive_vector(const std::string& key, const Eigen::VectorXd& fallback,
                                         int n) {
  Eigen::VectorXd v = vector(key, fallback, n);
  for (int i = 0; i < n; ++i) {
    if (!(v[i] > 0.0)) {
      std::ostringstream msg;
      msg << "entry " << i << " must be > 0, got " << v[i];
      fail(key, msg.str());
    }
  }
  return v;
}

YamlMap YamlMap::map(const std::string& key) {
  const std::optional<YAML::Node> v = get(key);
  if (v && !v->IsMap()) fail(key, "expected a mapping of keys to values");
  return YamlMap(v ? *v : YAML::Node(YAML::NodeType::Map), file_, join_path(path_, key));
}

YAML::Node YamlMap::node(const std::string& key) {
  const std::optional<YAML::Node> v = get(key);
  return v ? *v : YAML::Node(YAML::NodeType::Undefined);
}

std::vector<YAML::Node> YamlMap::sequence(const std::string& key) {
  const std::optional<YAML::Node> v = get(key);
  std::vector<YAML::Node> out;
  if (!v) return out;
  if (!v->IsSequence()) fail(key, "expected a list");
  for (const auto& item : *v) out.push_back(item);
  return out;
}

void YamlMap::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& item : node_) {
    if (!item.first.IsScalar())
      throw ConfigError(where(item.first) + ": " + (path_.empty() ? std::string("<top>") : path_) +
                        ": keys must be plain text");
    const std::string& key = item.first.Scalar();
    if (std::find(used_.begin(), used_.end(), key) == used_.end()) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(where(item.first) + ": " + join_path(path_, key) +
                        ": unknown key (known here: " + known + ")");
    }
  }
}

}  // namespace wayguide::config
