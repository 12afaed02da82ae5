#pragma once
// The ground outline of a placed model: what its clear_footprint flattens.
#include <vector>

#include "runtime/model_pieces.h"
#include "runtime/plan.h"

namespace r3dm {

// The union of the model's triangles projected to the ground (x, y in dataset coordinates),
// grown by `margin` metres with mitred corners, on a 0.1 mm grid (robust overlay), with points
// closer than 1 cm to a straight line dropped. Holes (a courtyard) stay holes. Outer rings
// counter-clockwise, holes clockwise, largest polygon first. Triangles seen edge-on (walls) add
// nothing. Empty when the model has no triangle with an area seen from above.
std::vector<PlanPolygon> model_outline(const std::vector<ModelPiece>& pieces, double margin);

}  // namespace r3dm
