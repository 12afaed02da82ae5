#include "compiler/wkt.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace r3dm {

namespace {

struct Lexer {
  const std::string& s;
  size_t i = 0;
  std::string error;
  size_t error_at = 0;

  void skip() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool fail(const std::string& m) {
    if (error.empty()) error = m, error_at = i;
    return false;
  }
  bool word(std::string& w) {
    skip();
    const size_t b = i;
    while (i < s.size() && std::isalpha(static_cast<unsigned char>(s[i]))) ++i;
    w = s.substr(b, i - b);
    for (char& c : w) c = char(std::toupper(static_cast<unsigned char>(c)));
    return !w.empty();
  }
  bool expect(char c) {
    skip();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return fail(std::string("expected '") + c + "'" +
                (i < s.size() ? std::string(", found '") + s[i] + "'" : ", found the end"));
  }
  bool peek(char c) {
    skip();
    return i < s.size() && s[i] == c;
  }
  bool number(double& v) {
    skip();
    const size_t b = i;
    while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '-' ||
                            s[i] == '+' || s[i] == '.' || s[i] == 'e' || s[i] == 'E' ||
                            std::isalpha(static_cast<unsigned char>(s[i]))))
      ++i;
    const std::string tok = s.substr(b, i - b);
    char* end = nullptr;
    v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end != tok.c_str() + tok.size()) {
      i = b;
      return fail(tok.empty() ? "expected a number" : "'" + tok + "' is not a number");
    }
    return true;
  }
};

bool ring(Lexer& lx, int dims, WktRing& r) {
  if (!lx.expect('(')) return false;
  do {
    lx.skip();
    const size_t at = lx.i;
    double c[4];
    for (int d = 0; d < dims; ++d)
      if (!lx.number(c[d])) return false;
    r.points.push_back({c[0], c[1]});
    r.offsets.push_back(at);
  } while (lx.peek(',') && lx.expect(','));
  return lx.expect(')');
}

bool polygon(Lexer& lx, int dims, WktPolygon& p) {
  if (!lx.expect('(')) return false;
  do {
    p.rings.emplace_back();
    if (!ring(lx, dims, p.rings.back())) return false;
  } while (lx.peek(',') && lx.expect(','));
  return lx.expect(')');
}

}  // namespace

bool parse_wkt(const std::string& text, std::vector<WktPolygon>& out, std::string& error,
               size_t& error_offset) {
  Lexer lx{text};
  std::string kind, mod;
  bool ok = lx.word(kind);
  if (!ok || (kind != "POLYGON" && kind != "MULTIPOLYGON")) {
    lx.i = 0;
    lx.skip();
    lx.fail(kind.empty()
                ? "expected POLYGON or MULTIPOLYGON"
                : "'" + kind + "' is not supported: a footprint is a POLYGON or MULTIPOLYGON");
    ok = false;
  }
  int dims = 2;
  if (ok) {
    const size_t save = lx.i;
    if (lx.word(mod)) {
      if (mod == "Z" || mod == "M")
        dims = 3;
      else if (mod == "ZM")
        dims = 4;
      else if (mod == "EMPTY")
        ok = lx.fail("an EMPTY polygon has no area");
      else
        lx.i = save, ok = lx.fail("unexpected '" + mod + "'");
    }
  }
  if (ok) {
    if (kind == "POLYGON") {
      out.emplace_back();
      ok = polygon(lx, dims, out.back());
    } else {
      ok = lx.expect('(');
      while (ok) {
        out.emplace_back();
        ok = polygon(lx, dims, out.back());
        if (!ok || !lx.peek(',')) break;
        lx.expect(',');
      }
      ok = ok && lx.expect(')');
    }
  }
  if (ok) {
    lx.skip();
    if (lx.i != text.size()) ok = lx.fail("unexpected text after the geometry");
  }
  if (!ok) {
    error = lx.error;
    error_offset = lx.error_at;
  }
  return ok;
}

}  // namespace r3dm
