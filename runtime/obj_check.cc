#include "runtime/obj_check.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "runtime/input_file.h"
#include "runtime/model_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// One logical line of an OBJ or MTL file ('\' at the end joins the next one).
struct Line {
  std::string_view text;
  int number = 0;
};

std::vector<std::string_view> tokens(std::string_view s, std::vector<size_t>* offsets = nullptr) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\\')) ++i;
    const size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r' && s[i] != '\\') ++i;
    if (i > b) {
      out.push_back(s.substr(b, i - b));
      if (offsets) offsets->push_back(b);
    }
  }
  return out;
}

std::string plural(const std::string& what, int64_t n) {
  if (n == 1) return what;
  return what == "vertex" ? "vertices" : what + "s";
}

struct Checker {
  std::string name;
  fs::path dir;
  const ObjCheckOptions& options;
  // Where texture maps resolve: the OBJ's own folder, as osgdb_obj looks for them (first
  // <OBJ folder>/<map>, then <map> along the same search path), also for a material library
  // in another folder.
  fs::path texture_dir;
  ObjProblem problem;
  bool failed = false;

  bool fail(const Line& l, size_t offset, std::string message) {
    if (failed) return false;
    failed = true;
    problem = {name, l.number, int(offset) + 1, std::move(message)};
    return false;
  }

  // Calls f(line) for each logical line of text; stops when f returns false.
  template <typename F>
  static void lines(const std::string& text, F&& f) {
    size_t pos = 0;
    int number = 0;
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      ++number;
      Line l{std::string_view(text).substr(pos, end - pos), number};
      pos = end + 1;
      if (!f(l)) return;
    }
  }

  // An index token of a face corner part ("7", "-2"); 0 when empty (allowed for vt/vn only).
  bool index(const Line& l, size_t offset, std::string_view tok, int64_t defined, const char* what,
             bool optional) {
    if (tok.empty())
      return optional || fail(l, offset, std::string("a face corner needs a ") + what + " index");
    int64_t v = 0;
    auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size())
      return fail(l, offset,
                  std::string(what) + " index '" + std::string(tok) + "' is not an integer");
    if (v == 0)
      return fail(l, offset, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    const int64_t resolved = v > 0 ? v : defined + v + 1;
    if (resolved < 1 || resolved > defined)
      return fail(l, offset,
                  std::string(what) + " index " + std::to_string(v) + " is out of range (" +
                      std::to_string(defined) + " " + plural(what, defined) + " defined so far)");
    return true;
  }

  // A referenced file (material library or texture, resolving against `from`): inside root by
  // real path, and there (a model drawn without its material or texture is not what its author
  // made); recorded in options.referenced.
  bool reference(const Line& l, size_t offset, std::string_view file, const char* what,
                 const fs::path& from, fs::path* resolved = nullptr) {
    fs::path p(std::string{file});
    if (p.is_relative()) p = from / p;
    const fs::path real = real_path(p);
    if (!options.root.empty() && !is_inside(real, options.root))
      return fail(l, offset,
                  std::string(what) + " '" + std::string(file) + "' resolves to " + real.string() +
                      ", outside " + options.root.string() +
                      "; copy it beside the manifest or pass --allow-outside-paths");
    std::error_code ec;
    if (!fs::exists(p, ec))
      return fail(l, offset,
                  std::string(what) + " '" + std::string(file) + "' does not exist (looked for " +
                      p.lexically_normal().string() + ")");
    if (std::string_view(what) == "texture" && fs::is_regular_file(p, ec) &&
        fs::file_size(p, ec) == 0 && !ec)
      return fail(l, offset, "texture '" + std::string(file) + "' is empty (0 bytes)");
    if (options.referenced) options.referenced->push_back(real);
    if (resolved) *resolved = p;
    return true;
  }

  bool mtl(const std::string& text) {
    lines(text, [&](const Line& l) {
      std::vector<size_t> at;
      const auto t = tokens(l.text, &at);
      if (t.empty() || t[0][0] == '#') return true;
      const std::string_view k = t[0];
      const bool map =
          k.substr(0, 4) == "map_" || k == "bump" || k == "disp" || k == "decal" || k == "refl";
      if (map && t.size() >= 2) {
        // (A file name with spaces: the longest tail of the line that names a file, after the
        // map's options, is the one, as a reader taking the rest of the line reads it.)
        for (size_t i = 1; i + 1 < t.size(); ++i)
          if (const std::string_view tail = rest(l, at[i]); exists(tail, texture_dir))
            return reference(l, at[i], tail, "texture", texture_dir);
        return reference(l, at.back(), t.back(), "texture", texture_dir);
      }
      return true;
    });
    return !failed;
  }

  // The line from byte `offset` on, without trailing blanks.
  static std::string_view rest(const Line& l, size_t offset) {
    std::string_view r = l.text.substr(offset);
    while (!r.empty() && (r.back() == ' ' || r.back() == '\t' || r.back() == '\r'))
      r.remove_suffix(1);
    return r;
  }
  static bool exists(std::string_view file, const fs::path& from) {
    fs::path p(std::string{file});
    if (p.is_relative()) p = from / p;
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  }

  bool mtllib(const Line& l, const std::vector<std::string_view>& t,
              const std::vector<size_t>& at) {
    // One name with spaces (osgdb_obj reads the rest of the line as one), else one or more
    // names separated by blanks.
    std::vector<std::pair<size_t, std::string_view>> names;
    if (t.size() > 2 && exists(rest(l, at[1]), dir))
      names.push_back({at[1], rest(l, at[1])});
    else
      for (size_t i = 1; i < t.size(); ++i) names.push_back({at[i], t[i]});
    for (const auto& [offset, file] : names) {
      fs::path p;
      if (!reference(l, offset, file, "material library", dir, &p)) return false;
      auto text = read_input_file(p.string(), InputKind::kModel);
      if (!text.ok()) return fail(l, offset, "material library: " + text.status().message());
      Checker sub{p.string(), p.parent_path(), options, texture_dir};
      if (!sub.mtl(*text)) {
        failed = true;
        problem = sub.problem;
        return false;
      }
    }
    return true;
  }

  bool obj(const std::string& text) {
    int64_t v = 0, vt = 0, vn = 0;
    lines(text, [&](const Line& l) {
      std::vector<size_t> at;
      const auto t = tokens(l.text, &at);
      if (t.empty() || t[0][0] == '#') return true;
      const std::string_view k = t[0];
      if (k == "v" || k == "vt" || k == "vn") {
        const size_t need = k == "vt" ? 1 : 3;
        if (t.size() < need + 1)
          return fail(l, at[0], std::string(k) + " needs " + std::to_string(need) + " numbers");
        for (size_t i = 1; i < t.size() && i <= 4; ++i) {
          const std::string s(t[i]);
          char* end = nullptr;
          const double d = std::strtod(s.c_str(), &end);
          if (end != s.c_str() + s.size() || !std::isfinite(d))
            return fail(l, at[i], "'" + s + "' is not a finite number");
          // osgdb_obj keeps floats: a larger value becomes infinite.
          if (std::fabs(d) > double(FLT_MAX))
            return fail(l, at[i], "'" + s + "' is beyond the range of a float (3.4e38)");
          if (k == "v" && i <= 3 && std::fabs(d) > kMaxModelCoordinate)
            return fail(l, at[i], "'" + s + "': coordinates must be within +-1e8");
        }
        (k == "v" ? v : k == "vt" ? vt : vn) += 1;
        return true;
      }
      if (k == "f" || k == "l" || k == "p") {
        const size_t min_corners = k == "f" ? 3 : k == "l" ? 2 : 1;
        if (t.size() < min_corners + 1)
          return fail(l, at[0],
                      std::string(k == "f"   ? "a face"
                                  : k == "l" ? "a line"
                                             : "a point") +
                          " needs at least " + std::to_string(min_corners) + " vertices");
        for (size_t i = 1; i < t.size(); ++i) {
          const std::string_view c = t[i];
          const size_t s1 = c.find('/');
          const size_t s2 =
              s1 == std::string_view::npos ? std::string_view::npos : c.find('/', s1 + 1);
          if (s2 != std::string_view::npos && c.find('/', s2 + 1) != std::string_view::npos)
            return fail(l, at[i], "face corner '" + std::string(c) + "' has more than v/vt/vn");
          if (!index(l, at[i], c.substr(0, s1), v, "vertex", false)) return false;
          if (s1 == std::string_view::npos) continue;
          const std::string_view ct =
              c.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
          if (!index(l, at[i] + s1 + 1, ct, vt, "texture coordinate", true)) return false;
          if (s2 == std::string_view::npos) continue;
          if (!index(l, at[i] + s2 + 1, c.substr(s2 + 1), vn, "normal", true)) return false;
        }
        return true;
      }
      if (k == "mtllib") return mtllib(l, t, at);
      return true;
    });
    return !failed;
  }
};

Status to_status(const ObjProblem& p, ObjProblem* where) {
  if (where) *where = p;
  return Status::error(p.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.col) + ": " +
                       p.message);
}

}  // namespace

Status check_obj_text(const std::string& text, const std::string& name, const fs::path& dir,
                      const ObjCheckOptions& options, ObjProblem* where) {
  Checker c{name, dir, options, dir, {}};
  if (!c.obj(text)) return to_status(c.problem, where);
  return Status();
}

Status check_obj_file(const std::string& path, const ObjCheckOptions& options, ObjProblem* where) {
  auto text = read_input_file(path, InputKind::kModel);
  if (!text.ok()) return text.status();
  return check_obj_text(*text, path, fs::path(path).parent_path(), options, where);
}

}  // namespace r3dm
