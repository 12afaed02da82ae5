#pragma once
// CRS questions the front end asks of PROJ.
#include <string>

namespace r3dm {

struct CrsInfo {
  bool ok = false;
  bool geographic = false;    // horizontal part in degrees
  bool has_vertical = false;  // a compound CRS with a vertical part, or geographic 3-D
  std::string vertical_name;  // the vertical part's name ("ellipsoidal" for geographic 3-D)
  std::string name;           // PROJ's name for it
  std::string error;          // when !ok
  bool refused = false;       // !ok because crs_text_problem refused the text (error says why)
};

// Asks PROJ whether `text` (EPSG:3006+5613, WKT, PROJ string, ...) names a CRS. Text that
// crs_text_problem (runtime/crs_check.h) refuses never reaches PROJ: !ok with refused set.
CrsInfo describe_crs(const std::string& text);

// Whether `text` is an authority code ("EPSG:5613"), not WKT or a PROJ string.
bool is_crs_code(const std::string& text);

// The dataset's whole CRS from its descriptor's hcs and vcs: "EPSG:3006+EPSG:5613" where both
// are codes, else the WKT of their compound (a converted hcs or vcs is WKT, which "+" cannot
// join); hcs alone when vcs is empty, or when the two do not make a compound CRS.
std::string compound_crs(const std::string& hcs, const std::string& vcs);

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
  // nullptr and a message when PROJ has no transformation between them, or when either text is
  // refused by crs_text_problem (PROJ would open the files it names).
  // With allow_ballpark = false, fails unless PROJ has a real transformation (e.g. the geoid
  // grid between two vertical datums) rather than a "ballpark" one that ignores the shift.
  static std::unique_ptr<CrsTransform> create(const std::string& from, const std::string& to,
                                              std::string* error, bool allow_ballpark = true);
  // Transforms points in place; false (with a message) if any point fails.
  bool apply(std::vector<std::array<double, 3>>& xyz, std::string* error) const;

 private:
  CrsTransform() = default;
  void* ctx_ = nullptr;
  void* pj_ = nullptr;
};

}  // namespace r3dm
