#pragma once
// CRS questions the front end asks of PROJ.
#include <string>

namespace r3dm {

struct CrsInfo {
  bool ok = false;
  bool geographic = false;   // horizontal part in degrees
  bool has_vertical = false; // a compound CRS with a vertical part
  std::string name;          // PROJ's name for it
  std::string error;         // when !ok
};

// Asks PROJ whether `text` (EPSG:3006+5613, WKT, PROJ string, ...) names a CRS.
CrsInfo describe_crs(const std::string& text);

}  // namespace r3dm

#include <array>
#include <memory>
#include <vector>

namespace r3dm {

// A PROJ transformation between two CRSs, in GIS axis order (x = easting or longitude,
// y = northing or latitude) whatever the CRSs' official axis order.
class CrsTransform {
 public:
  ~CrsTransform();
  CrsTransform(CrsTransform&&) noexcept;
  CrsTransform& operator=(CrsTransform&&) noexcept;
  // nullptr and a message when PROJ has no transformation between them.
  static std::unique_ptr<CrsTransform> create(const std::string& from, const std::string& to, std::string* error);
  // Transforms points in place; false (with a message) if any point fails.
  bool apply(std::vector<std::array<double, 3>>& xyz, std::string* error) const;

 private:
  CrsTransform() = default;
  void* ctx_ = nullptr;
  void* pj_ = nullptr;
};

}  // namespace r3dm
