#include "runtime/ops/op_util.h"

#include <cstdio>

#include "runtime/json.h"
#include "runtime/sha256.h"

namespace r3dm::ops {

void write_polygons(JsonWriter& j, const std::vector<PlanPolygon>& ps) {
  auto ring = [&](const std::vector<PlanPoint>& r) {
    j.begin_array();
    for (const PlanPoint& q : r) j.begin_array().value(q[0], 4).value(q[1], 4).end_array();
    j.end_array();
  };
  j.begin_array();
  for (const PlanPolygon& p : ps) {
    j.begin_object();
    j.key("outer");
    ring(p.outer);
    j.key("holes").begin_array();
    for (const auto& h : p.holes) ring(h);
    j.end_array();
    j.end_object();
  }
  j.end_array();
}

std::string file_field(const std::string& path, bool for_hash) {
  return for_hash && !path.empty() ? "sha256:" + sha256_file(path) : path;
}

std::string f2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::vector<std::vector<std::array<double, 2>>> rings_of(const std::vector<PlanPolygon>& ps) {
  std::vector<std::vector<std::array<double, 2>>> r;
  for (const PlanPolygon& p : ps) {
    r.push_back(p.outer);
    for (const auto& h : p.holes) r.push_back(h);
  }
  return r;
}

}  // namespace r3dm::ops
