#include "runtime/json_read.h"

#include <cstdint>

namespace r3dm {

namespace {

constexpr int kMaxDepth = 64;

struct Parser {
  std::string_view s;
  size_t i = 0;
  std::string error;

  bool fail(const std::string& what) {
    if (error.empty()) error = "offset " + std::to_string(i) + ": " + what;
    return false;
  }
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  bool lit(std::string_view w) {
    if (s.substr(i, w.size()) != w) return fail("unexpected text");
    i += w.size();
    return true;
  }
  static void utf8(uint32_t c, std::string& out) {
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xC0 | (c >> 6)), out += char(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += char(0xE0 | (c >> 12)), out += char(0x80 | ((c >> 6) & 0x3F)),
          out += char(0x80 | (c & 0x3F));
    } else {
      out += char(0xF0 | (c >> 18)), out += char(0x80 | ((c >> 12) & 0x3F)),
          out += char(0x80 | ((c >> 6) & 0x3F)), out += char(0x80 | (c & 0x3F));
    }
  }
  bool hex4(uint32_t& c) {
    if (i + 4 > s.size()) return fail("short \\u escape");
    c = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = s[i++];
      c = c * 16 + uint32_t(h >= '0' && h <= '9'   ? h - '0'
                            : h >= 'a' && h <= 'f' ? h - 'a' + 10
                            : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                   : 99);
      if (c > 0xFFFF) return fail("bad \\u escape");
    }
    return true;
  }
  bool string(std::string& out) {
    if (i >= s.size() || s[i] != '"') return fail("expected a string");
    ++i;
    while (i < s.size() && s[i] != '"') {
      size_t run = i;  // a run of plain characters, appended at once
      while (run < s.size() && s[run] != '"' && s[run] != '\\' &&
             static_cast<unsigned char>(s[run]) >= 0x20)
        ++run;
      out.append(s.data() + i, run - i);
      i = run;
      if (i >= s.size() || s[i] == '"') break;
      const char c = s[i++];
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i >= s.size()) break;
      const char e = s[i++];
      const char* simple = "\"\\/bfnrt";
      const char* mapped = "\"\\/\b\f\n\r\t";
      if (const char* p = std::char_traits<char>::find(simple, 8, e)) {
        out += mapped[p - simple];
      } else if (e == 'u') {
        uint32_t c1 = 0;
        if (!hex4(c1)) return false;
        if (c1 >= 0xD800 && c1 < 0xDC00 && s.substr(i, 2) == "\\u") {
          i += 2;
          uint32_t c2 = 0;
          if (!hex4(c2) || c2 < 0xDC00 || c2 > 0xDFFF) return fail("bad surrogate pair");
          c1 = 0x10000 + ((c1 - 0xD800) << 10) + (c2 - 0xDC00);
        }
        utf8(c1, out);
      } else {
        return fail("bad escape");
      }
    }
    if (i >= s.size()) return fail("unterminated string");
    ++i;
    return true;
  }
  bool number(JsonValue& v) {
    const size_t start = i;
    if (i < s.size() && s[i] == '-') ++i;
    size_t digits = 0;
    while (i < s.size() && ((s[i] >= '0' && s[i] <= '9') || s[i] == '.' || s[i] == 'e' ||
                            s[i] == 'E' || s[i] == '+' || s[i] == '-'))
      ++i, ++digits;
    if (!digits) return fail("expected a value");
    v.type = JsonValue::Type::kNumber;
    v.text = std::string(s.substr(start, i - start));
    return true;
  }
  bool value(JsonValue& v, int depth) {
    if (depth > kMaxDepth) return fail("nested too deeply");
    ws();
    if (i >= s.size()) return fail("unexpected end");
    const char c = s[i];
    if (c == '{') return object(v, depth);
    if (c == '[') return array(v, depth);
    if (c == '"') return v.type = JsonValue::Type::kString, string(v.text);
    if (c == 't') return v.type = JsonValue::Type::kBool, v.boolean = true, lit("true");
    if (c == 'f') return v.type = JsonValue::Type::kBool, lit("false");
    if (c == 'n') return lit("null");
    return number(v);
  }
  bool array(JsonValue& v, int depth) {
    v.type = JsonValue::Type::kArray;
    ++i;
    ws();
    if (i < s.size() && s[i] == ']') return ++i, true;
    for (;;) {
      v.items.emplace_back();
      if (!value(v.items.back(), depth + 1)) return false;
      ws();
      if (i < s.size() && s[i] == ',') {
        ++i;
        continue;
      }
      if (i < s.size() && s[i] == ']') return ++i, true;
      return fail("expected ',' or ']'");
    }
  }
  bool object(JsonValue& v, int depth) {
    v.type = JsonValue::Type::kObject;
    ++i;
    ws();
    if (i < s.size() && s[i] == '}') return ++i, true;
    for (;;) {
      ws();
      std::string key;
      if (!string(key)) return false;
      ws();
      if (i >= s.size() || s[i] != ':') return fail("expected ':'");
      ++i;
      JsonValue member;
      if (!value(member, depth + 1)) return false;
      v.members[key] = std::move(member);
      ws();
      if (i < s.size() && s[i] == ',') {
        ++i;
        continue;
      }
      if (i < s.size() && s[i] == '}') return ++i, true;
      return fail("expected ',' or '}'");
    }
  }
};

}  // namespace

const JsonValue& JsonValue::operator[](const std::string& key) const {
  static const JsonValue empty;
  auto it = members.find(key);
  return it == members.end() ? empty : it->second;
}

Result<JsonValue> parse_json(std::string_view text) {
  Parser p{text};
  JsonValue v;
  if (!p.value(v, 0)) return Status::input_error(p.error);
  p.ws();
  if (p.i != text.size())
    return Status::input_error("offset " + std::to_string(p.i) + ": text after the value");
  return v;
}

}  // namespace r3dm
