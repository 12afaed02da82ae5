#include "runtime/synth/synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/fsutil.h"
#include "runtime/kernels/height_grid.h"
#include "runtime/kernels/tin.h"
#include "runtime/output_dir.h"
#include "runtime/parallel.h"
#include "runtime/root_file.h"
#include "runtime/safe_write.h"
#include "runtime/synth/buildings.h"
#include "runtime/synth/fill_nodata.h"
#include "runtime/synth/height_source.h"
#include "runtime/synth/texture.h"
#include "runtime/tile_io.h"
#include "runtime/version.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

struct Level {
  int level = 0;
  std::set<TileKey> tiles;
  HeightGrid grid;
};

}  // namespace

Status check_synth_options(const SynthOptions& o) {
  if (o.out.empty()) return Status::error("--out is required");
  if (o.format != "osgb" && o.format != "ive")
    return Status::error("--format must be osgb or ive, not '" + o.format + "'");
  if (o.levels != 0 && (o.levels < 2 || o.levels > 12))
    return Status::error(
        "--levels must be between 2 and 12 (a leaf level and its file level at least)");
  if (o.leaf_level < 1 || o.leaf_level > 30) return Status::error("leaf level must be 1..30");
  if (!(o.leaf_size > 0) || !std::isfinite(o.leaf_size))
    return Status::error("leaf size must be positive");
  if (o.texture_size < 8 || o.texture_size > 4096 || (o.texture_size & (o.texture_size - 1)))
    return Status::error("--texture-size must be a power of two in 8..4096");
  if (o.grid_cells != 0 && (o.grid_cells < 2 || o.grid_cells > 1024))
    return Status::error("--grid-cells must be in 2..1024");
  if (!(o.tin_error > 0) || !std::isfinite(o.tin_error))
    return Status::error("--tin-error must be positive");
  if (o.buildings < 0 || o.buildings > 1000000)
    return Status::error("--buildings must be in 0..1000000");
  if (o.jobs < 1 || o.jobs > 256) return Status::error("-j must be in 1..256");
  if (o.extent) {
    const auto& e = *o.extent;
    for (double v : e)
      if (!std::isfinite(v)) return Status::error("--extent values must be finite");
    if (!(e[2] > e[0] && e[3] > e[1]))
      return Status::error("--extent needs xmin < xmax and ymin < ymax");
  }
  return {};
}

namespace {

// "x 1.0..2.0, y 3.0..4.0 m" and, for a source in another unit, the same in that unit.
std::string describe_extent(const std::array<double, 4>& e, const HeightSource& src) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "x %.1f..%.1f, y %.1f..%.1f m", e[0], e[2], e[1], e[3]);
  std::string s = buf;
  if (const double u = src.unit_to_metre(); u != 1.0) {
    std::snprintf(buf, sizeof buf, " (x %.1f..%.1f, y %.1f..%.1f %s, the raster's own unit)",
                  e[0] / u, e[2] / u, e[1] / u, e[3] / u, src.unit_name().c_str());
    s += buf;
  }
  return s;
}

// The (n+1)^2 samples of one tile from its level's grid.
std::vector<float> tile_samples(const HeightGrid& g, const TileKey& k, int n) {
  std::vector<float> z(size_t(n + 1) * size_t(n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      z[size_t(j) * size_t(n + 1) + size_t(i)] = g.at(k.x * n + i, k.y * n + j);
  return z;
}

struct Context {
  const SynthOptions* o = nullptr;
  DatasetInfo info;
  int n = 0;
  const HeightSource* source = nullptr;
  const OrthoSource* ortho = nullptr;
  double zmin = 0, zmax = 0;
  fs::path staging;
};

TileMesh make_mesh(const Context& c, const Level& lv, const TileKey& k) {
  const int n = c.n;
  const double s = c.info.grid.tile_size(k.level), d = s / n;
  const GridTin tin = build_grid_tin(tile_samples(lv.grid, k, n), n, c.info.tin_error * d);
  TileMesh m;
  m.key = k;
  m.anchor = {c.info.grid.center_x(k), c.info.grid.center_y(k), 0.0};
  // Local coordinates from the sample index alone, so neighbours agree bit for bit.
  auto local = [&](int i) { return i == n ? 0.5 * s : i * d - 0.5 * s; };
  const size_t nv = tin.vi.size();
  m.xyz.resize(nv * 3);
  m.uv.resize(nv * 2);
  for (size_t v = 0; v < nv; ++v) {
    const int i = tin.vi[v], j = tin.vj[v];
    m.xyz[3 * v] = float(local(i));
    m.xyz[3 * v + 1] = float(local(j));
    m.xyz[3 * v + 2] = lv.grid.at(k.x * n + i, k.y * n + j);
    m.uv[2 * v] = float(i) / float(n);
    m.uv[2 * v + 1] = float(j) / float(n);
  }
  m.indices = tin.triangles;
  m.texture_size = c.o->texture_size;
  m.rgb = make_texture(c.info.grid, k, m.texture_size,
                       TextureInputs{&lv.grid, c.source, c.ortho, c.zmin, c.zmax});
  return m;
}

DescriptorLevel level_entry(const DatasetInfo& info, const TileKey& k, const Box3& b,
                            std::string link) {
  DescriptorLevel e;
  e.name = k.name();
  e.translate = {info.grid.center_x(k), info.grid.center_y(k), 0.0};
  e.bbox = b;
  e.resolution = info.resolution(k.level);
  e.link = std::move(link);
  return e;
}

struct FileResult {
  Status status;
  Box3 own;  // local bounds of the file's own transform
  std::vector<std::pair<TileKey, Box3>> leaves;
  LevelStats own_stats, leaf_stats;
  double zlo = 0, zhi = 0;  // world z range of everything in the file
};

FileResult write_file(const Context& c, const std::vector<Level>& levels, const TileKey& k,
                      const std::map<TileKey, std::pair<double, double>>& child_z,
                      const std::map<TileKey, Box3>& child_boxes) {
  FileResult r;
  const DatasetInfo& info = c.info;
  const Level& lv = levels[size_t(info.grid.leaf_level - k.level)];
  TileMesh own = make_mesh(c, lv, k);
  r.own = own.bounds();
  r.own_stats = {1, 1, own.vertex_count(), own.indices.size() / 3};
  r.zlo = r.own.min[2];
  r.zhi = r.own.max[2];
  TileFileLayout layout;
  layout.key = k;
  layout.own = make_tile_transform(own);
  TileDescriptor d;
  d.model_link = k.name() + "." + info.format;
  d.version = info.software;
  d.date = c.o->date;
  d.hcs = info.hcs;
  d.vcs = info.vcs;
  d.name = k.name();
  d.translate = own.anchor;
  d.bbox = r.own;
  d.resolution = info.resolution(k.level);
  const bool file_of_leaves = k.level == info.grid.leaf_level - 1;
  for (int i = 0; i < 4; ++i) {
    const TileKey ch = k.child(i);
    if (file_of_leaves) {
      const Level& leaf = levels[0];
      if (!leaf.tiles.count(ch)) continue;
      TileMesh m = make_mesh(c, leaf, ch);
      const Box3 b = m.bounds();
      r.leaves.push_back({ch, b});
      r.leaf_stats.tiles += 1;
      r.leaf_stats.vertices += m.vertex_count();
      r.leaf_stats.triangles += m.indices.size() / 3;
      r.zlo = std::min(r.zlo, b.min[2]);
      r.zhi = std::max(r.zhi, b.max[2]);
      layout.leaves.push_back(make_tile_transform(m));
      d.children.push_back(level_entry(info, ch, b, d.model_link));
    } else {
      auto it = child_boxes.find(ch);
      if (it == child_boxes.end()) continue;
      const std::string rel = "../../" + info.file_path(ch);
      layout.child_files.push_back(rel);
      d.children.push_back(level_entry(info, ch, it->second, rel));
      const auto& zr = child_z.at(ch);
      r.zlo = std::min(r.zlo, zr.first);
      r.zhi = std::max(r.zhi, zr.second);
    }
  }
  const double s = info.grid.tile_size(k.level);
  layout.center = {own.anchor[0], own.anchor[1], 0.5 * (r.zlo + r.zhi)};
  layout.radius = 0.5 * std::sqrt(2 * s * s + (r.zhi - r.zlo) * (r.zhi - r.zlo));
  const fs::path file = c.staging / info.file_path(k);
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) {
    r.status = Status::error(file.parent_path().string() + ": cannot create: " + ec.message());
    return r;
  }
  r.status = write_node(*make_tile_file(layout), file);
  if (r.status.ok()) r.status = write_descriptor(c.staging / info.descriptor_path(k), d);
  return r;
}

}  // namespace

Result<SynthSummary> synth(const SynthOptions& given) {
  const auto t0 = std::chrono::steady_clock::now();
  // OUT as the operating system resolves it (a ".." after a symbolic link leaves the link's
  // target): every check below looks at the folder that is replaced.
  auto resolved = resolve_output_path(given.out);
  if (!resolved.ok()) return resolved.status();
  SynthOptions o = given;
  o.out = *resolved;
  if (Status s = check_synth_options(o); !s.ok()) return s;
  std::error_code ec;
  if (fs::exists(o.out, ec)) {
    if (!o.force)
      return Status::error(o.out.string() +
                           ": already exists; remove it, choose another --out, or pass --force");
    // --force replaces a dataset, never an arbitrary folder.
    if (!fs::exists(o.out / "dataset.xml", ec))
      return Status::error(
          o.out.string() +
          ": exists and is not an R3DM dataset (no dataset.xml); --force only replaces datasets");
  }

  std::unique_ptr<HeightSource> source;
  if (o.dem.empty()) {
    source = make_procedural_source(o.extent.value_or(kDemoExtent), o.seed);
  } else {
    auto r = open_raster_source(o.dem);
    if (!r.ok()) return r.status();
    source = std::move(*r);
  }
  std::array<double, 4> ext = source->extent();
  if (o.extent) {
    ext = {std::max(ext[0], (*o.extent)[0]), std::max(ext[1], (*o.extent)[1]),
           std::min(ext[2], (*o.extent)[2]), std::min(ext[3], (*o.extent)[3])};
    if (!(ext[2] > ext[0] && ext[3] > ext[1]))
      return Status::error("--extent (metres, in the dataset CRS) does not overlap the data of " +
                           (o.dem.empty() ? std::string("the procedural terrain") : o.dem) +
                           ", which covers " + describe_extent(source->extent(), *source));
  }
  std::vector<BuildingBlob> blobs;
  if (o.buildings > 0) {
    blobs = make_buildings(o.buildings, ext, o.seed);
    source = with_buildings(std::move(source), blobs, o.seed);
  }
  std::unique_ptr<OrthoSource> ortho;
  if (!o.ortho.empty()) {
    auto r = open_ortho_source(o.ortho, source->hcs());
    if (!r.ok()) return r.status();
    ortho = std::move(*r);
  }

  Context c;
  c.o = &o;
  c.source = source.get();
  c.ortho = ortho.get();
  DatasetInfo& info = c.info;
  info.software = std::string("r3dm-edit ") + version();
  info.hcs = source->hcs();
  info.vcs = source->vcs();
  info.grid = TileGrid{0.0, 0.0, o.leaf_level, o.leaf_size};
  info.format = o.format;
  info.texture_size = o.texture_size;
  info.tin_error = o.tin_error;
  c.n = o.grid_cells ? o.grid_cells
                     : std::clamp(int(std::lround(o.leaf_size / source->resolution())), 8, 256);
  info.grid_cells = c.n;
  const int n = c.n;
  const double s_leaf = o.leaf_size, d_leaf = s_leaf / n;

  // Leaf level: sample the source on the global node lattice of the tiles that touch the data.
  const int64_t kx0 = int64_t(std::floor(ext[0] / s_leaf)),
                ky0 = int64_t(std::floor(ext[1] / s_leaf));
  const int64_t kx1 = std::max(kx0, int64_t(std::ceil(ext[2] / s_leaf)) - 1);
  const int64_t ky1 = std::max(ky0, int64_t(std::ceil(ext[3] / s_leaf)) - 1);
  const int64_t W = (kx1 - kx0 + 1) * n + 1, H = (ky1 - ky0 + 1) * n + 1;
  if (W * H > (int64_t(1) << 31))
    return Status::error("extent too large for one synth run; split it with --extent");
  std::vector<Level> levels(1);
  Level& leaf = levels[0];
  leaf.level = o.leaf_level;
  leaf.grid.spacing = d_leaf;
  leaf.grid.i0 = kx0 * n;
  leaf.grid.j0 = ky0 * n;
  leaf.grid.width = int(W);
  leaf.grid.height = int(H);
  leaf.grid.z.assign(size_t(W) * size_t(H), NAN);
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 0; x < W; ++x) {
      const double wx = leaf.grid.x(leaf.grid.i0 + x), wy = leaf.grid.y(leaf.grid.j0 + y);
      if (wx < ext[0] || wx > ext[2] || wy < ext[1] || wy > ext[3]) continue;
      if (auto z = source->height(wx, wy))
        leaf.grid.z[size_t(y) * size_t(W) + size_t(x)] = float(*z);
    }
  for (int64_t ty = ky0; ty <= ky1; ++ty)
    for (int64_t tx = kx0; tx <= kx1; ++tx) {
      bool any = false;
      for (int j = 0; j <= n && !any; ++j)
        for (int i = 0; i <= n && !any; ++i)
          any = !std::isnan(leaf.grid.at(tx * n + i, ty * n + j));
      if (any) leaf.tiles.insert({o.leaf_level, tx, ty});
    }
  if (leaf.tiles.empty())
    return Status::error("no valid height inside the extent: nothing to synthesize");
  size_t samples = 0, missing = 0;  // over the n x n own samples of each existing leaf tile
  for (const TileKey& k : leaf.tiles)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ++samples, missing += std::isnan(leaf.grid.at(k.x * n + i, k.y * n + j));
  // Every nodata sample of an existing tile lies within n * sqrt(2) samples of a valid one of the
  // same tile, so a search of 2n reaches them all; beyond it (outside the tiles) the ring fill.
  if (auto filled = gdal_fill_nodata(leaf.grid, 2.0 * n); !filled.ok()) return filled.status();
  c.zmin = *std::min_element(leaf.grid.z.begin(), leaf.grid.z.end());
  c.zmax = *std::max_element(leaf.grid.z.begin(), leaf.grid.z.end());

  // Coarser levels: parents of existing tiles, filtered and decimated from the finer grid.
  int nlevels = o.levels;
  if (nlevels == 0) {
    nlevels = 2;
    while (nlevels < 10) {
      const int L = o.leaf_level - (nlevels - 1);
      const TileKey a = leaf.tiles.begin()->ancestor(L);
      int64_t xmin = a.x, xmax = a.x, ymin = a.y, ymax = a.y;
      for (const TileKey& k : leaf.tiles) {
        const TileKey p = k.ancestor(L);
        xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y),
        ymax = std::max(ymax, p.y);
      }
      if (xmax - xmin < 2 && ymax - ymin < 2) break;
      ++nlevels;
    }
  }
  if (o.leaf_level - (nlevels - 1) < 0) return Status::error("--levels exceeds the leaf level");
  info.root_level = o.leaf_level - (nlevels - 1);
  for (int L = o.leaf_level - 1; L >= info.root_level; --L) {
    const Level& fine = levels.back();
    Level lv;
    lv.level = L;
    for (const TileKey& k : fine.tiles) lv.tiles.insert(k.parent());
    int64_t x0 = INT64_MAX, y0 = INT64_MAX, x1 = INT64_MIN, y1 = INT64_MIN;
    for (const TileKey& k : lv.tiles)
      x0 = std::min(x0, k.x), y0 = std::min(y0, k.y), x1 = std::max(x1, k.x),
      y1 = std::max(y1, k.y);
    lv.grid = downsample(fine.grid, x0 * n, y0 * n, int((x1 - x0 + 1) * n + 1),
                         int((y1 - y0 + 1) * n + 1));
    if (auto filled = gdal_fill_nodata(lv.grid, 2.0 * n); !filled.ok()) return filled.status();
    levels.push_back(std::move(lv));
  }
  info.roots.assign(levels.back().tiles.begin(), levels.back().tiles.end());

  auto outdir = OutputDir::open(o.out, OutputDirOptions{});
  if (!outdir.ok()) return outdir.status();
  c.staging = (*outdir)->staging();

  SynthSummary sum;
  size_t total_files = 0, done_files = 0;
  for (size_t li = 1; li < levels.size(); ++li) total_files += levels[li].tiles.size();
  std::map<TileKey, Box3> boxes;                    // local bounds of every written tile
  std::map<TileKey, std::pair<double, double>> zr;  // world z range of each file's subtree
  std::mutex mu;
  Status failure;
  Box3 world;
  world.min = {1e300, 1e300, 1e300};
  world.max = {-1e300, -1e300, -1e300};
  // Finest file level first: a descriptor lists its children's boxes, known by then.
  for (size_t li = 1; li < levels.size() && failure.ok(); ++li) {
    std::vector<TileKey> keys(levels[li].tiles.begin(), levels[li].tiles.end());
    std::vector<FileResult> results(keys.size());
    parallel_for(keys.size(), o.jobs, [&](size_t i) {
      results[i] = write_file(c, levels, keys[i], zr, boxes);
      std::lock_guard<std::mutex> lock(mu);
      ++done_files;
      if (o.progress) o.progress("synth", done_files, total_files);
    });
    for (size_t i = 0; i < keys.size(); ++i) {  // merge in key order: deterministic
      FileResult& r = results[i];
      if (!r.status.ok()) {
        if (failure.ok()) failure = r.status;
        continue;
      }
      const TileKey& k = keys[i];
      boxes[k] = r.own;
      zr[k] = {r.zlo, r.zhi};
      LevelStats& ls = sum.levels[k.level];
      ls.tiles += 1, ls.files += 1, ls.vertices += r.own_stats.vertices,
          ls.triangles += r.own_stats.triangles;
      LevelStats& lf = sum.levels[info.grid.leaf_level];
      lf.tiles += r.leaf_stats.tiles, lf.vertices += r.leaf_stats.vertices,
          lf.triangles += r.leaf_stats.triangles;
      const double s = info.grid.tile_size(k.level);
      world.min = {std::min(world.min[0], info.grid.min_x(k)),
                   std::min(world.min[1], info.grid.min_y(k)), std::min(world.min[2], r.zlo)};
      world.max = {std::max(world.max[0], info.grid.min_x(k) + s),
                   std::max(world.max[1], info.grid.min_y(k) + s), std::max(world.max[2], r.zhi)};
    }
  }
  if (!failure.ok()) return failure;  // (the staging folder goes with `outdir`)
  info.extent = world;
  if (Status s = write_dataset_info(c.staging / "dataset.xml", info); !s.ok()) return s;
  if (Status s = write_root_file(c.staging, info); !s.ok()) return s;
  sum.bytes = tree_size(c.staging);
  if (Status s = (*outdir)->publish(o.force); !s.ok()) return s;
  sum.max_tin_error = info.tin_error * d_leaf;
  sum.hcs = info.hcs;
  sum.vcs = info.vcs;
  sum.source_crs = source->source_crs();
  if (!sum.source_crs.empty()) sum.source_unit = source->unit_name();
  sum.nodata_filled = samples ? double(missing) / double(samples) : 0;
  sum.extent = {world.min[0], world.min[1], world.min[2], world.max[0], world.max[1], world.max[2]};
  if (!blobs.empty()) {
    // Beside the dataset, never in it: a dataset holds only what docs/dataset-format.md lists.
    sum.buildings_geojson =
        o.buildings_geojson.empty()
            ? o.out.parent_path() / (o.out.filename().string() + "-buildings.geojson")
            : o.buildings_geojson;
    if (Status s = write_file_atomic(sum.buildings_geojson, buildings_geojson(blobs, info.hcs));
        !s.ok())
      return s;
    for (const BuildingBlob& b : blobs) sum.building_footprints.push_back(b.footprint());
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace r3dm
