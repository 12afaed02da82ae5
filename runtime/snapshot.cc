#include "runtime/snapshot.h"

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/fsutil.h"
#include "runtime/safe_write.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

Status snapshot(const fs::path& dir, const SnapshotOptions& o, const fs::path& png) {
  if (const fs::path d = dataset_around(png); !d.empty())
    return Status::input_error(png.string() + ": inside the dataset " + d.string() + "; write pictures outside every dataset");
  auto ds = Dataset::open(dir);
  if (!ds.ok()) return ds.status();
  const DatasetInfo& info = ds->info;
  const int L = o.level < 0 ? info.grid.leaf_level : o.level;
  if (L < info.root_level || L > info.grid.leaf_level) return Status::error("level out of the dataset's range");
  std::array<double, 4> b = o.bbox;
  if (b == std::array<double, 4>{0, 0, 0, 0}) b = {info.extent.min[0], info.extent.min[1], info.extent.max[0], info.extent.max[1]};
  if (!(o.pixel > 0) || !(b[2] > b[0]) || !(b[3] > b[1])) return Status::error("empty snapshot area");
  const int w = int(std::ceil((b[2] - b[0]) / o.pixel)), h = int(std::ceil((b[3] - b[1]) / o.pixel));
  if (double(w) * h > 64e6) return Status::error("snapshot too large; use a coarser --pixel or a smaller --bbox");
  std::vector<double> z(size_t(w) * size_t(h), NAN);
  // Rasterize every transform of the level that overlaps the area.
  const TileKey a = info.grid.key_at(L, b[0], b[1]), c = info.grid.key_at(L, b[2], b[3]);
  for (int64_t ty = a.y; ty <= c.y; ++ty)
    for (int64_t tx = a.x; tx <= c.x; ++tx) {
      const TileKey k{L, tx, ty};
      auto n = read_node(ds->file(info.file_key(k)));
      if (!n.ok()) continue;
      auto ts = find_transforms(n->get());
      auto it = ts.find(k.name());
      if (it == ts.end()) continue;
      auto m = read_tile_mesh(*it->second);
      if (!m.ok()) continue;
      for (size_t t = 0; t + 2 < m->indices.size(); t += 3) {
        double px[3], py[3], pz[3];
        for (int i = 0; i < 3; ++i) {
          const size_t v = m->indices[t + size_t(i)];
          px[i] = (m->anchor[0] + m->xyz[3 * v] - b[0]) / o.pixel;
          py[i] = (b[3] - (m->anchor[1] + m->xyz[3 * v + 1])) / o.pixel;  // row 0 at the top (north)
          pz[i] = m->anchor[2] + m->xyz[3 * v + 2];
        }
        const int x0 = std::max(0, int(std::floor(std::min({px[0], px[1], px[2]})))), x1 = std::min(w - 1, int(std::ceil(std::max({px[0], px[1], px[2]}))));
        const int y0 = std::max(0, int(std::floor(std::min({py[0], py[1], py[2]})))), y1 = std::min(h - 1, int(std::ceil(std::max({py[0], py[1], py[2]}))));
        const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
        if (area == 0) continue;
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const double qx = x + 0.5, qy = y + 0.5;
            const double w0 = ((px[1] - qx) * (py[2] - qy) - (py[1] - qy) * (px[2] - qx)) / area;
            const double w1 = ((px[2] - qx) * (py[0] - qy) - (py[2] - qy) * (px[0] - qx)) / area;
            const double w2 = 1 - w0 - w1;
            if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
            z[size_t(y) * size_t(w) + size_t(x)] = w0 * pz[0] + w1 * pz[1] + w2 * pz[2];
          }
      }
    }
  // Colours follow the dataset's height range, so before/after pictures compare directly.
  const double lo = info.extent.min[2], hi = info.extent.max[2];
  std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3, 255);
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, w - 1), y = std::clamp(y, 0, h - 1);
    return z[size_t(y) * size_t(w) + size_t(x)];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = at(x, y);
      if (std::isnan(v)) continue;
      double gx = (at(x + 1, y) - at(x - 1, y)) / (2 * o.pixel), gy = (at(x, y - 1) - at(x, y + 1)) / (2 * o.pixel);
      if (std::isnan(gx)) gx = 0;
      if (std::isnan(gy)) gy = 0;
      gx *= o.z_exaggeration, gy *= o.z_exaggeration;
      const double shade = std::max(0.0, (gx * 0.5 - gy * 0.5 + std::sqrt(0.5)) / std::sqrt(gx * gx + gy * gy + 1));
      const double t = (v - lo) / std::max(1e-9, hi - lo);
      const double base[3] = {0.35 + 0.5 * t, 0.55 + 0.3 * t, 0.3 + 0.55 * t};
      for (int k = 0; k < 3; ++k)
        rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(k)] = uint8_t(std::clamp(255.0 * base[k] * (0.3 + 0.8 * shade), 0.0, 255.0));
    }
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* pngd = GetGDALDriverManager()->GetDriverByName("PNG");
  if (!mem || !pngd) return Status::error("GDAL lacks the MEM or PNG driver");
  std::unique_ptr<GDALDataset> m(mem->Create("", w, h, 3, GDT_Byte, nullptr));
  int bands[3] = {1, 2, 3};
  if (m->RasterIO(GF_Write, 0, 0, w, h, rgb.data(), w, h, GDT_Byte, 3, bands, 3, w * 3, 1, nullptr) != CE_None)
    return Status::error("cannot fill the image");
  // Encoded in memory, then written new and renamed (safe_write.h): never into an existing file.
  const char* opts[] = {"WORLDFILE=NO", nullptr};
  const std::string mem_name = "/vsimem/r3dm-snapshot-" + std::to_string(reinterpret_cast<uintptr_t>(&rgb)) + ".png";
  std::unique_ptr<GDALDataset> out(pngd->CreateCopy(mem_name.c_str(), m.get(), FALSE, const_cast<char**>(opts), nullptr, nullptr));
  if (!out) return Status::error(png.string() + ": cannot encode PNG");
  out.reset();  // flushes into the memory file
  vsi_l_offset size = 0;
  GByte* data = VSIGetMemFileBuffer(mem_name.c_str(), &size, FALSE);
  Status s = data ? write_file_atomic(png, std::string_view(reinterpret_cast<const char*>(data), size_t(size)))
                  : Status::error(png.string() + ": cannot encode PNG");
  VSIUnlink(mem_name.c_str());
  return s;
}

}  // namespace r3dm
