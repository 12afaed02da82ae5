#include "runtime/crs_check.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

TEST(CrsCheck, CodesWktAndPlainProjStringsPass) {
  for (const char* ok :
       {"EPSG:3006", "EPSG:3006+5613", "EPSG:3006+EPSG:5613", "OGC:CRS84", "epsg:4326",
        "IGNF:LAMB93", "EPSG:99999999", "urn:ogc:def:crs:EPSG::3006",
        "+proj=tmerc +lon_0=15 +k=0.9996 +x_0=500000 +ellps=GRS80 +units=m +no_defs",
        "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
        "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]",
        "{\"type\": \"GeographicCRS\", \"name\": \"WGS 84\"}", ""})
    EXPECT_EQ(crs_text_problem(ok), "") << ok;
}

TEST(CrsCheck, AnythingThatCanNameAFileIsRefused) {
  for (const char* bad : {
           "+proj=tmerc +lon_0=15 +ellps=GRS80 +nadgrids=/tmp/x/fifo.bin +units=m",
           "+proj=longlat +ellps=GRS80 +geoidgrids=egm.gtx",
           "+init=/etc/passwd:foo",
           "proj=longlat init=epsg:4326",
           "+proj=vgridshift +grids=x.tif",
           "/tmp/x/crs.wkt",
           "crs.wkt",
           "https://127.0.0.1:1/x",
           "WGS 99",
           "DICT:/etc/passwd,foo",
           "NOSUCHAUTHORITY:123",
           "EPSG:3006+../../x",
           "BOUNDCRS[SOURCECRS[...],ABRIDGEDTRANSFORMATION[\"x\",METHOD[\"NTv2\"],"
           "PARAMETERFILE[\"Latitude and longitude difference file\",\"/tmp/fifo\"]]]",
           "PROJCS[\"x\",EXTENSION[\"PROJ4\",\"+proj=tmerc +nadgrids=/tmp/fifo\"]]",
           "{\"type\": \"BoundCRS\", \"parameter_file\": \"/tmp/fifo\"}",
           "EPSG:3006\n+5613\x01",
       })
    EXPECT_NE(crs_text_problem(bad), "") << bad;
  EXPECT_NE(crs_text_problem("+proj=tmerc +nadgrids=/tmp/f").find("+nadgrids"), std::string::npos);
}

TEST(CrsCheck, EveryCrsMemberOfAGeoJsonIsChecked) {
  EXPECT_EQ(geojson_crs_problem("{\"type\":\"FeatureCollection\",\"features\":[]}"), "");
  EXPECT_EQ(geojson_crs_problem("{\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
                                "\"urn:ogc:def:crs:EPSG::3006\"}}}"),
            "");
  EXPECT_NE(geojson_crs_problem("{\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
                                "\"+proj=tmerc +nadgrids=/tmp/fifo\"}}}"),
            "");
  // GDAL reads a geometry's own crs too, and a linked one would be fetched.
  EXPECT_NE(geojson_crs_problem("{\"features\":[{\"geometry\":{\"crs\":{\"type\":\"name\","
                                "\"properties\":{\"name\":\"/tmp/fifo\"}}}}]}"),
            "");
  EXPECT_NE(geojson_crs_problem("{\"crs\":{\"type\":\"link\",\"properties\":{\"href\":"
                                "\"file:///tmp/x\"}}}"),
            "");
}

}  // namespace
}  // namespace r3dm
