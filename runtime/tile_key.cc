#include "runtime/tile_key.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

namespace r3dm {

namespace {
int64_t floor_div2(int64_t v) { return v >= 0 ? v / 2 : -((-v + 1) / 2); }
}  // namespace

TileKey TileKey::parent() const { return {level - 1, floor_div2(x), floor_div2(y)}; }

TileKey TileKey::child(int i) const { return {level + 1, 2 * x + (i & 1), 2 * y + ((i >> 1) & 1)}; }

TileKey TileKey::ancestor(int coarser_level) const {
  TileKey k = *this;
  while (k.level > coarser_level) k = k.parent();
  return k;
}

int TileKey::child_index() const {
  return int(x - 2 * floor_div2(x)) + 2 * int(y - 2 * floor_div2(y));
}

std::string TileKey::name() const {
  return "map_" + std::to_string(level) + "_" + std::to_string(x) + "_" + std::to_string(y);
}

std::optional<TileKey> TileKey::parse(std::string_view s) {
  if (auto slash = s.find_last_of('/'); slash != std::string_view::npos) s.remove_prefix(slash + 1);
  if (auto dot = s.find('.'); dot != std::string_view::npos) s = s.substr(0, dot);
  if (!s.starts_with("map_")) return std::nullopt;
  s.remove_prefix(4);
  int64_t parts[3];
  for (int i = 0; i < 3; ++i) {
    const char* end = s.data() + s.size();
    auto [p, ec] = std::from_chars(s.data(), end, parts[i]);
    if (ec != std::errc() || p == s.data()) return std::nullopt;
    s.remove_prefix(size_t(p - s.data()));
    if (i < 2) {
      if (s.empty() || s[0] != '_') return std::nullopt;
      s.remove_prefix(1);
    }
  }
  if (!s.empty() || parts[0] < 0 || parts[0] > 40) return std::nullopt;
  return TileKey{int(parts[0]), parts[1], parts[2]};
}

std::optional<TileKey> TileKey::find_in(std::string_view s, int level) {
  const std::string prefix = "map_" + std::to_string(level) + "_";
  for (size_t at = s.find(prefix); at != std::string_view::npos; at = s.find(prefix, at + 1)) {
    // Take "map_L_X_Y" and stop before whatever the exporter appended.
    size_t end = at + prefix.size();
    int parts = 0;
    while (parts < 2 && end < s.size()) {
      const size_t start = end;
      if (s[end] == '-') ++end;
      while (end < s.size() && std::isdigit(static_cast<unsigned char>(s[end]))) ++end;
      if (end == start || (s[start] == '-' && end == start + 1)) break;
      ++parts;
      if (parts < 2) {
        if (end >= s.size() || s[end] != '_') break;
        ++end;
      }
    }
    if (parts == 2)
      if (auto k = parse(s.substr(at, end - at)); k && k->level == level) return k;
  }
  return std::nullopt;
}

double TileGrid::tile_size(int level) const { return std::ldexp(leaf_size, leaf_level - level); }

TileKey TileGrid::key_at(int level, double x, double y) const {
  const double s = tile_size(level);
  return {level, int64_t(std::floor((x - origin_x) / s)), int64_t(std::floor((y - origin_y) / s))};
}

}  // namespace r3dm
