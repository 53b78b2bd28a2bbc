#pragma once
/// \file
/// A small, strict reader for the YAML configuration files in config/. Each stage builds its typed config
/// struct with it (see robot_config.hpp and the other loaders of this folder for examples).
///
/// yaml-cpp is a private dependency of libperceptive and does not appear here: a YamlFile owns the parsed
/// document, a YamlSection is a cheap handle to one map inside it.
///
/// Every error is a perceptive::ConfigError whose what() is one line of the form
///   `<file>: key '<dotted.path>': expected <what>, got <what was found>`
///   `<file>: key '<dotted.path>': missing (expected <what>)`
///   `<file>: key '<dotted.path>': unknown key (allowed: <k1>, <k2>, ...)`
/// where sequence elements are indexed as `a.b[2]`. Scalars found in the file are echoed verbatim when they
/// read as numbers (`got -3`) and quoted otherwise (`got 'fast'`); other nodes are named (`got a map`,
/// `got a sequence of 2`, `got null`).
///
/// Unknown keys: every getter records the key it was asked for (present or not) as known for its section.
/// After reading, YamlFile::checkNoUnknownKeys() walks the whole document and reports the first key (in
/// file order) that no getter asked for. A loader therefore reads its file completely, then calls it.
///
/// Configuration-time code: allocates, throws; never use it in a real-time path. Not thread-safe: getters
/// record keys in the shared document, so one file is read by one thread.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace perceptive {

/// Admissible interval of a number, with open or closed ends; an infinite end is unbounded.
struct ValueRange {
  double lo = -std::numeric_limits<double>::infinity();  ///< lower bound
  double hi = std::numeric_limits<double>::infinity();   ///< upper bound
  bool lo_closed = true;                                 ///< lo itself admissible
  bool hi_closed = true;                                 ///< hi itself admissible

  /// Any finite number.
  static ValueRange any() { return {}; }
  /// x > 0.
  static ValueRange positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  /// x >= 0.
  static ValueRange nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  /// x > a.
  static ValueRange above(double a) { return {a, std::numeric_limits<double>::infinity(), false, true}; }
  /// x >= a.
  static ValueRange atLeast(double a) { return {a, std::numeric_limits<double>::infinity(), true, true}; }
  /// a <= x <= b.
  static ValueRange closed(double a, double b) { return {a, b, true, true}; }
  /// a <= x < b.
  static ValueRange halfOpen(double a, double b) { return {a, b, true, false}; }
  /// 0 <= x <= 1.
  static ValueRange unitInterval() { return closed(0.0, 1.0); }

  /// True if x lies in the range (NaN never does).
  bool contains(double x) const;
  /// The condition as used in error messages: "" (unbounded), "> 0", ">= 0", "in [0, 1)", "<= 3".
  std::string describe() const;
};

class YamlSection;
namespace detail {
struct YamlDocument;  // parsed document and record of keys read (src/config/yaml_reader.cpp)
}

/// A parsed configuration file. Holds the document and the record of which keys were read.
class YamlFile {
 public:
  /// Opens and parses `path` (as given, relative to the working directory or absolute).
  /// \throws ConfigError `<path>: cannot open file (expected a readable YAML file)` if it cannot be read;
  ///   `<path>: YAML syntax error at line L, column C: <parser message>` (1-based) if it does not parse;
  ///   `<path>: top level: expected a map, got <found>` if the document is not a map (empty file: `got an
  ///   empty document`); `<path>: key '<k>': duplicate key (expected each key once per map)` if a map
  ///   repeats a key anywhere in the document.
  explicit YamlFile(const std::string& path);
  ~YamlFile();
  YamlFile(YamlFile&&) noexcept;
  YamlFile& operator=(YamlFile&&) noexcept;
  YamlFile(const YamlFile&) = delete;
  YamlFile& operator=(const YamlFile&) = delete;

  /// The path as given to the constructor (it prefixes every error message).
  const std::string& path() const;
  /// The top-level map.
  YamlSection root() const;
  /// Checks that every key present in the document was asked for by some getter.
  /// \throws ConfigError `<path>: key '<dotted.path>': unknown key (allowed: <keys asked for in that map,
  ///   in the order they were asked>)`, or `(allowed: none)` for a map nothing was read from.
  void checkNoUnknownKeys() const;

 private:
  std::shared_ptr<detail::YamlDocument> doc_;
};

/// Handle to one map of a YamlFile (the root, a nested section or an element of a sequence of maps).
/// Copies are cheap and share the document (a section keeps it alive). All getters take a key of this
/// map and throw ConfigError in the format of the file comment; `what` below is the expectation text
/// they print.
class YamlSection {
 public:
  /// Dotted path of this section ("" for the root, e.g. "impedance.kp" or "gaits[2].legs").
  const std::string& path() const;
  /// Path of `key` inside this section, e.g. "impedance.kp.HFE" ("impedance.kp" for an empty key).
  std::string keyPath(const std::string& key) const;
  /// True if the key is present (a null value counts as present). Records the key as known.
  bool has(const std::string& key) const;

  /// Finite number within `range`. what: "a number" + range.describe(), e.g. "a number > 0".
  double number(const std::string& key, ValueRange range = ValueRange::any()) const;
  /// As number(), but returns `fallback` when the key is absent (a present key must still be valid).
  double numberOr(const std::string& key, double fallback, ValueRange range = ValueRange::any()) const;
  /// Integer (no fraction, no exponent) within `range`. what: "an integer" + range.describe().
  std::int64_t integer(const std::string& key, ValueRange range = ValueRange::any()) const;
  /// As integer(), with a fallback when absent.
  std::int64_t integerOr(const std::string& key, std::int64_t fallback,
                         ValueRange range = ValueRange::any()) const;
  /// `true` or `false` (YAML 1.2 core schema; also True/TRUE/False/FALSE). what: "a boolean (true or false)".
  bool boolean(const std::string& key) const;
  /// As boolean(), with a fallback when absent.
  bool booleanOr(const std::string& key, bool fallback) const;
  /// Non-empty scalar, returned as written. what: "a string" (an empty one reads `got ''`).
  std::string string(const std::string& key) const;
  /// As string(), with a fallback when absent.
  std::string stringOr(const std::string& key, const std::string& fallback) const;
  /// One of `choices`. what: "one of 'a', 'b', 'c'".
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;

  /// Sequence of exactly N numbers, each within `range`. what: "a sequence of N numbers"; an element
  /// error names `key[i]`.
  template <std::size_t N>
  std::array<double, N> numbers(const std::string& key, ValueRange range = ValueRange::any()) const {
    std::array<double, N> out{};
    readFixed(key, out.data(), N, range);
    return out;
  }
  /// Sequence of exactly 3 numbers as a vector (dim 3).
  Eigen::Vector3d vector3(const std::string& key, ValueRange range = ValueRange::any()) const;
  /// Sequence of any length >= min_size, each number within `range`.
  /// what: "a sequence of at least <min_size> numbers" (or "a sequence of numbers" for min_size 0).
  std::vector<double> numberList(const std::string& key, ValueRange range = ValueRange::any(),
                                 std::size_t min_size = 0) const;

  /// Nested map. what: "a map".
  YamlSection section(const std::string& key) const;
  /// Sequence of maps, at least `min_size` long. Elements are sections with paths `key[i]`.
  /// what: "a sequence of maps" / "a sequence of at least <n> maps"; an element that is not a map:
  /// `key '<key>[i]': expected a map, got ...`.
  std::vector<YamlSection> sections(const std::string& key, std::size_t min_size = 0) const;
  /// The keys of this map in file order, all recorded as known (for maps keyed by name).
  std::vector<std::string> keys() const;
  /// Checks that every key of this map is in `allowed` (for maps keyed by a closed set of names, e.g. legs)
  /// and records them as known. \throws ConfigError unknown key (allowed: the list given).
  void requireKeysAmong(const std::vector<std::string>& allowed) const;

  /// Throws ConfigError `<file>: key '<keyPath(key)>': expected <expected>, got <got>`, for checks that
  /// involve several keys (e.g. weights that must sum to 1).
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const std::string& got) const;

  /// Formats a number for messages: shortest round-trip-ish form, e.g. 0.6, 1e-06, 1.1, -3.
  static std::string formatNumber(double x);

 private:
  friend class YamlFile;
  struct Impl;
  explicit YamlSection(std::shared_ptr<const Impl> impl);
  void readFixed(const std::string& key, double* out, std::size_t n, ValueRange range) const;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace perceptive
