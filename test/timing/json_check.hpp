// A strict little JSON parser (RFC 8259) for checking the timing report in tests: rejects NaN,
// Infinity, trailing commas, unescaped control characters, invalid escapes and duplicate keys, and
// keeps each number's text so the tests can check the exact formatting ("41.216").
#pragma once

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace orbit::test::json {

struct Value {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  std::string text;               // number: its literal text; string: the decoded UTF-8
  std::vector<Value> items;       // array elements; object member values
  std::vector<std::string> keys;  // object member keys, in document order (parallel to items)

  bool is_null() const { return kind == Kind::null; }
  bool is_number() const { return kind == Kind::number; }
  double number() const {
    if (kind != Kind::number) {
      throw std::runtime_error("not a number");
    }
    return std::strtod(text.c_str(), nullptr);
  }
  bool has(const std::string& key) const {
    for (const auto& k : keys) {
      if (k == key) {
        return true;
      }
    }
    return false;
  }
  const Value& operator[](const std::string& key) const {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) {
        return items[i];
      }
    }
    throw std::runtime_error("missing key: " + key);
  }
};

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  Value parse_document() {
    Value v = parse_value();
    skip_ws();
    if (i_ != s_.size()) {
      fail("trailing characters");
    }
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON error at offset " + std::to_string(i_) + ": " + what);
  }
  void skip_ws() {
    while (i_ < s_.size() &&
           (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) {
      ++i_;
    }
  }
  char peek() {
    skip_ws();
    if (i_ >= s_.size()) {
      fail("unexpected end");
    }
    return s_[i_];
  }
  void expect(char c) {
    if (peek() != c) {
      fail(std::string("expected '") + c + "'");
    }
    ++i_;
  }
  bool literal(std::string_view word) {
    if (s_.substr(i_, word.size()) == word) {
      i_ += word.size();
      return true;
    }
    return false;
  }

  Value parse_value() {
    if (++depth_ > 64) {
      fail("too deep");
    }
    Value v;
    const char c = peek();
    if (c == '{') {
      parse_object(v);
    } else if (c == '[') {
      parse_array(v);
    } else if (c == '"') {
      v.kind = Value::Kind::string;
      v.text = parse_string();
    } else if (literal("null")) {
      v.kind = Value::Kind::null;
    } else if (literal("true")) {
      v.kind = Value::Kind::boolean;
      v.boolean = true;
    } else if (literal("false")) {
      v.kind = Value::Kind::boolean;
    } else {
      v.kind = Value::Kind::number;
      v.text = parse_number();
    }
    --depth_;
    return v;
  }

  void parse_object(Value& v) {
    v.kind = Value::Kind::object;
    expect('{');
    if (peek() == '}') {
      ++i_;
      return;
    }
    for (;;) {
      if (peek() != '"') {
        fail("expected a key");
      }
      std::string key = parse_string();
      if (v.has(key)) {
        fail("duplicate key " + key);
      }
      expect(':');
      v.keys.push_back(std::move(key));
      v.items.push_back(parse_value());
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect('}');
      return;
    }
  }

  void parse_array(Value& v) {
    v.kind = Value::Kind::array;
    expect('[');
    if (peek() == ']') {
      ++i_;
      return;
    }
    for (;;) {
      v.items.push_back(parse_value());
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect(']');
      return;
    }
  }

  static bool digit(char c) { return c >= '0' && c <= '9'; }

  std::string parse_number() {
    const std::size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') {
      ++i_;
    }
    if (i_ < s_.size() && s_[i_] == '0') {
      ++i_;
    } else if (i_ < s_.size() && digit(s_[i_])) {
      while (i_ < s_.size() && digit(s_[i_])) {
        ++i_;
      }
    } else {
      fail("invalid value");  // NaN, Infinity, garbage
    }
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (i_ >= s_.size() || !digit(s_[i_])) {
        fail("digit expected after '.'");
      }
      while (i_ < s_.size() && digit(s_[i_])) {
        ++i_;
      }
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) {
        ++i_;
      }
      if (i_ >= s_.size() || !digit(s_[i_])) {
        fail("digit expected in exponent");
      }
      while (i_ < s_.size() && digit(s_[i_])) {
        ++i_;
      }
    }
    return std::string(s_.substr(start, i_ - start));
  }

  unsigned hex4() {
    if (i_ + 4 > s_.size()) {
      fail("short \\u escape");
    }
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      v <<= 4;
      if (digit(c)) {
        v |= static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<unsigned>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= static_cast<unsigned>(c - 'A' + 10);
      } else {
        fail("bad hex digit");
      }
    }
    return v;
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

  std::string parse_string() {
    expect('"');
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) {
        fail("unterminated string");
      }
      const char c = s_[i_++];
      if (c == '"') {
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        fail("unescaped control character");
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) {
        fail("unterminated escape");
      }
      const char e = s_[i_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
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
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (!literal("\\u")) {
              fail("lone high surrogate");
            }
            const unsigned lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) {
              fail("bad low surrogate");
            }
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("lone low surrogate");
          }
          append_utf8(out, cp);
          break;
        }
        default:
          fail("invalid escape");
      }
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

inline Value parse(std::string_view s) {
  return Parser(s).parse_document();
}

}  // namespace orbit::test::json
