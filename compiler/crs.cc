#include "compiler/crs.h"

#include <ogr_spatialref.h>
#include <proj.h>

#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "runtime/crs_check.h"

namespace r3dm {

namespace {
CrsInfo describe_uncached(const std::string& text) {
  CrsInfo info;
  if (std::string why = crs_text_problem(text); !why.empty()) {
    info.error = why;
    info.refused = true;
    return info;
  }
  PJ_CONTEXT* ctx = offline_proj_context();
  PJ* crs = text.empty() ? nullptr : proj_create(ctx, text.c_str());
  if (!crs || !proj_is_crs(crs)) {
    const int err = proj_context_errno(ctx);
    const std::string m = err ? proj_context_errno_string(ctx, err) : "";
    info.error = m.empty() || m.rfind("Unknown error", 0) == 0 ? "not in PROJ's database" : m;
  } else {
    info.ok = true;
    const char* n = proj_get_name(crs);
    info.name = n ? n : "";
    PJ* horizontal = crs;
    PJ* sub = nullptr;
    if (proj_get_type(crs) == PJ_TYPE_COMPOUND_CRS) {
      info.has_vertical = true;
      sub = proj_crs_get_sub_crs(ctx, crs, 0);
      if (sub) horizontal = sub;
    } else if (proj_get_type(crs) == PJ_TYPE_VERTICAL_CRS) {
      info.ok = false;
      info.error = "a vertical CRS alone has no horizontal axes";
    }
    const PJ_TYPE t = proj_get_type(horizontal);
    info.geographic = t == PJ_TYPE_GEOGRAPHIC_2D_CRS || t == PJ_TYPE_GEOGRAPHIC_3D_CRS ||
                      t == PJ_TYPE_GEOGRAPHIC_CRS;
    if (t == PJ_TYPE_GEOGRAPHIC_3D_CRS)
      info.has_vertical = true, info.vertical_name = "ellipsoidal";
    if (proj_get_type(crs) == PJ_TYPE_COMPOUND_CRS)
      if (PJ* v = proj_crs_get_sub_crs(ctx, crs, 1)) {
        const char* vn = proj_get_name(v);
        info.vertical_name = vn ? vn : "";
        proj_destroy(v);
      }
    if (sub) proj_destroy(sub);
  }
  if (crs) proj_destroy(crs);
  proj_context_destroy(ctx);
  return info;
}
}  // namespace

CrsInfo describe_crs(const std::string& text) {
  // A PROJ context costs milliseconds; manifests name few CRSs, many times.
  static std::mutex mu;
  static std::map<std::string, CrsInfo> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(text);
  if (it == cache.end()) it = cache.emplace(text, describe_uncached(text)).first;
  return it->second;
}

bool is_crs_code(const std::string& t) {
  const size_t c = t.find(':');
  return c != std::string::npos && c > 0 && c + 1 < t.size() &&
         t.find_first_not_of("0123456789", c + 1) == std::string::npos &&
         t.find_first_of(" [(\"") == std::string::npos;
}

std::string compound_crs(const std::string& hcs, const std::string& vcs) {
  if (vcs.empty()) return hcs;
  if (is_crs_code(hcs) && is_crs_code(vcs)) return hcs + "+" + vcs;
  if (!crs_text_problem(hcs).empty() || !crs_text_problem(vcs).empty()) return hcs;
  OGRSpatialReference h, v, c;
  if (h.SetFromUserInput(hcs.c_str()) != OGRERR_NONE ||
      v.SetFromUserInput(vcs.c_str()) != OGRERR_NONE ||
      c.SetCompoundCS(
          (std::string(h.GetName() ? h.GetName() : "") + " + " + (v.GetName() ? v.GetName() : ""))
              .c_str(),
          &h, &v) != OGRERR_NONE)
    return hcs;
  char* wkt = nullptr;
  const char* opts[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  std::string out = c.exportToWkt(&wkt, opts) == OGRERR_NONE && wkt ? wkt : hcs;
  CPLFree(wkt);
  return out;
}

}  // namespace r3dm

namespace r3dm {

CrsTransform::~CrsTransform() {
  if (pj_) proj_destroy(static_cast<PJ*>(pj_));
  if (ctx_) proj_context_destroy(static_cast<PJ_CONTEXT*>(ctx_));
}
CrsTransform::CrsTransform(CrsTransform&& o) noexcept : ctx_(o.ctx_), pj_(o.pj_) {
  o.ctx_ = o.pj_ = nullptr;
}
CrsTransform& CrsTransform::operator=(CrsTransform&& o) noexcept {
  std::swap(ctx_, o.ctx_);
  std::swap(pj_, o.pj_);
  return *this;
}

std::unique_ptr<CrsTransform> CrsTransform::create(const std::string& from, const std::string& to,
                                                   std::string* error, bool allow_ballpark) {
  for (const std::string* crs : {&from, &to})
    if (std::string why = crs_text_problem(*crs); !why.empty()) {
      if (error) *error = "CRS '" + *crs + "' is not accepted: " + why;
      return nullptr;
    }
  std::unique_ptr<CrsTransform> t(new CrsTransform);
  PJ_CONTEXT* ctx = offline_proj_context();
  t->ctx_ = ctx;
  PJ* src = proj_create(ctx, from.c_str());
  PJ* dst = proj_create(ctx, to.c_str());
  const char* no_ballpark[] = {"ALLOW_BALLPARK=NO", nullptr};
  PJ* raw = src && dst ? proj_create_crs_to_crs_from_pj(ctx, src, dst, nullptr,
                                                        allow_ballpark ? nullptr : no_ballpark)
                       : nullptr;
  if (src) proj_destroy(src);
  if (dst) proj_destroy(dst);
  if (!raw) {
    const int e = proj_context_errno(ctx);
    if (error)
      *error = "no transformation from " + from + " to " + to +
               (e ? std::string(" (") + proj_context_errno_string(ctx, e) + ")" : "");
    return nullptr;
  }
  PJ* norm = proj_normalize_for_visualization(ctx, raw);
  proj_destroy(raw);
  if (!norm) {
    if (error) *error = "cannot normalise the axis order of " + from + " -> " + to;
    return nullptr;
  }
  t->pj_ = norm;
  return t;
}

bool CrsTransform::apply(std::vector<std::array<double, 3>>& xyz, std::string* error) const {
  PJ* pj = static_cast<PJ*>(pj_);
  for (auto& p : xyz) {
    PJ_COORD c = proj_coord(p[0], p[1], p[2], 0);
    PJ_COORD r = proj_trans(pj, PJ_FWD, c);
    if (!std::isfinite(r.xyz.x) || !std::isfinite(r.xyz.y) || !std::isfinite(r.xyz.z) ||
        r.xyz.x == HUGE_VAL) {
      if (error)
        *error = "PROJ cannot transform the point (" + std::to_string(p[0]) + ", " +
                 std::to_string(p[1]) + ")";
      return false;
    }
    p = {r.xyz.x, r.xyz.y, r.xyz.z};
  }
  return true;
}

}  // namespace r3dm
