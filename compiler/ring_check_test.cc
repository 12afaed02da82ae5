#include "compiler/ring_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm {
namespace {

// A star-shaped ring of n vertices: simple, far from convex.
Ring wavy_ring(size_t n) {
  Ring r;
  for (size_t i = 0; i < n; ++i) {
    const double t = 2 * M_PI * double(i) / double(n);
    const double radius = 1000 * (1 + 0.2 * std::sin(37 * t));
    r.push_back({536000 + radius * std::cos(t), 6474000 + radius * std::sin(t)});
  }
  return r;
}

TEST(RingCheck, SimpleRingOfAHundredThousandVerticesHasNoCrossing) {
  EXPECT_FALSE(ring_crossing(wavy_ring(100000)).found);
}

TEST(RingCheck, CombOfAHundredThousandVerticesIsSimpleUntilAToothPokesOut) {
  Ring comb;
  for (int k = 0; k < 25000; ++k)
    for (const Point2& p :
         {Point2{2.0 * k, 0}, Point2{2.0 * k, 10}, Point2{2.0 * k + 1, 10}, Point2{2.0 * k + 1, 0}})
      comb.push_back(p);
  comb.push_back({comb.back()[0], -5});
  comb.push_back({0, -5});
  EXPECT_FALSE(ring_crossing(comb).found);
  comb[4 * 12345 + 2][0] += 1.5;  // the top right corner of one tooth pokes into the next
  const RingCrossing c = ring_crossing(comb);
  ASSERT_TRUE(c.found);
  ASSERT_TRUE(c.has_edges);
  const size_t n = comb.size();
  EXPECT_TRUE(segments_intersect(comb[c.a], comb[(c.a + 1) % n], comb[c.b], comb[(c.b + 1) % n]));
}

TEST(RingCheck, FindsTheCrossingEdgesInAHundredThousandVertices) {
  Ring r = wavy_ring(100000);
  // Vertex 50000 thrown across the ring: its two edges cross the far side.
  r[50000] = {536000 + 1500, 6474000};
  const RingCrossing c = ring_crossing(r);
  ASSERT_TRUE(c.found);
  ASSERT_TRUE(c.has_edges);
  EXPECT_TRUE(c.a == 49999 || c.a == 50000 || c.b == 49999 || c.b == 50000) << c.a << " " << c.b;
  const size_t n = r.size();
  EXPECT_TRUE(segments_intersect(r[c.a], r[(c.a + 1) % n], r[c.b], r[(c.b + 1) % n]));
}

TEST(RingCheck, BowTieAndTouchingVertex) {
  const RingCrossing bow = ring_crossing({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  ASSERT_TRUE(bow.found && bow.has_edges);
  EXPECT_EQ(bow.a, 0u);
  EXPECT_EQ(bow.b, 2u);
  // A ring that comes back to touch one of its own vertices.
  EXPECT_TRUE(ring_crossing({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}).found);
  EXPECT_FALSE(ring_crossing({{0, 0}, {4, 0}, {4, 4}, {0, 4}}).found);
}

TEST(RingCheck, RingsMeet) {
  const Ring outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_FALSE(rings_meet(outer, {{2, 2}, {4, 2}, {4, 4}}));
  EXPECT_TRUE(rings_meet(outer, {{8, 2}, {12, 2}, {12, 4}}));
  EXPECT_TRUE(rings_meet(outer, {{10, 2}, {8, 2}, {8, 4}}));  // touching counts
}

// Holes as OGC validity (and QGIS, GEOS) allow them: touching the shell or each other at a
// point is fine; sharing a line or overlapping is not.
TEST(RingCheck, HolesMayTouchAtAPoint) {
  const Ring outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(relate_rings(outer, {{2, 2}, {4, 2}, {4, 4}}), RingRelation::kInside);
  EXPECT_EQ(relate_rings(outer, {{10, 5}, {8, 4}, {8, 6}}), RingRelation::kInside);    // a point
  EXPECT_EQ(relate_rings(outer, {{10, 2}, {10, 4}, {8, 3}}), RingRelation::kOverlap);  // a line
  EXPECT_EQ(relate_rings(outer, {{8, 2}, {12, 2}, {12, 4}}), RingRelation::kOverlap);
  const Ring h1 = {{2, 2}, {4, 2}, {4, 4}, {2, 4}};
  EXPECT_EQ(relate_rings(h1, {{4, 4}, {6, 4}, {6, 6}}), RingRelation::kApart);    // a corner
  EXPECT_EQ(relate_rings(h1, {{4, 2}, {6, 2}, {4, 4}}), RingRelation::kOverlap);  // an edge
  EXPECT_EQ(relate_rings(h1, {{3, 3}, {6, 3}, {6, 6}}), RingRelation::kOverlap);
  EXPECT_EQ(relate_rings(h1, {{6, 6}, {7, 6}, {7, 7}}), RingRelation::kApart);
}

}  // namespace
}  // namespace r3dm
