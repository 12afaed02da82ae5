#pragma once
// select: the finest tiles under an area, each with the file and transform of every level from
// finest to root (the seed's Fig. 3.4 list, computed, not clicked).
#include <string>
#include <utility>
#include <vector>

#include "compiler/diagnostics.h"
#include "runtime/dataset.h"
#include "runtime/plan.h"

namespace r3dm {

struct TileChain {
  TileKey leaf;
  std::vector<std::pair<std::string, std::string>> levels;  // (file, transform), finest first
};

// The area to select, in dataset coordinates: a bbox (4 numbers), or a footprint file (.wkt text
// or GeoJSON), either in `crs` ("" = the dataset's horizontal CRS; GeoJSON carries its own).
bool selection_area(const std::vector<double>& bbox, const std::string& footprint_file,
                    const std::string& crs, const DatasetInfo& info, std::vector<PlanPolygon>& area,
                    Diagnostics& diags);

// Existing finest tiles that overlap the area, sorted by key.
std::vector<TileChain> select_tiles(const Dataset& ds, const std::vector<PlanPolygon>& area);

std::string chains_text(const std::vector<TileChain>& chains);
std::string chains_json(const std::vector<TileChain>& chains);

}  // namespace r3dm
