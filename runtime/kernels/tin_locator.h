#pragma once
// Point location in a TIN: a uniform 2-D grid of triangle buckets over the mesh's xy bounds.
// Measured against OSG's KdTree line intersector in bench/ (the reason this exists).
#include <cstdint>
#include <optional>
#include <vector>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

class TinLocator {
 public:
  // xyz: 3 doubles per vertex (any common frame); indices: triangles. Keeps references: the
  // arrays must outlive the locator.
  TinLocator(const std::vector<double>& xyz, const std::vector<uint32_t>& indices);
  // Height of the surface at (x, y) by barycentric interpolation in the triangle containing
  // it (points on an edge go to the lowest-numbered containing triangle); nullopt outside.
  std::optional<double> height(double x, double y) const;
  // The containing triangle's index (into indices / 3), or -1.
  int64_t locate(double x, double y) const;

 private:
  const std::vector<double>& xyz_;
  const std::vector<uint32_t>& idx_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> start_, items_;  // CSR buckets
};

// A WorldMesh's surface for height queries: its own copy of the arrays a TinLocator refers to,
// so it can neither move nor be copied.
class MeshSurface {
 public:
  explicit MeshSurface(const WorldMesh& m);
  MeshSurface(const MeshSurface&) = delete;
  MeshSurface& operator=(const MeshSurface&) = delete;
  std::optional<double> height(double x, double y) const { return at_.height(x, y); }

 private:
  static std::vector<double> xyz_of(const WorldMesh& m);
  std::vector<double> xyz_;
  std::vector<uint32_t> tri_;
  TinLocator at_;  // after the arrays it refers to
};

}  // namespace r3dm
