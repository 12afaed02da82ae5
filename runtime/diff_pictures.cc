#include "runtime/diff_pictures.h"

#include <algorithm>
#include <cmath>

#include "runtime/fsutil.h"
#include "runtime/picture.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// One version's surface over the raster: the terrain of the tiles that meet it, then models.
void draw(HeightRaster& r, const exec::Surfaces& s, const TileGrid& g) {
  for (const auto& [k, m] : s.tiles) {
    if (g.max_x(k) < r.bbox[0] || g.min_x(k) > r.bbox[2] || g.max_y(k) < r.bbox[1] ||
        g.min_y(k) > r.bbox[3])
      continue;
    std::vector<double> xyz;
    xyz.reserve(m.size() * 3);
    for (size_t i = 0; i < m.size(); ++i) xyz.insert(xyz.end(), {m.x[i], m.y[i], m.z[i]});
    rasterize(r, xyz, m.tri);
  }
  rasterize(r, s.model_xyz, s.model_tri);
}

// The dz ramp's end: the largest |dz| rounded up to 1, 2 or 5 times a power of ten.
double nice_range(const HeightRaster& a, const HeightRaster& b) {
  double m = 0;
  for (size_t i = 0; i < a.z.size(); ++i)
    if (!std::isnan(a.z[i]) && !std::isnan(b.z[i])) m = std::max(m, std::fabs(b.z[i] - a.z[i]));
  if (m < 0.1) return 0.1;
  const double p = std::pow(10, std::floor(std::log10(m))), f = m / p;
  const double e = 1 + 1e-6;  // 2.0000001 is a 2 m range, not 5
  return (f <= e ? 1 : f <= 2 * e ? 2 : f <= 5 * e ? 5 : 10) * p;
}

}  // namespace

Result<EditPictures> write_edit_pictures(const exec::Preview& preview, const Plan& old_plan,
                                         const Plan& new_plan, const std::string& id,
                                         const fs::path& dir, const std::array<double, 2>& zrange) {
  if (const fs::path d = dataset_around(dir / "x.png"); !d.empty())
    return Status::input_error(dir.string() + ": inside the dataset " + d.string() +
                               "; write pictures outside every dataset");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::error("cannot make " + dir.string() + ": " + ec.message());
  std::array<double, 4> box = exec::edit_box(&old_plan, &new_plan, id);
  if (box[0] > box[2]) return Status::input_error(id + ": no area to draw");
  box = {box[0] - kPictureMargin, box[1] - kPictureMargin, box[2] + kPictureMargin,
         box[3] + kPictureMargin};
  // About 800 pixels across, never finer than a quarter of the dataset's sample spacing.
  const double pixel = std::max(exec::sample_step(new_plan.info) / 4,
                                std::max(box[2] - box[0], box[3] - box[1]) / 800);
  auto before = HeightRaster::over(box, pixel);
  if (!before.ok()) return before.status();
  HeightRaster after = *before;
  draw(*before, preview.before, old_plan.info.grid);
  draw(after, preview.after, new_plan.info.grid);
  EditPictures out{id + "-before.png", id + "-after.png", id + "-dz.png",
                   nice_range(*before, after)};
  const std::string& crs = new_plan.info.hcs;
  if (Status s =
          write_picture(dir / out.before, hillshade(*before, zrange[0], zrange[1]), *before, crs);
      !s.ok())
    return s;
  if (Status s = write_picture(dir / out.after, hillshade(after, zrange[0], zrange[1]), after, crs);
      !s.ok())
    return s;
  if (Status s = write_picture(dir / out.dz, dz_picture(*before, after, out.dz_range), after, crs);
      !s.ok())
    return s;
  return out;
}

}  // namespace r3dm
