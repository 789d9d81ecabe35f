#pragma once
// A small JSON value for run summaries (summary.json) and for reading them back in tests.
//
//   io::Json j = io::Json::object();
//   j["re"] = 100.0;  j["name"] = "cavity";  j["sizes"] = io::Json::array({64, 128});
//   io::write_json(dir / "summary.json", j);
//   io::Json back = io::read_json(dir / "summary.json");  double re = back["re"].as_double();
//
// Objects keep insertion order (a summary reads in the order it was written). Integers are kept
// exactly (int64) apart from floating-point numbers. JSON has no NaN or infinity: a non-finite
// number is written as `null`, which is how lbdem marks an undefined quantity
// (docs/design.md §7), so reading the file back gives null there. Not a general-purpose library:
// no comments, no streaming, objects are looked up linearly (fine for summaries of tens of keys).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

class Json {
 public:
  enum class Type { null, boolean, integer, number, string, array, object };

  Json() = default;
  Json(std::nullptr_t) {}  // NOLINT(google-explicit-constructor): JSON literals read naturally
  Json(bool b) : type_(Type::boolean), bool_(b) {}  // NOLINT(google-explicit-constructor)
  template <class T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) Json(T i)
      : type_(Type::integer), int_(static_cast<std::int64_t>(i)) {  // NOLINT
    if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t)) {
      require(i <= static_cast<T>(INT64_MAX), "JSON integer ", i, " exceeds the int64 range");
    }
  }
  template <class T>
  requires std::is_floating_point_v<T> Json(T x)
      : type_(Type::number), num_(static_cast<double>(x)) {}        // NOLINT
  Json(const char* s) : type_(Type::string), str_(s) {}             // NOLINT
  Json(std::string s) : type_(Type::string), str_(std::move(s)) {}  // NOLINT
  Json(std::string_view s) : type_(Type::string), str_(s) {}        // NOLINT
  /// A path is stored as its generic (forward-slash) string.
  Json(const std::filesystem::path& p)  // NOLINT(google-explicit-constructor)
      : type_(Type::string), str_(p.generic_string()) {}

  /// An array from a std::vector of anything a Json can be made of (numbers, strings, Json).
  template <class T>
  requires(!std::is_same_v<T, char> && std::is_constructible_v<Json, const T&>)
      Json(const std::vector<T>& items)
      : type_(Type::array) {  // NOLINT(google-explicit-constructor)
    items_.reserve(items.size());
    for (const T& x : items) items_.emplace_back(x);
  }

  [[nodiscard]] static Json object() {
    Json j;
    j.type_ = Type::object;
    return j;
  }
  [[nodiscard]] static Json array(std::initializer_list<Json> items = {}) {
    Json j;
    j.type_ = Type::array;
    j.items_.assign(items.begin(), items.end());
    return j;
  }
  /// Parses JSON text; throws InputError naming the line and column of the first problem.
  [[nodiscard]] static Json parse(std::string_view text);

  [[nodiscard]] Type type() const noexcept { return type_; }
  [[nodiscard]] bool is_null() const noexcept { return type_ == Type::null; }
  [[nodiscard]] bool is_bool() const noexcept { return type_ == Type::boolean; }
  [[nodiscard]] bool is_number() const noexcept {
    return type_ == Type::number || type_ == Type::integer;
  }
  [[nodiscard]] bool is_integer() const noexcept { return type_ == Type::integer; }
  [[nodiscard]] bool is_string() const noexcept { return type_ == Type::string; }
  [[nodiscard]] bool is_array() const noexcept { return type_ == Type::array; }
  [[nodiscard]] bool is_object() const noexcept { return type_ == Type::object; }

  [[nodiscard]] bool as_bool() const {
    expect(Type::boolean);
    return bool_;
  }
  [[nodiscard]] double as_double() const {
    if (type_ == Type::integer) return static_cast<double>(int_);
    expect(Type::number);
    return num_;
  }
  [[nodiscard]] std::int64_t as_int() const {
    expect(Type::integer);
    return int_;
  }
  [[nodiscard]] const std::string& as_string() const {
    expect(Type::string);
    return str_;
  }

  /// Elements of an array or members of an object.
  [[nodiscard]] std::size_t size() const {
    if (type_ == Type::array || type_ == Type::object) return items_.size();
    throw InputError("lbdem: JSON size() needs an array or object, this is " + type_name(type_));
  }

  // --- objects ---
  /// Member access; a null value becomes an empty object first (so j["a"]["b"] = 1 works), a
  /// missing key is appended as null.
  Json& operator[](std::string_view key) {
    if (type_ == Type::null) type_ = Type::object;
    expect(Type::object);
    if (Json* found = find(key)) return *found;
    keys_.emplace_back(key);
    items_.emplace_back();
    return items_.back();
  }
  /// Read-only member access; throws InputError if the key is missing.
  [[nodiscard]] const Json& operator[](std::string_view key) const { return at(key); }
  [[nodiscard]] const Json& at(std::string_view key) const {
    expect(Type::object);
    if (const Json* found = const_cast<Json*>(this)->find(key)) return *found;
    throw InputError("lbdem: JSON object has no member '" + std::string(key) + "'");
  }
  [[nodiscard]] bool contains(std::string_view key) const {
    return type_ == Type::object && const_cast<Json*>(this)->find(key) != nullptr;
  }
  /// Keys of an object in insertion order.
  [[nodiscard]] const std::vector<std::string>& keys() const {
    expect(Type::object);
    return keys_;
  }

  // --- arrays ---
  void push_back(Json value) {
    if (type_ == Type::null) type_ = Type::array;
    expect(Type::array);
    items_.push_back(std::move(value));
  }
  [[nodiscard]] Json& operator[](std::size_t i) {
    return const_cast<Json&>(std::as_const(*this)[i]);
  }
  [[nodiscard]] const Json& operator[](std::size_t i) const {
    expect(Type::array);
    require(i < items_.size(), "JSON array index ", i, " out of range (size ", items_.size(), ")");
    return items_[i];
  }
  // Literal indices (j[0]) would be ambiguous between size_t and string_view without these.
  [[nodiscard]] Json& operator[](int i) { return (*this)[checked_index(i)]; }
  [[nodiscard]] const Json& operator[](int i) const { return (*this)[checked_index(i)]; }
  [[nodiscard]] Json& operator[](const char* key) { return (*this)[std::string_view(key)]; }
  [[nodiscard]] const Json& operator[](const char* key) const { return at(key); }

  /// Serializes; indent < 0 gives one line, otherwise pretty-printed with that many spaces.
  [[nodiscard]] std::string dump(int indent = 2) const {
    std::string out;
    dump_to(out, indent, 0);
    return out;
  }

  friend bool operator==(const Json& a, const Json& b) {
    if (a.is_number() && b.is_number()) {
      if (a.type_ == Type::integer && b.type_ == Type::integer) return a.int_ == b.int_;
      return a.as_double() == b.as_double();
    }
    if (a.type_ != b.type_) return false;
    switch (a.type_) {
      case Type::null:
        return true;
      case Type::boolean:
        return a.bool_ == b.bool_;
      case Type::string:
        return a.str_ == b.str_;
      case Type::array:
        return a.items_ == b.items_;
      case Type::object:
        return a.keys_ == b.keys_ && a.items_ == b.items_;
      default:
        return false;
    }
  }

  [[nodiscard]] static std::string type_name(Type t) {
    switch (t) {
      case Type::null:
        return "null";
      case Type::boolean:
        return "a boolean";
      case Type::integer:
        return "an integer";
      case Type::number:
        return "a number";
      case Type::string:
        return "a string";
      case Type::array:
        return "an array";
      case Type::object:
        return "an object";
    }
    return "?";
  }

 private:
  class Parser;

  void expect(Type t) const {
    if (type_ != t) {
      throw InputError("lbdem: JSON value is " + type_name(type_) + ", expected " + type_name(t));
    }
  }
  static std::size_t checked_index(int i) {
    require(i >= 0, "JSON array index ", i, " is negative");
    return static_cast<std::size_t>(i);
  }
  Json* find(std::string_view key) {
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      if (keys_[k] == key) return &items_[k];
    }
    return nullptr;
  }

  static void write_string(std::string& out, std::string_view s) {
    out += '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\t':
          out += "\\t";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        default:
          if (c < 0x20) {
            constexpr char hex[] = "0123456789abcdef";
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 15];
          } else {
            out += ch;  // UTF-8 passes through unchanged
          }
      }
    }
    out += '"';
  }

  static void newline(std::string& out, int indent, int depth) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(depth), ' ');
  }

  void dump_to(std::string& out, int indent, int depth) const {
    switch (type_) {
      case Type::null:
        out += "null";
        return;
      case Type::boolean:
        out += bool_ ? "true" : "false";
        return;
      case Type::integer:
        out += std::to_string(int_);
        return;
      case Type::number: {
        if (!std::isfinite(num_)) {
          out += "null";  // JSON has no NaN/inf: undefined quantities are null (see header)
          return;
        }
        char buf[32];
        // Shortest text that reads back to the same double (exact round trip).
        const auto res = std::to_chars(buf, buf + sizeof buf, num_);
        std::string_view text(buf, static_cast<std::size_t>(res.ptr - buf));
        out += text;
        // Keep floating-point values recognisable as such (1.0 rather than 1).
        if (text.find_first_of(".eE") == std::string_view::npos) out += ".0";
        return;
      }
      case Type::string:
        write_string(out, str_);
        return;
      case Type::array:
      case Type::object: {
        const bool obj = type_ == Type::object;
        out += obj ? '{' : '[';
        if (items_.empty()) {
          out += obj ? '}' : ']';
          return;
        }
        for (std::size_t k = 0; k < items_.size(); ++k) {
          if (k) out += ',';
          newline(out, indent, depth + 1);
          if (obj) {
            write_string(out, keys_[k]);
            out += indent < 0 ? ":" : ": ";
          }
          items_[k].dump_to(out, indent, depth + 1);
        }
        newline(out, indent, depth);
        out += obj ? '}' : ']';
        return;
      }
    }
  }

  Type type_ = Type::null;
  bool bool_ = false;
  std::int64_t int_ = 0;
  double num_ = 0.0;
  std::string str_;
  std::vector<std::string> keys_;  // object keys, parallel to items_
  std::vector<Json> items_;        // array elements or object values
};

/// Recursive-descent parser for Json::parse (RFC 8259; depth limited to 256).
class Json::Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  Json parse_document() {
    Json v = value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < pos_ && k < s_.size(); ++k) {
      if (s_[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw InputError(
        message("lbdem: JSON parse error at line ", line, ", column ", col, ": ", what));
  }
  void skip_ws() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t' || s_[pos_] == '\r')) {
      ++pos_;
    }
  }
  bool consume(std::string_view word) {
    if (s_.substr(pos_, word.size()) == word) {
      pos_ += word.size();
      return true;
    }
    return false;
  }

  Json value(int depth) {
    if (depth > 256) fail("nesting deeper than 256 levels");
    skip_ws();
    if (pos_ >= s_.size()) fail("unexpected end of input, expected a value");
    const char c = s_[pos_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Json(string());
    if (consume("true")) return Json(true);
    if (consume("false")) return Json(false);
    if (consume("null")) return Json(nullptr);
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    fail(std::string("unexpected character '") + c + "'");
  }

  Json object(int depth) {
    ++pos_;  // '{'
    Json obj = Json::object();
    skip_ws();
    if (consume("}")) return obj;
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '"') fail("expected a string key");
      const std::size_t key_pos = pos_;
      std::string key = string();
      skip_ws();
      if (!consume(":")) fail("expected ':' after the key");
      if (obj.contains(key)) {
        pos_ = key_pos;  // point at the repeated key
        fail("duplicate key '" + key + "'");
      }
      obj[key] = value(depth + 1);
      skip_ws();
      if (consume("}")) return obj;
      if (!consume(",")) fail("expected ',' or '}' in an object");
    }
  }

  Json array(int depth) {
    ++pos_;  // '['
    Json arr = Json::array();
    skip_ws();
    if (consume("]")) return arr;
    for (;;) {
      arr.push_back(value(depth + 1));
      skip_ws();
      if (consume("]")) return arr;
      if (!consume(",")) fail("expected ',' or ']' in an array");
    }
  }

  Json number() {
    const std::size_t start = pos_;
    bool integral = true;
    if (s_[pos_] == '-') ++pos_;
    auto digits = [&] {
      const std::size_t d0 = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ - d0;
    };
    const std::size_t int_start = pos_;
    if (digits() == 0) fail("expected digits in a number");
    if (s_[int_start] == '0' && pos_ - int_start > 1) fail("leading zeros are not allowed");
    if (pos_ < s_.size() && s_[pos_] == '.') {
      integral = false;
      ++pos_;
      if (digits() == 0) fail("expected digits after '.'");
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      integral = false;
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (digits() == 0) fail("expected digits in the exponent");
    }
    const char* b = s_.data() + start;
    const char* e = s_.data() + pos_;
    if (integral) {
      std::int64_t i = 0;
      const auto res = std::from_chars(b, e, i);
      if (res.ec == std::errc() && res.ptr == e) return Json(i);
      // Too large for int64: fall through to double.
    }
    double x = 0.0;
    const auto res = std::from_chars(b, e, x);
    if (res.ec != std::errc() || res.ptr != e) fail("number out of range");
    return Json(x);
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::uint32_t hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') {
        v |= static_cast<std::uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<std::uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= static_cast<std::uint32_t>(c - 'A' + 10);
      } else {
        fail("bad hex digit in a \\u escape");
      }
    }
    return v;
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("raw control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) fail("unterminated escape");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {  // surrogate pair
            if (!consume("\\u")) fail("high surrogate without its low half");
            const std::uint32_t lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("invalid low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("lone low surrogate");
          }
          append_utf8(out, cp);
          break;
        }
        default:
          fail(std::string("unknown escape '\\") + e + "'");
      }
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

inline Json Json::parse(std::string_view text) { return Parser(text).parse_document(); }

/// Writes `j` (pretty-printed, trailing newline) to `path`, creating parent directories.
inline void write_json(const std::filesystem::path& path, const Json& j, int indent = 2) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  require(static_cast<bool>(os), "cannot open '", path.string(), "' for writing");
  os << j.dump(indent) << '\n';
  os.close();
  require(static_cast<bool>(os), "failed writing '", path.string(), "'");
}

/// Reads and parses a JSON file; InputError if it is missing or malformed.
inline Json read_json(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  require(static_cast<bool>(is), "cannot open '", path.string(), "' for reading");
  std::string text((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  try {
    return Json::parse(text);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (in '" + path.string() + "')");
  }
}

}  // namespace lbdem::io
