#pragma once
/// @file
/// Reading YAML with errors that name the file, the line and the key.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wayguide::config {

/// A user's file is wrong: the message names the file, the line and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A YAML mapping being read, with where it came from. Every accessor names `path.key` and the
/// line in its error. `finish()` rejects keys nobody asked for.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback);
  double positive(const std::string& key, double fallback);     ///< > 0
  double nonnegative(const std::string& key, double fallback);  ///< >= 0
  double heading(const std::string& key, double fallback);      ///< parse_heading
  bool boolean(const std::string& key, bool fallback);
  /// Text, checked to be UTF-8 (it may reach JSON and CSV outputs) and at most kMaxTextBytes.
  std::string string(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t fallback);
  /// A list of exactly `n` numbers (or one number, repeated).
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback, int n);
  Eigen::VectorXd positive_vector(const std::string& key, const Eigen::VectorXd& fallback, int n);
  YamlMap map(const std::string& key);                       ///< a nested mapping (empty if absent)
  YAML::Node node(const std::string& key);                   ///< raw access; marks the key as used
  std::vector<YAML::Node> sequence(const std::string& key);  ///< a list (empty if absent)

  /// Throws ConfigError for the first key that was never read.
  void finish() const;

  /// "file:line: path.key: message".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// "file:line: path: message" at this map's own position.
  [[noreturn]] void fail_here(const std::string& message) const;
  std::string where(const YAML::Node& node) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& yaml() const { return node_; }

 private:
  std::optional<YAML::Node> get(const std::string& key);
  double to_number(const YAML::Node& value, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::vector<std::string> used_;
};

/// The longest text value (a name, a label, a path) a file may give: 4096 bytes, PATH_MAX.
inline constexpr std::size_t kMaxTextBytes = 4096;

/// The most an input file (a scenario, campaign, model or mission file) may hold: 64 MiB, some
/// twenty times a scenario of 10⁵ waypoints. Larger is refused before it is parsed, so that a
/// device (/dev/zero, /dev/urandom) or a wrong file ends in an error, not a hang or an
/// exhausted memory.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

/// The bytes of `file` (a regular file, a pipe or a device), reading at most kMaxInputFileBytes.
/// Throws ConfigError "FILE: cannot open the file" or "FILE: larger than 64 MiB ...".
std::string read_input_file(const std::string& file);

/// A most number of items for the sequence at a path of mappings (`waypoints.list`), checked
/// while the text is parsed: a list far past its limit is refused after `max_items` items, before
/// the rest is read or a tree is built for it.
struct SequenceBound {
  std::string path;         ///< keys from the root, joined by '.'
  std::size_t max_items;    ///< the most items allowed
  std::string limit;        ///< the limit's name in messages ("limits.max_waypoints")
  std::string items;        ///< what an item is, plural ("waypoints")
  std::string raise_where;  ///< where the limit is raised ("the scenario's limits section")
};

/// Loads a YAML file (read_input_file); a syntax error, a duplicate key or a sequence past its
/// bound names the file and line.
YAML::Node load_yaml_file(const std::string& file, const std::vector<SequenceBound>& bounds = {});

/// The length of the well-formed UTF-8 sequence that starts at `text[i]` (1 for ASCII; RFC 3629:
/// no overlong forms, no UTF-16 surrogates, nothing past U+10FFFF), 0 where none starts there.
std::size_t utf8_sequence_length(std::string_view text, std::size_t i);

/// The offset of the first byte of `text` that does not belong to well-formed UTF-8, or npos.
std::size_t first_invalid_utf8(const std::string& text);

/// Parses YAML text (`file` names it in messages). A syntax error is a ConfigError with the
/// line; so is a key given twice in one mapping (yaml-cpp would keep the first silently), with
/// both lines and the key's path.
YAML::Node parse_yaml_text(const std::string& text, const std::string& file,
                           const std::vector<SequenceBound>& bounds = {});

/// Throws ConfigError for the first mapping in the first document of `text` that has a key
/// twice (file, both lines, the key's path); a syntax error is a YAML::Exception.
void reject_duplicate_keys(const std::string& text, const std::string& file,
                           const std::vector<SequenceBound>& bounds = {});

/// Reads a number from a scalar node, accepting `pi`-expressions such as "pi/6" or "-2*pi/3".
double parse_number(const YAML::Node& value, const std::string& where);

/// The largest |heading| a file may give, rad: past 10⁶ rad a double no longer holds an angle to
/// a nanoradian, so a heading of 1e308 names no direction.
inline constexpr double kMaxHeadingRad = 1e6;

/// parse_number for a heading: also refused past ±kMaxHeadingRad, saying why.
double parse_heading(const YAML::Node& value, const std::string& where);

}  // namespace wayguide::config
