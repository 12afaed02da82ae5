#pragma once
// CRS for people: a code and a name, never raw WKT.
#include <string>

namespace r3dm {

// "EPSG:2994 (NAD83(HARN) / Oregon GIC Lambert (ft))" for anything PROJ reads (an EPSG code,
// WKT, a PROJ string, a compound "EPSG:3006+5613" as "EPSG:3006+5613 (SWEREF99 TM + RH2000
// height)"). A CRS without an authority code is its name alone; WKT that names an identified
// CRS gets that CRS's code. Text PROJ cannot read is returned shortened to 60 characters.
std::string crs_display_name(const std::string& crs);

}  // namespace r3dm
