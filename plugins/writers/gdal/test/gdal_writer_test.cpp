// Tests of the gdal writer (issue 18): what GDAL's own programs (gdalinfo,
// gdallocationinfo, ogrinfo) read back from the GeoTIFFs and the GeoPackage
// it writes: CRS, nodata, compression, placement, values, geometry, fields.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "../../../../core/test/test_util.hpp"
#include "../../../../core/test/tool_test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/merge.hpp"

namespace fs = std::filesystem;
using cmd::test::sh;
using namespace cmd;

namespace {

// A town in zone II: buildings (one with a courtyard), a contour with z, a
// point with z, an elevation grid with one nodata cell, hazard maps.
Dataset town() {
    Dataset d;
    d.meta.crs_epsg = 6670;
    auto& b = d.shape("buildings", GeometryType::Polygon);
    Feature h;
    h.cls = "building";
    h.parts = {{{10, 10}, {30, 10}, {30, 30}, {10, 30}}, {{15, 15}, {15, 25}, {25, 25}, {25, 15}}};
    h.attributes = {{"building_id", std::int64_t(1)}, {"height", 12.5}, {"type", std::string("solid")},
                    {"name", std::string("美術館")}, {"floors", std::monostate{}}};
    b.features.push_back(h);
    auto& c = d.shape("contours", GeometryType::Polyline);
    Feature k;
    k.cls = "contour";
    k.parts = {{{0, 40, 2}, {50, 41, 2}, {100, 40, 2}}};
    k.attributes["z"] = 2.0;
    c.features.push_back(k);
    auto& p = d.shape("elevation_points", GeometryType::Point);
    Feature q;
    q.cls = "spot_height";
    q.parts = {{{50, 50, 3.5}}};
    q.attributes["z"] = 3.5;
    p.features.push_back(q);
    GridLayer e("elevation", GridSpec{0, 0, 5, 5, 20, 12});
    for (std::size_t j = 0; j < 12; ++j)
        for (std::size_t i = 0; i < 20; ++i) e.at(i, j) = float(-2.0 + 0.1 * double(j) + 0.01 * double(i));
    e.at(0, 0) = e.nodata;
    d.grids["elevation"] = e;
    for (const char* n : {"max_depth", "max_speed", "arrival_time"}) {
        GridLayer g(n, GridSpec{0, 0, 5, 5, 20, 12}, 0.0f);
        g.at(3, 4) = 1.25f;
        d.grids[n] = g;
    }
    return d;
}

struct GdalWriter : ::testing::Test {
    TempDir t;
    fs::path in = t / "town.cmd.h5", out = t / "gis";
    void SetUp() override { write_cmd_file(town(), in); }
    test::Run convert(const std::string& extra = "") {
        return sh(test::cmdconvert() + " --from cmd --to gdal --input " + in.string() + " --output " + out.string() + " " + extra,
                  t.path());
    }
};

}  // namespace

TEST_F(GdalWriter, GridsAreGeoTiffsWithCrsNodataAndCompression) {
    auto r = convert();
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* n : {"elevation", "max_depth", "max_speed", "arrival_time"}) EXPECT_TRUE(fs::exists(out / (std::string(n) + ".tif"))) << n;
    auto g = sh("gdalinfo " + (out / "elevation.tif").string(), t.path());
    ASSERT_EQ(g.code, 0) << g.err;
    EXPECT_NE(g.out.find("Driver: GTiff"), std::string::npos);
    EXPECT_NE(g.out.find("Size is 20, 12"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Origin = (0.000000000000000,60.000000000000000)"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Pixel Size = (5.000000000000000,-5.000000000000000)"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("JGD2011 / Japan Plane Rectangular CS II"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("ID[\"EPSG\",6670]"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("NoData Value=-9999"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("COMPRESSION=DEFLATE"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Type=Float32"), std::string::npos) << g.out;
    // Pixel (col 3, row 0) is the northern row j = 11: -2 + 1.1 + 0.03.
    auto p = sh("gdallocationinfo -valonly " + (out / "elevation.tif").string() + " 3 0", t.path());
    EXPECT_NEAR(std::stod(p.out), -0.87, 1e-6) << p.out;
    auto q = sh("gdallocationinfo -valonly " + (out / "elevation.tif").string() + " 0 11", t.path());
    EXPECT_NEAR(std::stod(q.out), -9999, 1e-6) << q.out;
    auto m = sh("gdallocationinfo -valonly -geoloc " + (out / "max_depth.tif").string() + " 17.5 22.5", t.path());
    EXPECT_NEAR(std::stod(m.out), 1.25, 1e-6) << m.out;
    auto n = sh("gdalinfo " + (out / "max_depth.tif").string(), t.path());
    EXPECT_NE(n.out.find("Description = max_depth"), std::string::npos) << n.out;
}

TEST_F(GdalWriter, ShapeLayersAreOneGeoPackage) {
    ASSERT_EQ(convert().code, 0);
    const std::string gpkg = (out / "layers.gpkg").string();
    auto i = sh("ogrinfo -ro -so " + gpkg, t.path());
    ASSERT_EQ(i.code, 0) << i.err;
    EXPECT_NE(i.out.find("buildings (Polygon)"), std::string::npos) << i.out;
    EXPECT_NE(i.out.find("contours (3D Line String)"), std::string::npos) << i.out;
    EXPECT_NE(i.out.find("elevation_points (3D Point)"), std::string::npos) << i.out;
    auto b = sh("ogrinfo -ro -so " + gpkg + " buildings", t.path());
    EXPECT_NE(b.out.find("Feature Count: 1"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("Japan Plane Rectangular CS II"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("height: Real"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("building_id: Integer64"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("name: String"), std::string::npos) << b.out;
    auto a = sh("ogrinfo -ro -q -sql \"SELECT ST_Area(geom) AS a, name FROM buildings\" " + gpkg, t.path());
    EXPECT_NE(a.out.find("a (Real) = 300"), std::string::npos) << a.out << a.err;  // 20 x 20 less the 10 x 10 courtyard
    EXPECT_NE(a.out.find("name (String) = 美術館"), std::string::npos) << a.out;
    auto z = sh("ogrinfo -ro -q " + gpkg + " elevation_points", t.path());
    EXPECT_NE(z.out.find("POINT Z (50 50 3.5)"), std::string::npos) << z.out;
}

TEST_F(GdalWriter, ReadBackByTheGdalReaderCellForCell) {
    ASSERT_EQ(convert("--gdal.layers elevation --gdal.compress LZW").code, 0);
    EXPECT_FALSE(fs::exists(out / "max_depth.tif"));
    EXPECT_FALSE(fs::exists(out / "layers.gpkg"));
    const fs::path back = t / "back.cmd.h5";
    auto r = sh(test::cmdconvert() + " --from gdal --input " + (out / "elevation.tif").string() + " --to cmd --output " + back.string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    const Dataset a = town(), b = read_cmd_file(back);
    EXPECT_EQ(b.meta.crs_epsg, 6670);
    EXPECT_EQ(b.grids.at("elevation").spec, a.grids.at("elevation").spec);
    EXPECT_EQ(b.grids.at("elevation").values, a.grids.at("elevation").values);
}

TEST_F(GdalWriter, FgdDemToGeoTiffOpensWithTheZoneAndNodata) {
    const fs::path dem = fs::path(std::getenv("CMDHUB_SOURCE_DIR")) / "plugins/readers/fgd/test/data/FG-GML-5238-74-00-DEM5A-20161001.xml";
    auto r = sh(test::cmdconvert() + " --from fgd --to gdal --input " + dem.string() + " --output " + out.string() + " --crs EPSG:6676",
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    auto g = sh("gdalinfo -stats " + (out / "elevation.tif").string(), t.path());
    EXPECT_NE(g.out.find("JGD2011 / Japan Plane Rectangular CS VIII"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("NoData Value=-9999"), std::string::npos) << g.out;
    // The same grid through cmd: GDAL reads back exactly what the reader made.
    ASSERT_EQ(sh(test::cmdconvert() + " --from fgd --to cmd --input " + dem.string() + " --output " + (t / "d.h5").string() +
                     " --crs EPSG:6676",
                 t.path()).code, 0);
    const Dataset d = read_cmd_file(t / "d.h5");
    std::size_t valid = 0;
    for (float v : d.grids.at("elevation").values) valid += v != -9999.0f;
    char pct[32];
    std::snprintf(pct, sizeof pct, "STATISTICS_VALID_PERCENT=%.4g", 100.0 * double(valid) / double(d.grids.at("elevation").values.size()));
    EXPECT_NE(g.out.find(pct), std::string::npos) << pct << "\n" << g.out;
    EXPECT_TRUE(fs::exists(out / "elevation_source.tif"));
}

TEST_F(GdalWriter, BadOptionsAndOutputsGiveOneLineAndNothingWritten) {
    auto a = convert("--gdal.layers nonesuch");
    EXPECT_NE(a.code, 0);
    EXPECT_TRUE(test::one_line(a.err)) << a.err;
    EXPECT_NE(a.err.find("no layer 'nonesuch'"), std::string::npos) << a.err;
    auto b = convert("--gdal.compress JPEG");
    EXPECT_NE(b.code, 0);
    EXPECT_TRUE(test::one_line(b.err)) << b.err;
    EXPECT_FALSE(fs::exists(out));
    std::ofstream(out) << "a file";
    auto c = convert();
    EXPECT_NE(c.code, 0);
    EXPECT_TRUE(test::one_line(c.err)) << c.err;
    EXPECT_NE(c.err.find("exists and is not a folder"), std::string::npos) << c.err;
    auto h = sh(test::cmdconvert() + " --help-plugin gdal", t.path());
    for (const char* o : {"--gdal.layers", "--gdal.compress", "--gdal.vector-file"}) EXPECT_NE(h.out.find(o), std::string::npos) << o;
    auto l = sh(test::cmdconvert() + " --list-plugins", t.path());
    EXPECT_TRUE(std::regex_search(l.out, std::regex("writer +gdal +1\\.0 +/.*libcmd_writer_gdal\\.so"))) << l.out;
}
