#pragma once
// The seed's texture atlas (thesis 2.8): the textures of several model Geometries of one tile
// packed into one image, so the tile draws them with one state set instead of several.
#include <osg/Geometry>
#include <osg/ref_ptr>
#include <vector>

namespace r3dm {

// Packs when it reduces state changes: Geometries whose only texture is a 2-D RGB(A) image on
// unit 0, whose texture coordinates stay within [0, 1] (no repeat), and whose state sets are
// otherwise equal, share one atlas texture and one StateSet; their texture coordinates are
// remapped to their rectangle. Images keep their pixels (2-pixel clamped borders against
// bleeding). Returns how many state sets fewer the Geometries use. Deterministic.
size_t pack_texture_atlas(std::vector<osg::ref_ptr<osg::Geometry>>& geoms, int max_size = 4096);

}  // namespace r3dm
