#include "runtime/kernels/ear_clip.h"

#include <algorithm>
#include <cmath>

namespace r3dm {

bool clip_ears(const std::vector<P2>& at, const uint32_t* first, size_t count, double min_height,
               std::vector<PTri>& out) {
  // The polygon as a ring of slots (slot order is position order: clipping an ear unlinks its
  // slot, the others keep theirs), with their positions and coordinates.
  using Slots = std::array<uint8_t, kMaxEarPolygon + 1>;
  std::array<uint32_t, kMaxEarPolygon + 1> poly;
  std::array<double, kMaxEarPolygon + 1> px, py;
  Slots prv{}, nxt{};
  const size_t n0 = count;
  for (size_t k = 0; k < n0; ++k) {
    poly[k] = first[k], px[k] = at[first[k]][0], py[k] = at[first[k]][1];
    prv[k] = uint8_t(k == 0 ? n0 - 1 : k - 1), nxt[k] = uint8_t(k + 1 == n0 ? 0 : k + 1);
  }
  auto pt = [&](size_t k) { return P2{px[k], py[k]}; };
  // Lengths, each computed once (len is symmetric to the bit): el[i] of the polygon's edge
  // (i, nxt[i]), and diag[i] of ear i's diagonal, which becomes an edge when it is clipped.
  std::array<double, kMaxEarPolygon + 1> el, diag;
  for (size_t i = 0; i < n0; ++i) el[i] = edge_len(pt(i), pt(nxt[i]));
  // No other polygon vertex inside ear i or within min_height of it: the others, the live slots
  // from nxt[nxt[i]] round to prv[prv[i]]. (Each vertex's three tests are all made, without
  // branches: the same answer as stopping at the first that decides.)
  auto clear = [&](size_t i) {
    const size_t ia = prv[i], ic = nxt[i];
    const P2 a = pt(ia), b = pt(i), c = pt(ic);
    const double tab = -min_height * el[ia], tbc = -min_height * el[i], tca = -min_height * diag[i];
    for (size_t k = nxt[ic]; k != ia; k = nxt[k]) {
      const P2 q = pt(k);
      if (!((orient2(a, b, q) <= tab) | (orient2(b, c, q) <= tbc) | (orient2(c, a, q) <= tca)))
        return false;
    }
    return true;
  };
  // The ear's shape (lower is better), or NaN when it is thinner than min_height.
  auto shape = [&](size_t a, size_t b, size_t c, double la, double lb, double lc) {
    const double area2 = orient2(pt(a), pt(b), pt(c));
    if (!(area2 >= min_height * std::max({la, lb, lc}))) return std::nan("");  // (NaN too)
    return -area2 / (la * la + lb * lb + lc * lc);
  };
  // Each ear's shape, kept up to date: removing an ear changes only its two neighbours'. And
  // whether an ear is known to be clear: an ear whose triangle is unchanged stays clear as the
  // polygon loses vertices, so only a clipped ear's neighbours are looked at again.
  std::array<double, kMaxEarPolygon + 1> q;
  auto ear = [&](size_t i) {
    diag[i] = edge_len(pt(nxt[i]), pt(prv[i]));
    return shape(prv[i], i, nxt[i], el[prv[i]], el[i], diag[i]);
  };
  for (size_t i = 0; i < n0; ++i) q[i] = ear(i);
  static_assert(kMaxEarPolygon + 1 <= 64, "one bit per slot");
  auto bit = [](size_t i) { return uint64_t(1) << i; };
  uint64_t known_clear = 0;
  size_t head = 0;  // the first live slot: the ring from it is in position order
  for (size_t n = n0; n > 3; --n) {
    // The best clear ear: the first clear one in (shape, position) order.
    uint64_t tried = 0;
    size_t pick = n0;
    for (;;) {
      size_t best = n0;
      double least = 0;  // q[best]
      for (size_t k = 0, i = head; k < n; ++k, i = nxt[i])
        if (!(tried & bit(i)) & !std::isnan(q[i]) && (best == n0 || q[i] < least))
          best = i, least = q[i];
      if (best == n0) break;
      tried |= bit(best);
      if (!(known_clear & bit(best)) && clear(best)) known_clear |= bit(best);
      if (known_clear & bit(best)) {
        pick = best;
        break;
      }
    }
    if (pick == n0) return false;
    const size_t a = prv[pick], c = nxt[pick];
    out.push_back({poly[a], poly[pick], poly[c]});
    el[a] = diag[pick];  // the ear's diagonal is the new edge
    nxt[a] = uint8_t(c), prv[c] = uint8_t(a);
    if (pick == head) head = c;
    q[a] = ear(a), q[c] = ear(c);
    known_clear &= ~(bit(a) | bit(c));
  }
  // The last ear, as the loop would list it: (p2, p0, p1) with p0 < p1 < p2 the live slots.
  const size_t p0 = head, p1 = nxt[p0], p2 = nxt[p1];
  if (std::isnan(shape(p2, p0, p1, el[p2], el[p0], el[p1]))) return false;
  out.push_back({poly[p2], poly[p0], poly[p1]});
  return true;
}

}  // namespace r3dm
