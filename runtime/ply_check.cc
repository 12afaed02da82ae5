#include "runtime/ply_check.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

#include "runtime/input_file.h"

namespace r3dm {

namespace {

// The plugin reads lines with fgets into 4096 bytes and overwrites the last two: a longer line
// is cut in two and the rest read as the next entry.
constexpr size_t kMaxLine = 4093;

enum class Format { kAscii, kBinaryLE, kBinaryBE };

struct Type {
  int bytes = 0;
  bool real = false;
  bool is_signed = false;
};

// The types of the plugin's plyfile.cpp (type_names): it has no reader for any other.
std::optional<Type> type_named(std::string_view n) {
  if (n == "char") return Type{1, false, true};
  if (n == "uchar" || n == "uint8") return Type{1, false, false};
  if (n == "short") return Type{2, false, true};
  if (n == "ushort") return Type{2, false, false};
  if (n == "int" || n == "int32") return Type{4, false, true};
  if (n == "uint") return Type{4, false, false};
  if (n == "float" || n == "float32") return Type{4, true, true};
  if (n == "double") return Type{8, true, true};
  return std::nullopt;
}

struct Property {
  std::string name;
  Type type;  // a list's item type
  bool list = false;
  Type count;          // a list's count type
  bool index = false;  // face vertex indices: checked against the vertex count
};

struct Element {
  std::string name;
  uint64_t count = 0;
  int line = 0;
  std::vector<Property> props;
  bool read() const { return name == "vertex" || name == "face"; }  // all the plugin reads
};

// Words as the plugin splits them: at spaces and tabs only.
std::vector<std::string_view> words(std::string_view l) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    const size_t b = i;
    while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
    if (i > b) out.push_back(l.substr(b, i - b));
  }
  return out;
}

std::string shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

struct Checker {
  const std::string& bytes;
  const std::string& name;
  Format format = Format::kAscii;
  std::vector<Element> elements;
  uint64_t vertices = 0;
  size_t pos = 0;  // next byte to read
  int line = 0;    // last line read (header, ASCII body)
  bool in_header = true;
  size_t at = 0;  // start of the binary value being read
  std::string error;

  bool fail(const std::string& m) {
    error = format == Format::kAscii || in_header
                ? name + ":" + std::to_string(line) + ": " + m
                : name + ": byte " + std::to_string(at) + ": " + m;
    return false;
  }

  // The next line (without '\n' and a trailing '\r'); false at the end of the bytes.
  bool next_line(std::string_view& out) {
    if (pos >= bytes.size()) return false;
    size_t end = bytes.find('\n', pos);
    const bool newline = end != std::string::npos;
    if (!newline) end = bytes.size();
    out = std::string_view(bytes).substr(pos, end - pos);
    pos = newline ? end + 1 : end;
    ++line;
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return true;
  }

  bool header() {
    std::string_view l;
    if (!next_line(l) || l != "ply") {
      line = 1;
      return fail("not a PLY file (the first line is not 'ply')");
    }
    bool have_format = false;
    for (;;) {
      if (!next_line(l)) return fail("the header has no 'end_header'");
      if (l.size() > kMaxLine) return fail("a header line over 4093 bytes");
      const std::vector<std::string_view> w = words(l);
      if (w.empty()) return fail("an empty header line");
      const std::string_view k = w[0];
      if (k == "comment" || k == "obj_info") continue;
      if (k == "end_header") break;
      if (k == "format") {
        if (w.size() != 3) return fail("'format' needs a format and a version");
        if (w[1] == "ascii")
          format = Format::kAscii;
        else if (w[1] == "binary_little_endian")
          format = Format::kBinaryLE;
        else if (w[1] == "binary_big_endian")
          format = Format::kBinaryBE;
        else
          return fail("unknown format '" + std::string(w[1]) + "'");
        have_format = true;
      } else if (k == "element") {
        if (!element(w)) return false;
      } else if (k == "property") {
        if (!property(w)) return false;
      } else {
        return fail("unknown header keyword '" + std::string(k) + "'");
      }
    }
    if (!have_format) return fail("the header has no 'format' line");
    return structure();
  }

  bool element(const std::vector<std::string_view>& w) {
    if (w.size() != 3) return fail("'element' needs a name and a count");
    Element e;
    e.name = std::string(w[1]);
    e.line = line;
    auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
    if (ec != std::errc() || p != w[2].data() + w[2].size())
      return fail("element '" + e.name + "' has no valid count ('" + std::string(w[2]) + "')");
    if (e.count > uint64_t(INT32_MAX))  // the plugin keeps counts in an int
      return fail("element '" + e.name + "' claims " + std::string(w[2]) +
                  " entries, more than 2147483647");
    for (const Element& o : elements)
      if (o.name == e.name) return fail("element '" + e.name + "' is declared twice");
    elements.push_back(std::move(e));
    return true;
  }

  bool property(const std::vector<std::string_view>& w) {
    if (elements.empty()) return fail("a property before any element");
    Element& e = elements.back();
    Property p;
    if (w.size() == 5 && w[1] == "list") {
      auto c = type_named(w[2]);
      auto t = type_named(w[3]);
      if (!c || !t) return fail("unknown property type '" + std::string(!c ? w[2] : w[3]) + "'");
      if (c->real) return fail("list '" + std::string(w[4]) + "' has a non-integer count type");
      p.list = true, p.count = *c, p.type = *t, p.name = std::string(w[4]);
      p.index = e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
      if (p.index && t->real) return fail("face indices '" + p.name + "' are not integers");
    } else if (w.size() == 3) {
      auto t = type_named(w[1]);
      if (!t) return fail("unknown property type '" + std::string(w[1]) + "'");
      p.type = *t, p.name = std::string(w[2]);
    } else {
      return fail("'property' needs a type and a name (or 'list', two types and a name)");
    }
    e.props.push_back(std::move(p));
    return true;
  }

  // What the plugin assumes of the elements it reads.
  bool structure() {
    const int header_lines = line;  // errors below name the element's line
    const size_t header_end = pos;
    const uint64_t body = bytes.size() - header_end;
    uint64_t total = 0;
    bool read_later = false;
    for (size_t i = elements.size(); i-- > 0;) {
      const Element& e = elements[i];
      line = e.line;
      total += e.count;
      // Every entry takes at least one byte (binary) or two (ASCII: a digit and a separator).
      if (e.count > body || total > body)
        return fail("element '" + e.name + "' claims " + std::to_string(e.count) +
                    " entries, more than the " + std::to_string(body) +
                    " bytes after the header can hold");
      if (e.read()) {
        read_later = true;
        if (e.props.empty() && e.count > 0)
          return fail("element '" + e.name + "' has no properties");
      } else if (read_later) {
        return fail("element '" + e.name +
                    "' comes before vertex or face: the PLY reader skips it without reading it "
                    "and would misread what follows");
      }
      if (e.name == "vertex") {
        vertices = e.count;
        for (const char* c : {"x", "y", "z"}) {
          bool found = false;
          for (const Property& p : e.props) found |= !p.list && p.name == c;
          if (!found) return fail("element 'vertex' has no property '" + std::string(c) + "'");
        }
      }
    }
    line = header_lines;
    return true;
  }

  // A value read for property `p` (or an item of list `p`) of entry `i` of `e` is one the plugin
  // can keep: vertex values finite floats, face indices in range (integer types are checked as
  // they are read).
  bool check_value(const Element& e, uint64_t i, const Property& p, double v) {
    const std::string where =
        "element '" + e.name + "' entry " + std::to_string(i) + ", '" + p.name + "': ";
    if (p.type.real) {
      if (e.name == "vertex" && (!std::isfinite(v) || std::fabs(v) > double(FLT_MAX)))
        return fail(where + "value " + shown(v) + " is not a finite float");
      return true;
    }
    if (p.index && (v < 0 || v >= double(vertices)))
      return fail(where + "vertex index " + std::to_string(int64_t(v)) + " is out of range (" +
                  std::to_string(vertices) + " vertices)");
    return true;
  }

  // Parses an ASCII word as type `t`.
  bool ascii_value(std::string_view s, const Type& t, double& v) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    if (t.real) {
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (p != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
        return fail("'" + std::string(s) + "' is not a number");
      if (ec == std::errc::result_out_of_range) v = HUGE_VAL;  // refused for vertices
      return true;
    }
    int64_t n = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (ec != std::errc() || p != s.data() + s.size())
      return fail("'" + std::string(s) + "' is not an integer");
    const int bits = 8 * t.bytes;
    const int64_t lo = t.is_signed ? -(int64_t(1) << (bits - 1)) : 0;
    const int64_t hi = t.is_signed ? (int64_t(1) << (bits - 1)) - 1 : (int64_t(1) << bits) - 1;
    if (n < lo || n > hi) return fail("'" + std::string(s) + "' is outside its integer type");
    v = double(n);
    return true;
  }

  bool ascii_entry(const Element& e, uint64_t i) {
    std::string_view l;
    if (!next_line(l))
      return fail("the file ends in element '" + e.name + "' after " + std::to_string(i) + " of " +
                  std::to_string(e.count) + " entries");
    if (l.size() > kMaxLine) return fail("a line over 4093 bytes");
    const std::vector<std::string_view> w = words(l);
    size_t k = 0;
    const std::string short_line = "element '" + e.name + "' entry " + std::to_string(i) +
                                   " has fewer words than its properties need";
    for (const Property& p : e.props) {
      double v = 0;
      if (p.list) {
        if (k >= w.size()) return fail(short_line);
        if (!ascii_value(w[k++], p.count, v)) return false;
        if (v < 0 || v > double(kMaxPlyListItems))
          return fail("element '" + e.name + "' entry " + std::to_string(i) + ": list '" + p.name +
                      "' of " + std::to_string(int64_t(v)) + " items (at most " +
                      std::to_string(kMaxPlyListItems) + ")");
        const size_t n = size_t(v);
        if (n > w.size() - k) return fail(short_line);
        for (size_t j = 0; j < n; ++j)
          if (!ascii_value(w[k++], p.type, v) || !check_value(e, i, p, v)) return false;
      } else {
        if (k >= w.size()) return fail(short_line);
        if (!ascii_value(w[k++], p.type, v) || !check_value(e, i, p, v)) return false;
      }
    }
    if (k != w.size())
      return fail("element '" + e.name + "' entry " + std::to_string(i) + " has " +
                  std::to_string(w.size()) + " words, its properties take " + std::to_string(k));
    return true;
  }

  // Reads one binary value of type `t` at pos; false (with an error) past the end.
  bool binary_value(const Type& t, const Element& e, double& v) {
    at = pos;
    if (size_t(t.bytes) > bytes.size() - pos)
      return fail("the file ends in element '" + e.name + "'");
    uint64_t raw = 0;
    for (int b = 0; b < t.bytes; ++b) {
      const uint64_t byte = uint8_t(bytes[pos + size_t(b)]);
      raw = format == Format::kBinaryLE ? raw | byte << (8 * b) : raw << 8 | byte;
    }
    pos += size_t(t.bytes);
    if (t.real && t.bytes == 4) {
      float f;
      const uint32_t r32 = uint32_t(raw);
      std::memcpy(&f, &r32, 4);
      v = f;
    } else if (t.real) {
      std::memcpy(&v, &raw, 8);
    } else if (t.is_signed) {
      const int shift = 64 - 8 * t.bytes;
      v = double(int64_t(raw << shift) >> shift);
    } else {
      v = double(raw);
    }
    return true;
  }

  bool binary_entry(const Element& e, uint64_t i) {
    for (const Property& p : e.props) {
      double v = 0;
      if (p.list) {
        if (!binary_value(p.count, e, v)) return false;
        if (v < 0 || v > double(kMaxPlyListItems) ||
            size_t(v) * size_t(p.type.bytes) > bytes.size() - pos)
          return fail("element '" + e.name + "' entry " + std::to_string(i) + ": list '" + p.name +
                      "' claims " + std::to_string(int64_t(v)) + " items (at most " +
                      std::to_string(kMaxPlyListItems) + ", and within the " +
                      std::to_string(bytes.size() - pos) + " bytes left)");
        const size_t n = size_t(v);
        for (size_t j = 0; j < n; ++j)
          if (!binary_value(p.type, e, v) || !check_value(e, i, p, v)) return false;
      } else if (!binary_value(p.type, e, v) || !check_value(e, i, p, v)) {
        return false;
      }
    }
    return true;
  }

  bool body() {
    in_header = false;
    size_t last = 0;  // elements after the last one the plugin reads are never read
    for (size_t i = 0; i < elements.size(); ++i)
      if (elements[i].read()) last = i + 1;
    for (size_t i = 0; i < last; ++i) {
      const Element& e = elements[i];
      for (uint64_t n = 0; n < e.count; ++n)
        if (!(format == Format::kAscii ? ascii_entry(e, n) : binary_entry(e, n))) return false;
    }
    return true;
  }
};

}  // namespace

Status check_ply_text(const std::string& bytes, const std::string& name) {
  Checker c{bytes, name};
  if (!c.header() || !c.body()) return Status::error(c.error);
  return Status();
}

Status check_ply_file(const std::string& path) {
  auto text = read_input_file(path, InputKind::kModel);
  if (!text.ok()) return text.status();
  return check_ply_text(*text, path);
}

}  // namespace r3dm
