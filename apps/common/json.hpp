#pragma once
/// \file
/// A small JSON value with a writer and a strict reader (RFC 8259), enough for the apps' stats, summaries
/// and trial reports. Objects keep their members in insertion order so reports read in a fixed layout.
/// Not for real-time code: every operation may allocate.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace perceptive::app {

/// Thrown by Json::parse (what() gives the byte offset and what was expected) and by the typed accessors
/// on a type mismatch or a missing key.
class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A JSON value: null, boolean, number (double), string, array or object.
class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Members = std::vector<std::pair<std::string, Json>>;

  Json() = default;  ///< null
  Json(std::nullptr_t) {}  // NOLINT: implicit by design, like the other scalars
  Json(bool b) : type_(Type::kBool), bool_(b) {}                                  // NOLINT
  Json(double x) : type_(Type::kNumber), number_(x) {}                            // NOLINT
  Json(int x) : type_(Type::kNumber), number_(x) {}                               // NOLINT
  Json(std::int64_t x) : type_(Type::kNumber), number_(static_cast<double>(x)) {}  // NOLINT
  Json(std::uint64_t x) : type_(Type::kNumber), number_(static_cast<double>(x)) {}  // NOLINT
  Json(const char* s) : type_(Type::kString), string_(s) {}                       // NOLINT
  Json(std::string s) : type_(Type::kString), string_(std::move(s)) {}            // NOLINT

  static Json array() { Json j; j.type_ = Type::kArray; return j; }
  static Json object() { Json j; j.type_ = Type::kObject; return j; }
  /// Array of numbers.
  static Json numbers(const std::vector<double>& xs);

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::kNull; }
  bool isBool() const { return type_ == Type::kBool; }
  bool isNumber() const { return type_ == Type::kNumber; }
  bool isString() const { return type_ == Type::kString; }
  bool isArray() const { return type_ == Type::kArray; }
  bool isObject() const { return type_ == Type::kObject; }

  /// Typed accessors. \throws JsonError if the value has another type.
  bool asBool() const;
  double asNumber() const;
  const std::string& asString() const;
  const std::vector<Json>& items() const;  ///< array elements
  const Members& members() const;          ///< object members in insertion order

  /// Appends to an array (a null value becomes an empty array first). \throws JsonError otherwise.
  void push(Json value);
  /// Object member `key`, inserted as null if absent (a null value becomes an empty object first).
  /// \throws JsonError if the value is neither null nor an object.
  Json& operator[](const std::string& key);
  /// Member `key` of an object, or nullptr if absent or if this is not an object.
  const Json* find(const std::string& key) const;
  /// Member `key`. \throws JsonError naming the key if absent or if this is not an object.
  const Json& at(const std::string& key) const;

  /// Serialises. indent < 0: one line; otherwise pretty-printed with `indent` spaces per level.
  /// Numbers use the shortest form that reads back to the same double; non-finite numbers become null.
  std::string dump(int indent = 2) const;

  /// Parses one JSON text (surrounding whitespace allowed). \throws JsonError with the byte offset.
  static Json parse(const std::string& text);

 private:
  void dumpTo(std::string& out, int indent, int level) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  Members members_;
};

/// Reads the whole file at `path` and parses it. \throws JsonError naming the file.
Json readJsonFile(const std::string& path);

/// Writes `value.dump(2)` plus a newline to `path`. \throws JsonError naming the file if it cannot.
void writeJsonFile(const std::string& path, const Json& value);

}  // namespace perceptive::app
