// Strict YAML reader on top of yaml-cpp (private dependency). See include/perceptive/config/yaml_reader.hpp
// for the error format; every message is built by raise() below so the format lives in one place.
#include "perceptive/config/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "perceptive/common/errors.hpp"

namespace perceptive {

namespace detail {
struct YamlDocument {
  std::string path;
  YAML::Node root;
  // Section path -> keys asked for by a getter, in the order asked (present or not).
  std::map<std::string, std::vector<std::string>> known;

  void markKnown(const std::string& section, const std::string& key) {
    auto& keys = known[section];
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
};
}  // namespace detail

struct YamlSection::Impl {
  std::shared_ptr<detail::YamlDocument> doc;
  YAML::Node node;  // a map
  std::string path;
};

namespace {

using detail::YamlDocument;

std::string joinKey(const std::string& section, const std::string& key) {
  if (key.empty()) return section;
  return section.empty() ? key : section + "." + key;
}

[[noreturn]] void raise(const YamlDocument& doc, const std::string& key_path, const std::string& rest) {
  throw ConfigError(doc.path + ": key '" + key_path + "': " + rest);
}

[[noreturn]] void raiseExpected(const YamlDocument& doc, const std::string& key_path,
                                const std::string& expected, const std::string& got) {
  raise(doc, key_path, "expected " + expected + ", got " + got);
}

[[noreturn]] void raiseMissing(const YamlDocument& doc, const std::string& key_path,
                               const std::string& expected) {
  raise(doc, key_path, "missing (expected " + expected + ")");
}

// A plain (unquoted) scalar; quoted scalars carry the non-specific tag "!" and are strings by YAML rules.
bool isPlainScalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

bool parseDouble(const YAML::Node& n, double& x) {
  if (!isPlainScalar(n)) return false;
  return YAML::convert<double>::decode(n, x);
}

bool parseInteger(const YAML::Node& n, std::int64_t& x) {
  if (!isPlainScalar(n)) return false;
  const std::string& s = n.Scalar();
  if (s.empty()) return false;
  const std::size_t start = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (start == s.size()) return false;
  for (std::size_t i = start; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  errno = 0;
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE) return false;
  x = static_cast<std::int64_t>(v);
  return true;
}

// What was found, for "got ...": numbers verbatim, other scalars quoted, containers named.
std::string describeNode(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar: {
      double x = 0.0;
      return parseDouble(n, x) ? n.Scalar() : "'" + n.Scalar() + "'";
    }
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(n.size());
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string withRange(const std::string& noun, const ValueRange& range) {
  const std::string cond = range.describe();
  return cond.empty() ? noun : noun + " " + cond;
}

std::string joinList(const std::vector<std::string>& items) {
  if (items.empty()) return "none";
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Scalar text of a map key (complex keys are not used in our files and read as their description).
std::string keyText(const YAML::Node& key) { return key.IsScalar() ? key.Scalar() : describeNode(key); }

void checkDuplicates(const YamlDocument& doc, const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    std::vector<std::string> seen;
    for (const auto& kv : node) {
      const std::string k = keyText(kv.first);
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
        raise(doc, joinKey(path, k), "duplicate key (expected each key once per map)");
      }
      seen.push_back(k);
      checkDuplicates(doc, kv.second, joinKey(path, k));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      checkDuplicates(doc, node[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

void checkKnown(const YamlDocument& doc, const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    const auto it = doc.known.find(path);
    const std::vector<std::string> known = it == doc.known.end() ? std::vector<std::string>{} : it->second;
    for (const auto& kv : node) {
      const std::string k = keyText(kv.first);
      if (std::find(known.begin(), known.end(), k) == known.end()) {
        raise(doc, joinKey(path, k), "unknown key (allowed: " + joinList(known) + ")");
      }
      checkKnown(doc, kv.second, joinKey(path, k));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      checkKnown(doc, node[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------- ValueRange

bool ValueRange::contains(double x) const {
  if (std::isnan(x)) return false;
  const bool above = lo_closed ? x >= lo : x > lo;
  const bool below = hi_closed ? x <= hi : x < hi;
  return above && below;
}

std::string ValueRange::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_closed ? "[" : "(") + YamlSection::formatNumber(lo) + ", " +
           YamlSection::formatNumber(hi) + (hi_closed ? "]" : ")");
  }
  if (has_lo) return (lo_closed ? ">= " : "> ") + YamlSection::formatNumber(lo);
  if (has_hi) return (hi_closed ? "<= " : "< ") + YamlSection::formatNumber(hi);
  return "";
}

// ------------------------------------------------------------------------------------------------ YamlFile

YamlFile::YamlFile(const std::string& path) : doc_(std::make_shared<detail::YamlDocument>()) {
  doc_->path = path;
  std::error_code ec;
  std::ifstream in;
  if (std::filesystem::is_regular_file(path, ec)) in.open(path);
  if (!in.is_open()) throw ConfigError(path + ": cannot open file (expected a readable YAML file)");
  std::stringstream text;
  text << in.rdbuf();

  try {
    doc_->root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!doc_->root.IsMap()) {
    const std::string found = doc_->root.IsNull() || !doc_->root.IsDefined() ? "an empty document"
                                                                             : describeNode(doc_->root);
    throw ConfigError(path + ": top level: expected a map, got " + found);
  }
  checkDuplicates(*doc_, doc_->root, "");
}

YamlFile::~YamlFile() = default;
YamlFile::YamlFile(YamlFile&&) noexcept = default;
YamlFile& YamlFile::operator=(YamlFile&&) noexcept = default;

const std::string& YamlFile::path() const { return doc_->path; }

YamlSection YamlFile::root() const {
  return YamlSection(std::make_shared<const YamlSection::Impl>(YamlSection::Impl{doc_, doc_->root, ""}));
}

void YamlFile::checkNoUnknownKeys() const { checkKnown(*doc_, doc_->root, ""); }

// --------------------------------------------------------------------------------------------- YamlSection

YamlSection::YamlSection(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const std::string& YamlSection::path() const { return impl_->path; }

std::string YamlSection::keyPath(const std::string& key) const { return joinKey(impl_->path, key); }

bool YamlSection::has(const std::string& key) const {
  impl_->doc->markKnown(impl_->path, key);
  return static_cast<bool>(impl_->node[key]);
}

namespace {

// Looks `key` up in `map` (the section at path `section`), recording it as known. Returns an undefined node when absent.
YAML::Node lookup(const YAML::Node& map, YamlDocument& doc, const std::string& section,
                  const std::string& key) {
  doc.markKnown(section, key);
  const YAML::Node& const_map = map;  // const access never inserts
  return const_map[key];
}

double toNumber(const YamlDocument& doc, const YAML::Node& n, const std::string& key_path,
                const ValueRange& range) {
  double x = 0.0;
  if (!parseDouble(n, x)) raiseExpected(doc, key_path, withRange("a number", range), describeNode(n));
  if (!std::isfinite(x)) raiseExpected(doc, key_path, withRange("a finite number", range), describeNode(n));
  if (!range.contains(x)) raiseExpected(doc, key_path, withRange("a number", range), n.Scalar());
  return x;
}

std::int64_t toInteger(const YamlDocument& doc, const YAML::Node& n, const std::string& key_path,
                       const ValueRange& range) {
  std::int64_t x = 0;
  if (!parseInteger(n, x) || !range.contains(static_cast<double>(x))) {
    raiseExpected(doc, key_path, withRange("an integer", range), describeNode(n));
  }
  return x;
}

bool toBoolean(const YamlDocument& doc, const YAML::Node& n, const std::string& key_path) {
  if (isPlainScalar(n)) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  raiseExpected(doc, key_path, "a boolean (true or false)", describeNode(n));
}

std::string toString(const YamlDocument& doc, const YAML::Node& n, const std::string& key_path) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    raiseExpected(doc, key_path, "a string", n.IsScalar() ? "''" : describeNode(n));
  }
  return n.Scalar();
}

}  // namespace

double YamlSection::number(const std::string& key, ValueRange range) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), withRange("a number", range));
  return toNumber(*impl_->doc, n, keyPath(key), range);
}

double YamlSection::numberOr(const std::string& key, double fallback, ValueRange range) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  return n ? toNumber(*impl_->doc, n, keyPath(key), range) : fallback;
}

std::int64_t YamlSection::integer(const std::string& key, ValueRange range) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), withRange("an integer", range));
  return toInteger(*impl_->doc, n, keyPath(key), range);
}

std::int64_t YamlSection::integerOr(const std::string& key, std::int64_t fallback, ValueRange range) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  return n ? toInteger(*impl_->doc, n, keyPath(key), range) : fallback;
}

bool YamlSection::boolean(const std::string& key) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), "a boolean (true or false)");
  return toBoolean(*impl_->doc, n, keyPath(key));
}

bool YamlSection::booleanOr(const std::string& key, bool fallback) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  return n ? toBoolean(*impl_->doc, n, keyPath(key)) : fallback;
}

std::string YamlSection::string(const std::string& key) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), "a string");
  return toString(*impl_->doc, n, keyPath(key));
}

std::string YamlSection::stringOr(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  return n ? toString(*impl_->doc, n, keyPath(key)) : fallback;
}

std::string YamlSection::choice(const std::string& key, const std::vector<std::string>& choices) const {
  std::string expected = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) expected += (i ? ", '" : "'") + choices[i] + "'";
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), expected);
  if (n.IsScalar() && std::find(choices.begin(), choices.end(), n.Scalar()) != choices.end()) {
    return n.Scalar();
  }
  raiseExpected(*impl_->doc, keyPath(key), expected, describeNode(n));
}

void YamlSection::readFixed(const std::string& key, double* out, std::size_t n_expected,
                            ValueRange range) const {
  const std::string expected = "a sequence of " + std::to_string(n_expected) + " numbers";
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), expected);
  if (!n.IsSequence() || n.size() != n_expected) {
    raiseExpected(*impl_->doc, keyPath(key), expected, describeNode(n));
  }
  for (std::size_t i = 0; i < n_expected; ++i) {
    out[i] = toNumber(*impl_->doc, n[i], keyPath(key) + "[" + std::to_string(i) + "]", range);
  }
}

Eigen::Vector3d YamlSection::vector3(const std::string& key, ValueRange range) const {
  const std::array<double, 3> a = numbers<3>(key, range);
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

std::vector<double> YamlSection::numberList(const std::string& key, ValueRange range,
                                            std::size_t min_size) const {
  const std::string expected = min_size == 0
                                   ? "a sequence of numbers"
                                   : "a sequence of at least " + std::to_string(min_size) + " numbers";
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), expected);
  if (!n.IsSequence() || n.size() < min_size) {
    raiseExpected(*impl_->doc, keyPath(key), expected, describeNode(n));
  }
  std::vector<double> out(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    out[i] = toNumber(*impl_->doc, n[i], keyPath(key) + "[" + std::to_string(i) + "]", range);
  }
  return out;
}

YamlSection YamlSection::section(const std::string& key) const {
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), "a map");
  if (!n.IsMap()) raiseExpected(*impl_->doc, keyPath(key), "a map", describeNode(n));
  return YamlSection(std::make_shared<const Impl>(Impl{impl_->doc, n, keyPath(key)}));
}

std::vector<YamlSection> YamlSection::sections(const std::string& key, std::size_t min_size) const {
  const std::string expected =
      min_size == 0 ? "a sequence of maps" : "a sequence of at least " + std::to_string(min_size) + " maps";
  const YAML::Node n = lookup(impl_->node, *impl_->doc, impl_->path, key);
  if (!n) raiseMissing(*impl_->doc, keyPath(key), expected);
  if (!n.IsSequence() || n.size() < min_size) {
    raiseExpected(*impl_->doc, keyPath(key), expected, describeNode(n));
  }
  std::vector<YamlSection> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string element_path = keyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) raiseExpected(*impl_->doc, element_path, "a map", describeNode(n[i]));
    out.push_back(YamlSection(std::make_shared<const Impl>(Impl{impl_->doc, n[i], element_path})));
  }
  return out;
}

std::vector<std::string> YamlSection::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : impl_->node) {
    out.push_back(keyText(kv.first));
    impl_->doc->markKnown(impl_->path, out.back());
  }
  return out;
}

void YamlSection::requireKeysAmong(const std::vector<std::string>& allowed) const {
  for (const auto& kv : impl_->node) {
    const std::string k = keyText(kv.first);
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      raise(*impl_->doc, keyPath(k), "unknown key (allowed: " + joinList(allowed) + ")");
    }
  }
  for (const auto& k : allowed) impl_->doc->markKnown(impl_->path, k);
}

void YamlSection::fail(const std::string& key, const std::string& expected, const std::string& got) const {
  raiseExpected(*impl_->doc, keyPath(key), expected, got);
}

std::string YamlSection::formatNumber(double x) {
  std::ostringstream s;
  s.precision(15);
  s << x;
  return s.str();
}

}  // namespace perceptive
