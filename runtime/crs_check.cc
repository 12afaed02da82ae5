#include "runtime/crs_check.h"

#include <ogr_srs_api.h>
#include <proj.h>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "runtime/json_read.h"

namespace r3dm {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Upper-case authority names of PROJ's database (EPSG, ESRI, IGNF, OGC, ...), read once.
const std::set<std::string>& authorities() {
  static std::once_flag once;
  static std::set<std::string> names;
  std::call_once(once, [] {
    PJ_CONTEXT* ctx = offline_proj_context();
    if (PROJ_STRING_LIST list = proj_get_authorities_from_database(ctx)) {
      for (PROJ_STRING_LIST p = list; *p; ++p) {
        std::string n = *p;
        std::transform(n.begin(), n.end(), n.begin(),
                       [](unsigned char c) { return char(std::toupper(c)); });
        names.insert(n);
      }
      proj_string_list_destroy(list);
    }
    proj_context_destroy(ctx);
  });
  return names;
}

bool is_code(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '.' || c == '-';
  });
}

bool known_authority(const std::string& a) {
  std::string u = a;
  std::transform(u.begin(), u.end(), u.begin(),
                 [](unsigned char c) { return char(std::toupper(c)); });
  return authorities().count(u) > 0;
}

// Words that, anywhere in WKT or PROJJSON, name a file: a transformation's parameter file, a
// PROJ string's grids (WKT1 carries one in EXTENSION["PROJ4", ...]) or init file.
const char* const kFileWords[] = {"parameterfile", "parameter_file", "nadgrids",  "geoidgrids",
                                  "grids=",        "init=",          "gridshift", "tinshift"};

std::string file_word(const std::string& text) {
  const std::string l = lower(text);
  for (const char* w : kFileWords)
    if (l.find(w) != std::string::npos) return w;
  return "";
}

// A PROJ string: each +key[=value] token; keys and operations that read files are refused.
std::string proj_string_problem(const std::string& text) {
  static const std::set<std::string> kFileKeys = {"nadgrids", "geoidgrids", "init", "grids",
                                                  "file"};
  static const std::set<std::string> kFileOps = {"hgridshift", "vgridshift", "xyzgridshift",
                                                 "gridshift",  "tinshift",   "deformation",
                                                 "pipeline"};
  std::istringstream in(text);
  for (std::string tok; in >> tok;) {
    if (tok[0] == '+') tok.erase(0, 1);
    const size_t eq = tok.find('=');
    const std::string key = lower(tok.substr(0, eq));
    const std::string value = eq == std::string::npos ? "" : lower(tok.substr(eq + 1));
    if (kFileKeys.count(key)) return "its +" + key + " parameter names a file";
    if (key == "proj" && kFileOps.count(value))
      return "+proj=" + value + " reads a grid or file (or is not a CRS)";
  }
  return "";
}

// AUTH:CODE, or a compound of them with '+' (a part without AUTH: takes the previous one's).
bool is_code_list(const std::string& text) {
  std::string auth;
  size_t start = 0;
  while (true) {
    const size_t plus = text.find('+', start);
    const std::string part = text.substr(start, plus == std::string::npos ? plus : plus - start);
    const size_t colon = part.find(':');
    if (colon != std::string::npos) {
      auth = part.substr(0, colon);
      if (!known_authority(auth) || !is_code(part.substr(colon + 1))) return false;
    } else if (auth.empty() || !is_code(part)) {
      return false;
    }
    if (plus == std::string::npos) return true;
    start = plus + 1;
  }
}

// urn:ogc:def:crs:AUTH:VERSION:CODE (VERSION may be empty).
bool is_urn(const std::string& text) {
  const std::string prefix = "urn:ogc:def:crs:";
  if (lower(text.substr(0, prefix.size())) != prefix) return false;
  std::vector<std::string> parts;
  std::string rest = text.substr(prefix.size());
  for (size_t at; (at = rest.find(':')) != std::string::npos; rest.erase(0, at + 1))
    parts.push_back(rest.substr(0, at));
  parts.push_back(rest);
  return parts.size() == 3 && known_authority(parts[0]) &&
         (parts[1].empty() || is_code(parts[1])) && is_code(parts[2]);
}

// WKT starts with a keyword and a bracket: GEOGCS[, PROJCRS[, COMPD_CS(, ...
bool looks_like_wkt(const std::string& text) {
  size_t i = 0;
  while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_'))
    ++i;
  if (i == 0 || !std::isalpha(static_cast<unsigned char>(text[0]))) return false;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return i < text.size() && (text[i] == '[' || text[i] == '(');
}

void collect_crs_members(const JsonValue& v, std::vector<const JsonValue*>& out, int depth) {
  if (depth > 256) return;
  for (const JsonValue& item : v.items) collect_crs_members(item, out, depth + 1);
  for (const auto& [key, member] : v.members) {
    if (key == "crs") out.push_back(&member);
    collect_crs_members(member, out, depth + 1);
  }
}

}  // namespace

pj_ctx* offline_proj_context() {
  PJ_CONTEXT* ctx = proj_context_create();
  proj_log_level(ctx, PJ_LOG_NONE);
  proj_context_set_enable_network(ctx, 0);
  return ctx;
}

void gdal_proj_offline() {
  static std::once_flag once;
  std::call_once(once, [] { OSRSetPROJEnableNetwork(0); });
}

std::string crs_text_problem(const std::string& raw) {
  if (raw.empty()) return "";
  for (unsigned char c : raw)
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return "it contains a control character";
  const std::string text = trim(raw);
  if (text.empty()) return "it is blank";
  if (text[0] == '{' || looks_like_wkt(text)) {
    if (const std::string w = file_word(text); !w.empty())
      return "it refers to a grid or parameter file ('" + w + "')";
    return "";
  }
  const std::string l = lower(text);
  if (text[0] == '+' || l.rfind("proj=", 0) == 0) return proj_string_problem(text);
  if (is_urn(text) || is_code_list(text)) return "";
  return "it is not AUTHORITY:CODE (EPSG:3006), a compound code (EPSG:3006+5613), WKT, PROJJSON "
         "or a PROJ string (anything else, such as a file name or URL, is not read)";
}

std::string geojson_crs_problem(const std::string& json) {
  auto doc = parse_json(json);
  if (!doc.ok()) return "";
  std::vector<const JsonValue*> crs;
  collect_crs_members(*doc, crs, 0);
  for (const JsonValue* c : crs) {
    if (c->type == JsonValue::Type::kNull) continue;
    if ((*c)["type"].str() != "name")
      return "its \"crs\" member is not of type \"name\" (a linked or other CRS is not read)";
    const std::string& name = (*c)["properties"]["name"].str();
    if (name.empty()) return "its \"crs\" member has no properties.name";
    if (std::string p = crs_text_problem(name); !p.empty())
      return "its \"crs\" member '" + (name.size() > 80 ? name.substr(0, 77) + "..." : name) +
             "' is refused: " + p;
  }
  return "";
}

}  // namespace r3dm
