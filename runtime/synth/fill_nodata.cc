#include "runtime/synth/fill_nodata.h"

#include <gdal_alg.h>
#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace r3dm {

Result<size_t> gdal_fill_nodata(HeightGrid& g, double max_search) {
  const size_t n = size_t(g.width) * size_t(g.height);
  size_t missing = 0;
  for (float v : g.z) missing += std::isnan(v);
  if (missing == n) return Status::error("the height grid holds no valid sample");
  if (missing == 0) return size_t(0);
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) return Status::error("GDAL has no MEM driver");
  std::unique_ptr<GDALDataset> zs(mem->Create("", g.width, g.height, 1, GDT_Float32, nullptr));
  std::unique_ptr<GDALDataset> ms(mem->Create("", g.width, g.height, 1, GDT_Byte, nullptr));
  if (!zs || !ms) return Status::error("GDAL cannot allocate the nodata fill grid");
  std::vector<uint8_t> mask(n);
  for (size_t i = 0; i < n; ++i) mask[i] = std::isnan(g.z[i]) ? 0 : 255;
  GDALRasterBand* zb = zs->GetRasterBand(1);
  GDALRasterBand* mb = ms->GetRasterBand(1);
  if (zb->RasterIO(GF_Write, 0, 0, g.width, g.height, g.z.data(), g.width, g.height, GDT_Float32, 0,
                   0) != CE_None ||
      mb->RasterIO(GF_Write, 0, 0, g.width, g.height, mask.data(), g.width, g.height, GDT_Byte, 0,
                   0) != CE_None)
    return Status::error("GDAL cannot fill the nodata grid");
  const double search = std::min(max_search, double(std::max(g.width, g.height)));
  if (GDALFillNodata(zb, mb, search, 0, 2, nullptr, nullptr, nullptr) != CE_None)
    return Status::error(std::string("GDALFillNodata failed: ") + CPLGetLastErrorMsg());
  if (zb->RasterIO(GF_Read, 0, 0, g.width, g.height, g.z.data(), g.width, g.height, GDT_Float32, 0,
                   0) != CE_None)
    return Status::error("GDAL cannot read the filled grid back");
  // GDAL writes nodata cells it could not reach unchanged (NaN): finish with the ring fill.
  fill_nodata(g);
  return missing;
}

}  // namespace r3dm
