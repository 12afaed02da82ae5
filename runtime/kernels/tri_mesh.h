#pragma once
// A WorldMesh with triangle adjacency, for local edits (edge and triangle splits) and walks;
// the building block of insert_boundaries (boundary_pass.h).
#include <array>
#include <cstdint>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/geom2.h"

namespace r3dm {

class TriMesh {
 public:
  struct Tri {
    std::array<uint32_t, 3> v;  // counter-clockwise
    std::array<int32_t, 3> n;   // n[k]: triangle across edge (v[k], v[k+1]); -1: mesh boundary
  };
  // Where a point lies in a triangle.
  struct Location {
    int32_t tri = -1;  // -1: outside the mesh
    int edge = -1;     // >= 0: within the snap distance of edge (v[edge], v[edge+1])
    int vertex = -1;   // >= 0: within the snap distance of v[vertex]
  };

  // Builds the adjacency of m's triangles (O(T log T)); m is edited in place.
  explicit TriMesh(WorldMesh& m);
  // Writes the triangles back into m.tri.
  void finish();

  P2 pt(uint32_t v) const { return {m_.x[v], m_.y[v]}; }
  const Tri& tri(int32_t t) const { return t_[size_t(t)]; }
  size_t triangles() const { return t_.size(); }
  size_t vertices() const { return m_.size(); }
  // Boundary edges as (triangle, edge index).
  std::vector<std::pair<int32_t, int>> boundary_edges() const;

  // Splits edge k of triangle t at parameter s from the edge's lexicographically smaller vertex
  // (both triangles at the edge, or one on the boundary); returns the new vertex.
  uint32_t split_edge(int32_t t, int k, double s);
  // The parameter split_edge takes for p's projection on edge k of t.
  double edge_param(int32_t t, int k, const P2& p) const;
  // Splits edge k of t at several parameters at once (sorted, in (0, 1), from the smaller
  // vertex as above): the triangle becomes a fan. Only for boundary edges. Returns the new
  // vertices in parameter order.
  std::vector<uint32_t> split_boundary_edge(int32_t t, int k, const std::vector<double>& s);
  // Splits triangle t at interior point p (barycentric z, u, v); returns the new vertex.
  uint32_t split_triangle(int32_t t, const P2& p);

  // Lawson flips around vertex p (just inserted): each edge opposite p whose other triangle's far
  // vertex lies inside the circumcircle is flipped, so p connects to its true neighbours instead
  // of through slivers to far corners. Only where the four corners' texture coordinates lie on
  // one affine map (a flip then cannot move the texture), where the flip moves the surface over
  // the quad by at most `max_dz` metres (the most is where the diagonals cross), and where both
  // triangles and the quad are strictly convex; never across the mesh's outline.
  // Deterministic; at most `limit` flips.
  void legalize(uint32_t p, double max_dz, int limit = 64);

  // Point location by a walk from the last triangle touched, with `snap` for vertices and edges;
  // falls back to a scan when the walk does not settle (never seen, but it must terminate).
  Location locate(const P2& p, double snap);
  // The triangles around vertex w, each with w's index in it.
  void incident(uint32_t w, std::vector<std::pair<int32_t, int>>& out) const;

 private:
  void set(int32_t t, const Tri& tr);
  int32_t add(const Tri& tr);
  void relink(int32_t t, int32_t from, int32_t to);
  Location classify(int32_t t, const P2& p, double snap) const;

  WorldMesh& m_;
  std::vector<Tri> t_;
  std::vector<int32_t> vt_;  // one triangle at each vertex
  int32_t last_ = 0;
  uint32_t turn_ = 0;  // rotates the first edge a walk step tests (remembering stochastic walk)
};

}  // namespace r3dm
