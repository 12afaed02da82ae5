#include "runtime/compare.h"

#include <algorithm>
#include <osg/MatrixTransform>
#include <set>

#include "runtime/dataset.h"
#include "runtime/exec/preview.h"
#include "runtime/exec/tile_work.h"
#include "runtime/json.h"
#include "runtime/sha256.h"
#include "runtime/snapshot.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

bool DatasetComparison::same() const {
  return std::all_of(levels.begin(), levels.end(), [](const LevelComparison& l) {
    return l.only_a == 0 && l.only_b == 0 && l.differ == 0;
  });
}

namespace {

// Regular files below `root` by relative path (symbolic links to files are followed, as the
// tools read them); the level is the first path component when it is a number.
std::map<std::string, fs::path> files_of(const fs::path& root) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (it->is_regular_file(ec))
      out[it->path().lexically_relative(root).generic_string()] = it->path();
  return out;
}

int level_of(const std::string& rel) {
  const size_t slash = rel.find('/');
  if (slash == std::string::npos || slash == 0) return -1;
  const std::string first = rel.substr(0, slash);
  if (!std::all_of(first.begin(), first.end(), ::isdigit) || first.size() > 3) return -1;
  return std::stoi(first);
}

bool same_bytes(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;  // a kept file is a hard link
  if (fs::file_size(a, ec) != fs::file_size(b, ec)) return false;
  return sha256_file(a) == sha256_file(b);
}

struct TileSide {
  WorldMesh terrain;
  size_t vertices = 0, triangles = 0;
};

// The transforms of one tile file: terrain (for dz) and every drawable (for counts).
std::map<TileKey, TileSide> tiles_in(const fs::path& file) {
  std::map<TileKey, TileSide> out;
  auto n = read_node(file);
  if (!n.ok()) return out;
  for (const auto& [name, t] : find_transforms(n->get())) {
    auto key = TileKey::parse(name);
    if (!key) continue;
    TileSide s;
    if (auto m = read_tile_mesh(*t); m.ok()) s.terrain = exec::load_work(*m).mesh;
    std::vector<double> xyz;
    std::vector<uint32_t> tri;
    collect_triangles(*t, xyz, tri);
    s.vertices = xyz.size() / 3, s.triangles = tri.size() / 3;
    out[*key] = std::move(s);
  }
  return out;
}

// A differing tile file: its transforms compared side by side, each counted at its own level
// (finest-level transforms live in their parent's file).
void compare_tiles(std::map<int, LevelComparison>& levels, const fs::path* a, const fs::path* b,
                   const DatasetInfo& info) {
  const auto ta = a ? tiles_in(*a) : std::map<TileKey, TileSide>{};
  const auto tb = b ? tiles_in(*b) : std::map<TileKey, TileSide>{};
  std::set<TileKey> keys;
  for (const auto& [k, s] : ta) keys.insert(k);
  for (const auto& [k, s] : tb) keys.insert(k);
  for (const TileKey& k : keys) {
    TileDifference d;
    d.key = k;
    const auto ia = ta.find(k), ib = tb.find(k);
    d.in_a = ia != ta.end(), d.in_b = ib != tb.end();
    if (d.in_a) d.vertices_a = ia->second.vertices, d.triangles_a = ia->second.triangles;
    if (d.in_b) d.vertices_b = ib->second.vertices, d.triangles_b = ib->second.triangles;
    if (d.in_a && d.in_b) {
      const double step = info.grid.tile_size(k.level) / std::max(1, info.grid_cells);
      d.max_abs_dz = exec::measure_ground({{k, ia->second.terrain}}, {{k, ib->second.terrain}},
                                          info.grid, step)
                         .max_abs_dz;
      // Same terrain, same drawables: this transform did not change inside a changed file.
      if (d.max_abs_dz == 0 && d.vertices_a == d.vertices_b && d.triangles_a == d.triangles_b &&
          ia->second.terrain.z == ib->second.terrain.z)
        continue;
    }
    LevelComparison& l = levels[k.level];
    l.level = k.level;
    l.vertices_a += d.vertices_a, l.vertices_b += d.vertices_b;
    l.triangles_a += d.triangles_a, l.triangles_b += d.triangles_b;
    l.max_abs_dz = std::max(l.max_abs_dz, d.max_abs_dz);
    l.tiles.push_back(d);
  }
}

bool is_tile_file(const std::string& rel, const DatasetInfo& info) {
  return rel.size() > info.format.size() + 1 &&
         rel.compare(rel.size() - info.format.size() - 1, std::string::npos, "." + info.format) ==
             0;
}

}  // namespace

Result<DatasetComparison> compare_datasets(const fs::path& a, const fs::path& b) {
  auto da = Dataset::open(a);
  if (!da.ok()) return da.status();
  auto db = Dataset::open(b);
  if (!db.ok()) return db.status();
  DatasetComparison c;
  c.a = a.string(), c.b = b.string();
  const auto fa = files_of(a), fb = files_of(b);
  std::map<int, LevelComparison> levels;
  std::set<std::string> all;
  for (const auto& [rel, p] : fa) all.insert(rel);
  for (const auto& [rel, p] : fb) all.insert(rel);
  for (const std::string& rel : all) {
    LevelComparison& l = levels[level_of(rel)];
    l.level = level_of(rel);
    const auto ia = fa.find(rel), ib = fb.find(rel);
    const fs::path* pa = ia == fa.end() ? nullptr : &ia->second;
    const fs::path* pb = ib == fb.end() ? nullptr : &ib->second;
    l.files_a += pa ? 1 : 0, l.files_b += pb ? 1 : 0;
    if (pa && pb && same_bytes(*pa, *pb)) continue;
    (pa && pb ? l.differ : pa ? l.only_a : l.only_b)++;
    l.differing_files.push_back(rel);
    if (l.level >= 0 && is_tile_file(rel, db->info)) compare_tiles(levels, pa, pb, db->info);
  }
  for (auto& [lv, l] : levels) {
    std::sort(l.tiles.begin(), l.tiles.end(),
              [](const TileDifference& x, const TileDifference& y) { return x.key < y.key; });
    c.levels.push_back(std::move(l));
  }
  return c;
}

std::string comparison_text(const DatasetComparison& c) {
  std::string s = "compare " + c.a + " -> " + c.b + "\n";
  for (const LevelComparison& l : c.levels) {
    s += (l.level < 0 ? std::string("other files") : "level " + std::to_string(l.level)) + ": " +
         std::to_string(l.files_a) + " -> " + std::to_string(l.files_b) + " files, " +
         std::to_string(l.differ) + " differ, " + std::to_string(l.only_a) + " only in A, " +
         std::to_string(l.only_b) + " only in B";
    if (l.level >= 0)
      s += "; " + std::to_string(l.tiles.size()) + " tiles differ (vertices " +
           std::to_string(l.vertices_a) + " -> " + std::to_string(l.vertices_b) + ", triangles " +
           std::to_string(l.triangles_a) + " -> " + std::to_string(l.triangles_b) +
           "), largest |dz| " + format_fixed(l.max_abs_dz, 3) + " m";
    s += "\n";
    for (const TileDifference& t : l.tiles)
      s += "  " + t.key.name() + (t.in_a ? "" : " (only in B)") + (t.in_b ? "" : " (only in A)") +
           ": vertices " + std::to_string(t.vertices_a) + " -> " + std::to_string(t.vertices_b) +
           ", triangles " + std::to_string(t.triangles_a) + " -> " + std::to_string(t.triangles_b) +
           ", |dz| <= " + format_fixed(t.max_abs_dz, 3) + " m\n";
  }
  return s + (c.same() ? "the datasets are identical\n" : "");
}

std::string comparison_json(const DatasetComparison& c) {
  JsonWriter j;
  j.begin_object().key("a").value(c.a).key("b").value(c.b).key("same").value(c.same());
  j.key("levels").begin_array();
  for (const LevelComparison& l : c.levels) {
    j.begin_object().key("level");
    l.level < 0 ? j.null() : j.value(l.level);
    j.key("files_a").value(l.files_a).key("files_b").value(l.files_b);
    j.key("differ").value(l.differ).key("only_a").value(l.only_a).key("only_b").value(l.only_b);
    j.key("differing_files").begin_array();
    for (const std::string& f : l.differing_files) j.value(f);
    j.end_array();
    j.key("vertices_a").value(l.vertices_a).key("vertices_b").value(l.vertices_b);
    j.key("triangles_a").value(l.triangles_a).key("triangles_b").value(l.triangles_b);
    j.key("max_abs_dz").value(l.max_abs_dz, 4).key("tiles").begin_array();
    for (const TileDifference& t : l.tiles) {
      j.begin_object()
          .key("tile")
          .value(t.key.name())
          .key("in_a")
          .value(t.in_a)
          .key("in_b")
          .value(t.in_b);
      j.key("vertices_a").value(t.vertices_a).key("vertices_b").value(t.vertices_b);
      j.key("triangles_a").value(t.triangles_a).key("triangles_b").value(t.triangles_b);
      j.key("max_abs_dz").value(t.max_abs_dz, 4).end_object();
    }
    j.end_array().end_object();
  }
  j.end_array().end_object();
  return j.str() + "\n";
}

}  // namespace r3dm
