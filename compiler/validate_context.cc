#include "compiler/validate_context.h"

#include <cstdio>
#include <filesystem>

#include "runtime/input_file.h"
#include "runtime/obj_check.h"

namespace r3dm {

namespace fs = std::filesystem;

const SNode* ValidateContext::lookup(const SNode& t, const char* key, bool inherit) const {
  if (const SNode* v = t.get(key)) return v;
  if (inherit && defaults) return defaults->get(key);
  return nullptr;
}

double ValidateContext::number(const SNode& t, const char* key, double fallback,
                               bool inherit) const {
  const SNode* v = lookup(t, key, inherit);
  return v && v->is_number() ? v->number : fallback;
}

double ValidateContext::length(const SNode& t, const char* key, double fallback,
                               bool inherit) const {
  const SNode* v = lookup(t, key, inherit);
  return v && v->is_number() ? v->number * length_factor : fallback;
}

std::string ValidateContext::string(const SNode& t, const char* key, const std::string& fallback,
                                    bool inherit) const {
  const SNode* v = lookup(t, key, inherit);
  return v && v->is_string() ? v->str : fallback;
}

bool ValidateContext::boolean(const SNode& t, const char* key, bool fallback) const {
  const SNode* v = t.get(key);
  return v && v->type == SNode::Type::kBool ? v->boolean : fallback;
}

std::filesystem::path ValidateContext::root() const {
  return real_path(manifest_dir.empty() ? fs::path(".") : fs::path(manifest_dir));
}

std::optional<std::string> ValidateContext::path(const SNode& t, const char* key, const char* what,
                                                 InputKind kind) {
  const SNode* v = t.get(key);
  if (!v || !v->is_string()) return std::nullopt;
  if (v->str.empty()) {
    diags.error(v->loc, std::string(what) + " path is empty");
    return std::nullopt;
  }
  if (v->str.find('\0') != std::string::npos) {
    diags.error(v->loc, std::string(what) + " path contains a NUL character");
    return std::nullopt;
  }
  const fs::path base = fs::absolute(manifest_dir.empty() ? fs::path(".") : fs::path(manifest_dir))
                            .lexically_normal();
  const fs::path p = (base / v->str).lexically_normal();
  const fs::path rel = p.lexically_relative(base);
  if (!allow_outside_paths && (rel.empty() || *rel.begin() == "..")) {
    diags.error(
        v->loc,
        std::string(what) + " '" + v->str +
            "' leaves the manifest's folder; keep inputs beside the manifest (so the edit is "
            "versioned with it) or pass --allow-outside-paths");
    return std::nullopt;
  }
  const std::string shown = (fs::path(manifest_dir) / v->str).lexically_normal().string();
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    if (fs::is_symlink(fs::symlink_status(p, ec)))
      diags.error(v->loc, std::string(what) + " '" + v->str + "' is a symlink to " +
                              fs::read_symlink(p, ec).string() + ", which does not exist");
    else
      diags.error(v->loc, std::string(what) + " '" + v->str + "' does not exist (looked for " +
                              shown + ")");
    return std::nullopt;
  }
  // Containment by real path: a symlink (or a symlinked folder) must not lead outside.
  const fs::path real = real_path(p);
  if (!allow_outside_paths && !is_inside(real, root())) {
    diags.error(
        v->loc,
        "'" + std::string(key) + "': " + what + " '" + v->str + "' resolves to " + real.string() +
            ", outside the manifest's folder " + root().string() +
            " (through a symlink); copy it beside the manifest or pass --allow-outside-paths");
    return std::nullopt;
  }
  if (Status s = check_input_file(p.string(), kind); !s.ok()) {
    std::string m = s.message();
    if (m.rfind(p.string() + ": ", 0) == 0) m = m.substr(p.string().size() + 2);
    diags.error(v->loc, std::string(what) + " '" + v->str + "' " + m);
    return std::nullopt;
  }
  FILE* f = std::fopen(p.c_str(), "rb");
  if (!f) {
    diags.error(v->loc, std::string(what) + " '" + v->str + "' cannot be read");
    return std::nullopt;
  }
  std::fclose(f);
  return p.string();
}

bool ValidateContext::not_a_file(const SNode& t, const char* key, const char* what) {
  const SNode* v = t.get(key);
  if (!v || !v->is_string() || v->str.empty() || v->str.find('\0') != std::string::npos)
    return false;
  const fs::path base = fs::absolute(manifest_dir.empty() ? fs::path(".") : fs::path(manifest_dir))
                            .lexically_normal();
  const fs::path p = (base / v->str).lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);  // stat only: a FIFO is never opened
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return false;
  const Status s = check_input_file(p.string(), InputKind::kModel);
  std::string m = s.ok() ? "is not a regular file" : s.message();
  if (m.rfind(p.string() + ": ", 0) == 0) m = m.substr(p.string().size() + 2);
  diags.error(v->loc, std::string(what) + " '" + v->str + "' " + m);
  return true;
}

bool ValidateContext::obj_file(const SNode& key, const std::string& file) {
  ObjProblem where;
  const Status s =
      check_obj_file(file, ObjCheckOptions{allow_outside_paths ? fs::path() : root()}, &where);
  if (s.ok()) return true;
  if (where.line == 0) {
    diags.error(key.loc, s.message());
    return false;
  }
  // Quote the offending line: show the OBJ (or MTL) file by the path the manifest gives it.
  auto src = std::make_shared<SourceFile>();
  const fs::path base = fs::absolute(manifest_dir.empty() ? fs::path(".") : fs::path(manifest_dir))
                            .lexically_normal();
  src->path = (fs::path(manifest_dir) / fs::path(where.file).lexically_relative(base))
                  .lexically_normal()
                  .string();
  if (auto text = read_input_file(where.file, InputKind::kModel); text.ok())
    src->text = std::move(*text);
  diags.error(Loc{src, where.line, where.col}, where.message);
  diags.note(key.loc, "in '" + key.str + "', named here");
  return false;
}

HeightRule height_rule(const SNode& v, double length_factor, double& value) {
  if (v.is_number()) {
    value = v.number * length_factor;
    return HeightRule::kValue;
  }
  return parse_word<HeightRule>(v.str).value_or(HeightRule::kPlane);
}

}  // namespace r3dm
