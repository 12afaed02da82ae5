#pragma once
// Footprints: inline polygons, WKT, or GeoJSON features (as drawn in QGIS), checked ring by
// ring and normalised (outer rings counter-clockwise, holes clockwise, no closing point).
#include "compiler/keys.h"
#include "compiler/manifest.h"
#include "compiler/syntax.h"
#include "compiler/validate_context.h"
#include "runtime/kernels/geom2.h"

namespace r3dm {

// The keys of a footprint table.
const TableDecl& footprint_decl();

// Reads a type-checked footprint table. Reports every problem at its position; returns false
// if any was an error.
bool read_footprint(const SNode& table, ValidateContext& ctx, Footprint& out);

// Ring geometry used by the checks and by later stages.
double signed_area(const Ring& r);
// The footprint's outer rings' points in its CRS: where it is on the ground.
GroundPoints footprint_ground(const Footprint& fp);
// point_in_ring: runtime/kernels/geom2.h.

}  // namespace r3dm
