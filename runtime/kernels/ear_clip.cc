#include "runtime/kernels/ear_clip.h"

#include <algorithm>
#include <cmath>

namespace r3dm {
namespace {

constexpr size_t kSlots = kMaxEarPolygon + 1;
static_assert(kSlots <= 64, "one bit per slot");
uint64_t bit(size_t i) { return uint64_t(1) << i; }

// The polygon as a ring of slots: slot order is position order (clipping an ear unlinks its
// slot, the others keep theirs), each slot with its position and coordinates.
struct Ring {
  double min_height;
  std::array<uint32_t, kSlots> poly;
  std::array<double, kSlots> px, py;
  std::array<uint8_t, kSlots> prv{}, nxt{};
  // Lengths, each computed once (edge_len is symmetric to the bit): el[i] of the polygon's edge
  // (i, nxt[i]), and diag[i] of ear i's diagonal, which becomes an edge when it is clipped.
  std::array<double, kSlots> el, diag;
  // Each ear's shape, kept up to date: removing an ear changes only its two neighbours'. And
  // whether an ear is known to be clear: an ear whose triangle is unchanged stays clear as the
  // polygon loses vertices, so only a clipped ear's neighbours are looked at again.
  std::array<double, kSlots> q;
  uint64_t known_clear = 0;
  size_t n, head = 0;  // live slots; the first of them, the ring from it in position order

  Ring(const std::vector<P2>& at, const uint32_t* first, size_t count, double mh)
      : min_height(mh), n(count) {
    for (size_t k = 0; k < n; ++k) {
      poly[k] = first[k], px[k] = at[first[k]][0], py[k] = at[first[k]][1];
      prv[k] = uint8_t(k == 0 ? n - 1 : k - 1), nxt[k] = uint8_t(k + 1 == n ? 0 : k + 1);
    }
    for (size_t i = 0; i < n; ++i) el[i] = edge_len(pt(i), pt(nxt[i]));
    for (size_t i = 0; i < n; ++i) q[i] = ear(i);
  }
  P2 pt(size_t k) const { return {px[k], py[k]}; }
  // The ear's shape (lower is better), or NaN when it is thinner than min_height.
  double shape(size_t a, size_t b, size_t c, double la, double lb, double lc) const {
    const double area2 = orient2(pt(a), pt(b), pt(c));
    if (!(area2 >= min_height * std::max({la, lb, lc}))) return std::nan("");  // (NaN too)
    return -area2 / (la * la + lb * lb + lc * lc);
  }
  double ear(size_t i) {
    diag[i] = edge_len(pt(nxt[i]), pt(prv[i]));
    return shape(prv[i], i, nxt[i], el[prv[i]], el[i], diag[i]);
  }
  // No other polygon vertex inside ear i or within min_height of it: the others, the live slots
  // from nxt[nxt[i]] round to prv[prv[i]]. (Each vertex's three tests are all made, without
  // branches: the same answer as stopping at the first that decides.)
  bool clear(size_t i) const {
    const size_t ia = prv[i], ic = nxt[i];
    const P2 a = pt(ia), b = pt(i), c = pt(ic);
    const double tab = -min_height * el[ia], tbc = -min_height * el[i], tca = -min_height * diag[i];
    for (size_t k = nxt[ic]; k != ia; k = nxt[k]) {
      const P2 p = pt(k);
      // (Bitwise on purpose: all three tests, no branches; as ints, which clang wants said.)
      if (!(int(orient2(a, b, p) <= tab) | int(orient2(b, c, p) <= tbc) |
            int(orient2(c, a, p) <= tca)))
        return false;
    }
    return true;
  }
  // The best clear ear: the first clear one in (shape, position) order; kSlots when none is.
  size_t best_clear() {
    uint64_t tried = 0;
    for (;;) {
      size_t best = kSlots;
      double least = 0;  // q[best]
      for (size_t k = 0, i = head; k < n; ++k, i = nxt[i])
        if ((int(!(tried & bit(i))) & int(!std::isnan(q[i]))) && (best == kSlots || q[i] < least))
          best = i, least = q[i];
      if (best == kSlots) return kSlots;
      tried |= bit(best);
      if (!(known_clear & bit(best)) && clear(best)) known_clear |= bit(best);
      if (known_clear & bit(best)) return best;
    }
  }
  void clip(size_t i, std::vector<PTri>& out) {
    const size_t a = prv[i], c = nxt[i];
    out.push_back({poly[a], poly[i], poly[c]});
    el[a] = diag[i];  // the ear's diagonal is the new edge
    nxt[a] = uint8_t(c), prv[c] = uint8_t(a), --n;
    if (i == head) head = c;
    q[a] = ear(a), q[c] = ear(c);
    known_clear &= ~(bit(a) | bit(c));
  }
};

}  // namespace

bool clip_ears(const std::vector<P2>& at, const uint32_t* first, size_t count, double min_height,
               std::vector<PTri>& out) {
  Ring r(at, first, count, min_height);
  while (r.n > 3) {
    const size_t pick = r.best_clear();
    if (pick == kSlots) return false;
    r.clip(pick, out);
  }
  // The last ear, as the loop would list it: (p2, p0, p1) with p0 < p1 < p2 the live slots.
  const size_t p0 = r.head, p1 = r.nxt[p0], p2 = r.nxt[p1];
  if (std::isnan(r.shape(p2, p0, p1, r.el[p2], r.el[p0], r.el[p1]))) return false;
  out.push_back({r.poly[p2], r.poly[p0], r.poly[p1]});
  return true;
}

}  // namespace r3dm
