#include "runtime/crs_name.h"

#include <proj.h>

#include "runtime/crs_check.h"

namespace r3dm {

namespace {

std::string shorten(const std::string& s) { return s.size() > 60 ? s.substr(0, 57) + "..." : s; }

// "AUTH:CODE" of a CRS object: its own identifier, else one PROJ identifies with 100 %
// confidence ("" when there is none).
std::string code_of(PJ_CONTEXT* ctx, PJ* crs) {
  if (const char* auth = proj_get_id_auth_name(crs, 0))
    if (const char* code = proj_get_id_code(crs, 0)) return std::string(auth) + ":" + code;
  std::string out;
  int* confidence = nullptr;
  if (PJ_OBJ_LIST* list = proj_identify(ctx, crs, "EPSG", nullptr, &confidence)) {
    if (proj_list_get_count(list) > 0 && confidence && confidence[0] == 100) {
      PJ* best = proj_list_get(ctx, list, 0);
      const char* auth = proj_get_id_auth_name(best, 0);
      const char* code = proj_get_id_code(best, 0);
      if (auth && code) out = std::string(auth) + ":" + code;
      proj_destroy(best);
    }
    proj_list_destroy(list);
  }
  proj_int_list_destroy(confidence);
  return out;
}

}  // namespace

std::string crs_display_name(const std::string& crs) {
  if (crs.empty()) return "";
  std::string out = shorten(crs);
  if (!crs_text_ok(crs)) return out;
  PJ_CONTEXT* ctx = offline_proj_context();
  if (PJ* pj = proj_create(ctx, crs.c_str())) {
    const char* name = proj_get_name(pj);
    std::string code;
    // A short input that already is a code ("EPSG:3006+5613") is kept as the user wrote it.
    if (crs.size() < 40 && crs.find('[') == std::string::npos && crs.find('+') != 0 &&
        crs.find(' ') == std::string::npos)
      code = crs;
    else
      code = code_of(ctx, pj);
    const std::string n = name ? name : "";
    out = code.empty() ? (n.empty() ? out : n) : (n.empty() ? code : code + " (" + n + ")");
    proj_destroy(pj);
  }
  proj_context_destroy(ctx);
  return out;
}

}  // namespace r3dm
