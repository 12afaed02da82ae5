#pragma once
// The resolver's working state and the steps every edit kind resolves with (compiler/edits/
// <kind>.cc calls them from resolve_edit): coordinates and heights into the dataset's CRS,
// influence boxes, the affected tiles of every level, height rules on the finest terrain.
// Internal to the compiler: the public contract is compiler/resolve.h.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "compiler/crs.h"
#include "compiler/dataset_view.h"
#include "compiler/diagnostics.h"
#include "compiler/manifest.h"
#include "runtime/dataset.h"
#include "runtime/model_io.h"
#include "runtime/plan.h"

namespace r3dm {

struct Resolver {
  const Manifest& m;
  const Dataset& ds;
  Diagnostics& diags;
  DatasetView view;
  double sample_spacing = 1.0;  // of the finest level's terrain grid
  std::map<std::string, std::unique_ptr<CrsTransform>> to_dataset;  // 2-D, by source CRS
  // Other transformations made once (PROJ takes milliseconds for each): by (from, to, ballpark).
  std::map<std::tuple<std::string, std::string, bool>, std::unique_ptr<CrsTransform>> transforms;
  std::vector<Loc> locs;  // per plan edit

  Resolver(const Manifest& manifest, const Dataset& dataset, Diagnostics& d);

  // "file:line:col" of a manifest location, as plans name an edit's source.
  static std::string loc_text(const Loc& l);
  // Files osgDB opens for a model or patch stay in the manifest's folder unless allowed.
  ModelReadOptions model_options() const;
  // Manifest (or footprint) CRS -> the dataset's horizontal CRS; nullptr after an error.
  const CrsTransform* horizontal(const std::string& from, const Loc& at);
  // A footprint's polygons in dataset coordinates, outer rings counter-clockwise, holes
  // clockwise. False after an error.
  bool transform_polygons(const Footprint& fp, std::vector<PlanPolygon>& out, const Loc& at);
  // An absolute height from the manifest into the dataset's vertical CRS at a position, (x, y)
  // in the manifest's CRS, or in the dataset's with `dataset_xy` (a resolved footprint's).
  std::optional<double> absolute_height(double x, double y, double z, const Loc& at,
                                        bool dataset_xy = false);
  // e.bbox: the polygons' box grown by `reach`.
  static void influence(PlanEdit& e, double reach);
  // e.tiles_per_level: the existing tiles the polygons (grown by `reach`) touch, from the finest
  // level up to `coarsest`. An error when no finest tile exists under the footprint, a warning
  // when some do not. `what` names the edit in messages ("edit", "model"); `hint`, where it is
  // on the ground, adds a note when swapped axes would put it inside.
  bool tiles(PlanEdit& e, double reach, int coarsest, const Loc& at, const char* what = "edit",
             const GroundPoints* hint = nullptr);
  // A flatten's target from its rule: a value, a statistic of the finest terrain inside, or the
  // least-squares plane along the boundary. False after an error.
  bool target(const PlanEdit& e, FlattenOp& op, HeightRule rule, double value, const Loc& at);
  // The start of a footprint edit: id, source, polygons in dataset coordinates, bbox grown by
  // the reach of a boundary with `blend` (boundary_reach: the blend band's or the wall's outer
  // edge) and the tiles of every level (with the swapped-axes hint). False after an error.
  bool footprint_edit(const Edit& ed, const Footprint& fp, double blend, PlanEdit& e);
  // Appends a resolved edit.
  void add(PlanEdit e, const Loc& at, std::vector<PlanEdit>& out);
  // Warnings for conflicting overlaps: two edits setting the same ground to different heights;
  // an object standing on ground that a later edit moves.
  void overlaps(const std::vector<PlanEdit>& edits);

 private:
  std::string dataset_crs() const;
  // `transforms`' entry, made on first use; nullptr when PROJ has none.
  const CrsTransform* transform(const std::string& from, const std::string& to, bool ballpark);
  std::string outside_hint(const GroundPoints& g);
  bool sample_terrain(const PlanEdit& e, HeightRule rule, std::vector<std::array<double, 3>>& s);
};

}  // namespace r3dm
