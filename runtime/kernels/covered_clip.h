#pragma once
// Boundaries a later edit hides (issue 13: all of a tile's edits as one arrangement). Inside the
// footprint of a later flatten that sets every height there to its target, whatever was there
// before (mode both), an earlier edit's boundary changes nothing of the final surface: it only
// adds vertices, one at every crossing with every other boundary, which the thinning must then
// take out again, and in a pile of nested, touching footprints (a city's corrections) the
// crossings of hidden edges were most of a tile's vertices and most of its build time.
#include <array>
#include <vector>

#include "runtime/kernels/height_ops.h"

namespace r3dm {

using ClipSegment = std::array<std::array<double, 2>, 2>;

// Whether `op` sets every height inside its footprint (weight 1) to its own target: a flatten of
// mode both. Offsets, and cut or fill flattens, keep what came before somewhere inside.
bool overwrites_inside(const HeightOp& op);

// For each edit i (in application order; ops[i] may be null for an edit with no operator, or one
// that must hide nothing), its segments less their parts inside the footprint of any later edit
// j > i that overwrites_inside: parts strictly inside it, farther than 1e-6 m from its rings at
// their quarter points (a part on or along the footprint's edge, or one a cut missed by rounding
// lets out of it, stays). A kept part keeps the segment's direction; parts shorter than 1e-9 m
// are dropped. The later
// edits' own boundaries are not clipped by them, so every visible edge, and every point where
// a visible edge meets a hidden one's kept part, is still inserted. Deterministic: the result
// depends on the segments and ops alone.
std::vector<std::vector<ClipSegment>> clip_covered(
    const std::vector<const std::vector<ClipSegment>*>& segments,
    const std::vector<const HeightOp*>& ops);

}  // namespace r3dm
