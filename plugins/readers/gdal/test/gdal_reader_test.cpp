// Tests of the gdal reader (issue 18). Inputs are made here with GDAL's own
// tools (gdal_translate, ogr2ogr) from numbers written in the test, and
// checked against those numbers, against analytic fields, and against
// GDAL's command-line programs (gdaltransform, ogrinfo's SQLite ST_Area) —
// never against the reader's own output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "../../../../core/test/test_util.hpp"
#include "../../../../core/test/tool_test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "gdal_read.hpp"

namespace fs = std::filesystem;
using cmd::test::gdal_transform;
using cmd::test::sh;
using cmd::test::slurp;
namespace es = cmd::elevation_source;

namespace {

cmd::Dataset read_gdal(const std::vector<fs::path>& files, const std::vector<std::pair<std::string, std::string>>& opts,
                   nlohmann::json* report = nullptr) {
    return cmd::test::read_with("gdal", files, opts, report);
}

std::string read_error(const std::vector<fs::path>& files, std::vector<std::pair<std::string, std::string>> opts) {
    try {
        read_gdal(files, opts);
    } catch (const cmd::Error& e) {
        return e.what();
    }
    return {};
}

// An ESRI ASCII grid of z(col, row-from-north) made GeoTIFF by gdal_translate.
fs::path make_raster(const cmd::TempDir& t, const std::string& name, int nx, int ny, double x0, double y0, double d,
                     const std::string& srs, const std::function<double(int, int)>& z, const std::string& extra = "") {
    const fs::path asc = t / (name + ".asc"), tif = t / (name + ".tif");
    std::ofstream f(asc);
    f.precision(10);
    f << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << x0 << "\nyllcorner " << y0 << "\ncellsize " << d
      << "\nNODATA_value -9999\n";
    for (int r = 0; r < ny; ++r) {
        for (int c = 0; c < nx; ++c) f << (c ? " " : "") << z(c, r);
        f << "\n";
    }
    f.close();
    const auto r = sh("gdal_translate -q -a_srs " + srs + " " + extra + " " + asc.string() + " " + tif.string(), t.path());
    EXPECT_EQ(r.code, 0) << r.err;
    return tif;
}

}  // namespace

TEST(GdalRaster, ProjectedGeoTiffReadCellForCell) {
    cmd::TempDir t;
    // 7 x 5 cells of 5 m in zone VIII, a sea floor below 0 on the east, one nodata cell.
    const auto z = [](int c, int r) { return (c == 3 && r == 1) ? -9999.0 : 10.0 - 3.25 * c + 0.5 * r; };
    const fs::path tif = make_raster(t, "dem", 7, 5, 1000, -83000, 5, "EPSG:6676", z, "-co COMPRESS=DEFLATE");
    nlohmann::json rep;
    const cmd::Dataset ds = read_gdal({tif}, {}, &rep);
    EXPECT_EQ(ds.meta.crs_epsg, 6676);  // the raster's own CRS
    const auto& e = ds.grids.at("elevation");
    const auto& c = ds.grids.at(es::kLayer);
    EXPECT_EQ(e.spec, (cmd::GridSpec{1000, -83000, 5, 5, 7, 5}));
    for (int r = 0; r < 5; ++r)
        for (int col = 0; col < 7; ++col) {
            const std::size_t j = std::size_t(4 - r);  // rows from the north in the file, from the south in CMD
            if (z(col, r) == -9999) {
                EXPECT_TRUE(e.is_nodata(e.at(std::size_t(col), j)));
                EXPECT_EQ(c.at(std::size_t(col), j), es::NoData);
            } else {
                EXPECT_EQ(e.at(std::size_t(col), j), float(z(col, r)));  // negative values kept
                EXPECT_EQ(c.at(std::size_t(col), j), es::Data);
            }
        }
    EXPECT_NE(rep["gdal"]["raster"]["how"].get<std::string>().find("read as it is"), std::string::npos);
    // As bathymetry: code 4; as depths (positive down): negated.
    const cmd::Dataset b = read_gdal({tif}, {{"bathymetry", "true"}, {"positive-down", "true"}});
    EXPECT_EQ(b.grids.at(es::kLayer).at(0, 0), es::Bathymetry);
    EXPECT_EQ(b.grids.at("elevation").at(6, 4), -float(z(6, 0)));
    EXPECT_EQ(b.grids.at(es::kLayer).at(3, 3), es::NoData);
    // Building grids come with it (zero: no buildings), so --to particles takes it.
    EXPECT_EQ(ds.grids.at("building_height").spec, e.spec);
}

TEST(GdalRaster, GeographicRasterWarpedBilinearIsExactOnALinearField) {
    cmd::TempDir t;
    // 60 x 50 cells of 0.0002 deg (about 18 x 22 m) near 35.25 N 138.5 E, z linear in lon and lat.
    const double lon0 = 138.50, lat1 = 35.26, d = 0.0002;
    const auto field = [&](double lon, double lat) { return 100.0 + 20000.0 * (lon - lon0) - 15000.0 * (lat - lat1); };
    const fs::path tif = make_raster(t, "geo", 60, 50, lon0, lat1 - 50 * d, d, "EPSG:6668",
                                     [&](int c, int r) { return field(lon0 + (c + 0.5) * d, lat1 - (r + 0.5) * d); });
    // Exact reprojection (warp-error 0), then GDAL's approximation at the default 0.01 pixel: a position
    // error of 0.01 source pixel on a field of 4 m per pixel east and 3 m north is at most 0.05 m.
    for (const auto& [et, bound] : {std::pair<std::string, double>{"0", 2e-3}, {"0.01", 0.05}}) {
        const cmd::Dataset ds = read_gdal({tif}, {{"crs", "EPSG:6676"}, {"grid-spacing", "10"}, {"warp-error", et}});
        EXPECT_EQ(ds.meta.crs_epsg, 6676);
        const auto& e = ds.grids.at("elevation");
        EXPECT_EQ(e.spec.dx, 10.0);
        EXPECT_EQ(std::fmod(e.spec.x0, 10.0), 0.0);  // on multiples of the spacing (-tap)
        std::vector<std::pair<double, double>> centres;
        for (std::size_t j = 0; j < e.spec.ny; ++j)
            for (std::size_t i = 0; i < e.spec.nx; ++i) centres.emplace_back(e.spec.xc(i), e.spec.yc(j));
        const auto ll = gdal_transform(centres, "EPSG:6676", "EPSG:6668", t.path());
        std::size_t k = 0, checked = 0;
        double worst = 0;
        for (std::size_t j = 0; j < e.spec.ny; ++j)
            for (std::size_t i = 0; i < e.spec.nx; ++i, ++k) {
                const auto [lon, lat] = ll[k];
                // Inside the pixel centres by one pixel: all four neighbours exist.
                if (lon < lon0 + 1.5 * d || lon > lon0 + 58.5 * d || lat > lat1 - 1.5 * d || lat < lat1 - 48.5 * d) continue;
                ASSERT_FALSE(e.is_nodata(e.at(i, j))) << i << "," << j;
                worst = std::max(worst, std::abs(e.at(i, j) - field(lon, lat)));
                ++checked;
            }
        EXPECT_GT(checked, 700u);
        EXPECT_LT(worst, bound) << "warp-error " << et;  // exact: float32 of ~100 m, 1e-5 m
    }
}

TEST(GdalRaster, NetcdfThroughGdalsHdf5InTheProcessOfParallelHdf5) {
    // netCDF-4 is HDF5: GDAL's netCDF driver reads it with Debian's serial
    // HDF5 while cmdconvert and the cmd writer use the MPI one, in one process.
    cmd::TempDir t;
    const auto z = [](int c, int r) { return -30.0 + 1.5 * c - 0.25 * r; };
    const fs::path tif = make_raster(t, "b", 9, 6, 2000, -84000, 10, "EPSG:6676", z);
    const fs::path nc = t / "b.nc";
    auto tr = sh("gdal_translate -q -of netCDF -co FORMAT=NC4 " + tif.string() + " " + nc.string(), t.path());
    ASSERT_EQ(tr.code, 0) << tr.err;
    ASSERT_EQ(slurp(nc).substr(1, 3), "HDF");  // the HDF5 signature: \x89HDF
    const fs::path out = t / "b.cmd.h5";
    auto r = sh(cmd::test::cmdconvert() + " --from gdal --input " + nc.string() + " --to cmd --output " + out.string() +
                    " --crs EPSG:6676 --gdal.bathymetry",
                t.path());
    ASSERT_EQ(r.code, 0) << r.err << r.out;
    const cmd::Dataset d = cmd::read_cmd_file(out);
    const auto& e = d.grids.at("elevation");
    ASSERT_EQ(e.spec.nx, 9u);
    ASSERT_EQ(e.spec.ny, 6u);
    EXPECT_NEAR(e.spec.x0, 2000, 1e-6);
    for (int row = 0; row < 6; ++row)
        for (int c = 0; c < 9; ++c) EXPECT_EQ(e.at(std::size_t(c), std::size_t(5 - row)), float(z(c, row)));
    EXPECT_EQ(d.grids.at(es::kLayer).at(0, 0), es::Bathymetry);
}

namespace {

// Three buildings in latitude/longitude: one with a height, one with floors
// only, one of two polygons (one with a courtyard) and a height text "7 m".
const char* kBuildings = R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:OGC:1.3:CRS84"}},
"features":[
{"type":"Feature","properties":{"name":"a","height":12.5},"geometry":{"type":"Polygon","coordinates":[[[138.5050,35.2540],[138.5052,35.2540],[138.5052,35.2542],[138.5050,35.2542],[138.5050,35.2540]]]}},
{"type":"Feature","properties":{"name":"b","floors":"3"},"geometry":{"type":"Polygon","coordinates":[[[138.5060,35.2550],[138.5061,35.2550],[138.5061,35.2551],[138.5060,35.2551],[138.5060,35.2550]]]}},
{"type":"Feature","properties":{"name":"c","height":"7 m"},"geometry":{"type":"MultiPolygon","coordinates":[
 [[[138.5070,35.2560],[138.5074,35.2560],[138.5074,35.2564],[138.5070,35.2564],[138.5070,35.2560]],[[138.5071,35.2561],[138.5071,35.2563],[138.5073,35.2563],[138.5073,35.2561],[138.5071,35.2561]]],
 [[[138.5080,35.2570],[138.5081,35.2570],[138.5081,35.2571],[138.5080,35.2571],[138.5080,35.2570]]]]}}
]})";

}  // namespace

TEST(GdalVector, GeoJsonShapefileGeoPackageAsBuildingsWithHeights) {
    cmd::TempDir t;
    std::ofstream(t / "b.geojson") << kBuildings;
    // The areas in zone VIII by GDAL itself: reprojected by ogr2ogr, measured by SQLite's ST_Area.
    ASSERT_EQ(sh("ogr2ogr -explodecollections -t_srs EPSG:6676 " + (t / "p.gpkg").string() + " " + (t / "b.geojson").string() +
                     " -nln p",
                 t.path()).code, 0);
    auto a = sh("ogrinfo -ro -q -dialect SQLite -sql \"SELECT ST_Area(geom) AS a FROM p\" " + (t / "p.gpkg").string(), t.path());
    std::vector<double> areas;
    std::regex re("a \\(Real\\) = ([0-9.]+)");
    for (auto it = std::sregex_iterator(a.out.begin(), a.out.end(), re); it != std::sregex_iterator(); ++it)
        areas.push_back(std::stod((*it)[1]));
    ASSERT_EQ(areas.size(), 4u) << a.out << a.err;
    // The same features as Shapefile and GeoPackage (as users have them).
    ASSERT_EQ(sh("ogr2ogr " + (t / "b.shp").string() + " " + (t / "b.geojson").string(), t.path()).code, 0);
    ASSERT_EQ(sh("ogr2ogr " + (t / "b.gpkg").string() + " " + (t / "b.geojson").string(), t.path()).code, 0);
    for (const char* file : {"b.geojson", "b.shp", "b.gpkg"}) {
        const cmd::Dataset ds = read_gdal({t / file}, {{"crs", "EPSG:6676"}, {"storey-height", "3.5"}});
        EXPECT_EQ(ds.meta.crs_epsg, 6676);
        const auto& L = ds.shapes.at("buildings");
        ASSERT_EQ(L.features.size(), 4u) << file;
        const double heights[] = {12.5, 10.5, 7, 7};
        for (std::size_t k = 0; k < 4; ++k) {
            const auto& f = L.features[k];
            EXPECT_EQ(f.get_int("building_id"), std::int64_t(k + 1));
            ASSERT_TRUE(f.get_real("height")) << file << " " << k;
            EXPECT_DOUBLE_EQ(*f.get_real("height"), heights[k]) << file << " " << k;
            double area = 0;
            for (const auto& r : f.parts) area += cmd::signed_area(r);  // holes are clockwise
            EXPECT_NEAR(area, areas[k], 1e-6 * areas[k]) << file << " " << k;
            EXPECT_GT(cmd::signed_area(f.parts[0]), 0);
        }
        EXPECT_EQ(L.features[1].get_text("height_source"), "floors");
        EXPECT_EQ(L.features[1].get_int("floors"), 3);
        EXPECT_EQ(L.features[2].parts.size(), 2u);  // the courtyard
        EXPECT_EQ(L.features[3].get_text("name"), "c");
    }
    // A named height field: the floors field alone gives no height when told to use another.
    const cmd::Dataset n = read_gdal({t / "b.geojson"}, {{"crs", "EPSG:6676"}, {"height-attribute", "name"}});
    EXPECT_FALSE(n.shapes.at("buildings").features[0].get_real("height"));  // "a" is no number
}

TEST(GdalVector, OpenStreetMapBuildingsWithHeightOrLevels) {
    cmd::TempDir t;
    std::ofstream(t / "t.osm") << R"(<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="test">
  <node id="1" lat="35.2540" lon="138.5050"/><node id="2" lat="35.2540" lon="138.5052"/>
  <node id="3" lat="35.2542" lon="138.5052"/><node id="4" lat="35.2542" lon="138.5050"/>
  <node id="5" lat="35.2550" lon="138.5060"/><node id="6" lat="35.2550" lon="138.5061"/>
  <node id="7" lat="35.2551" lon="138.5061"/><node id="8" lat="35.2551" lon="138.5060"/>
  <node id="9" lat="35.2560" lon="138.5070"/><node id="10" lat="35.2565" lon="138.5075"/>
  <way id="100"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><nd ref="1"/><tag k="building" v="yes"/><tag k="height" v="12 m"/></way>
  <way id="101"><nd ref="5"/><nd ref="6"/><nd ref="7"/><nd ref="8"/><nd ref="5"/><tag k="building" v="house"/><tag k="building:levels" v="3"/></way>
  <way id="102"><nd ref="9"/><nd ref="10"/><tag k="highway" v="residential"/></way>
</osm>
)";
    const cmd::Dataset ds = read_gdal({t / "t.osm"}, {{"crs", "EPSG:6676"}});
    const auto& L = ds.shapes.at("buildings");
    ASSERT_EQ(L.features.size(), 2u);  // the road is not a building
    EXPECT_EQ(L.features[0].get_real("height"), 12.0);
    EXPECT_EQ(L.features[1].get_real("height"), 9.0);
    EXPECT_EQ(ds.shapes.size(), 1u);
}

TEST(GdalVector, LinesAndPointsKeptInLayersOfTheirName) {
    cmd::TempDir t;
    std::ofstream(t / "c.geojson") << R"({"type":"FeatureCollection","name":"coast","features":[
{"type":"Feature","properties":{"kind":"coastline"},"geometry":{"type":"LineString","coordinates":[[138.50,35.25],[138.51,35.255]]}},
{"type":"Feature","properties":{"kind":"coastline"},"geometry":{"type":"LineString","coordinates":[[138.51,35.255],[138.52,35.26]]}}]})";
    const cmd::Dataset ds = read_gdal({t / "c.geojson"}, {{"crs", "EPSG:6676"}});
    ASSERT_TRUE(ds.shapes.count("coast"));
    EXPECT_EQ(ds.shapes.at("coast").geometry, cmd::GeometryType::Polyline);
    EXPECT_EQ(ds.shapes.at("coast").features.size(), 2u);
}

TEST(GdalErrors, OneLineEach) {
    cmd::TempDir t;
    std::ofstream(t / "junk.txt") << "not a dataset\n";
    const fs::path tif = make_raster(t, "r", 3, 3, 0, 0, 1, "EPSG:6676", [](int, int) { return 1.0; });
    ASSERT_EQ(sh("gdal_translate -q -of GTiff " + (t / "r.asc").string() + " " + (t / "nocrs.tif").string(), t.path()).code, 0);
    struct Case {
        std::vector<fs::path> in;
        std::vector<std::pair<std::string, std::string>> opts;
        std::string has;
    };
    const std::vector<Case> cases = {
        {{t / "missing.tif"}, {}, "missing.tif: no such file or folder"},
        {{t / "junk.txt"}, {}, "junk.txt: GDAL cannot open it"},
        {{t / "nocrs.tif"}, {}, "nocrs.tif: the raster has no CRS; give --gdal.source-crs EPSG:N"},
        {{tif}, {{"crs", "EPSG:6668"}}, "is geographic"},
        {{tif}, {{"band", "2"}}, "has 1 band(s), not band 2"},
        {{tif}, {{"crs", "EPSG:6677"}, {"resampling", "sideways"}}, "option resampling: 'sideways' is not a gdalwarp -r method"},
    };
    for (const auto& c : cases) {
        const std::string m = read_error(c.in, c.opts);
        ASSERT_FALSE(m.empty()) << c.has;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_NE(m.find(c.has), std::string::npos) << m;
    }
    std::ofstream(t / "b.geojson") << kBuildings;
    EXPECT_NE(read_error({t / "b.geojson"}, {}).find("is not in a projected CRS with an EPSG code; name the projected CRS"),
              std::string::npos);
    EXPECT_NE(read_error({t / "b.geojson"}, {{"crs", "6676"}, {"height-attribute", "hauteur"}}).find("has no field 'hauteur'"),
              std::string::npos);
    // Through cmdconvert: one line, no output.
    auto r = sh(cmd::test::cmdconvert() + " --from gdal --input " + (t / "junk.txt").string() + " --to cmd --output " +
                    (t / "o.h5").string(),
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(cmd::test::one_line(r.err)) << r.err;
    EXPECT_FALSE(fs::exists(t / "o.h5"));
}

TEST(GdalCli, ListedWithItsOptions) {
    cmd::TempDir t;
    auto l = sh(cmd::test::cmdconvert() + " --list-plugins", t.path());
    EXPECT_TRUE(std::regex_search(l.out, std::regex("reader +gdal +1\\.0 +/.*libcmd_reader_gdal\\.so"))) << l.out;
    auto h = sh(cmd::test::cmdconvert() + " --help-plugin gdal", t.path());
    for (const char* o : {"--gdal.crs", "--gdal.bathymetry", "--gdal.height-attribute", "--gdal.floors-attribute",
                          "--gdal.storey-height", "--gdal.compress"})
        EXPECT_NE(h.out.find(o), std::string::npos) << o;
    EXPECT_EQ(cmd::gdal::leading_number(" 12.5 m"), 12.5);
    EXPECT_FALSE(cmd::gdal::leading_number("tall"));
    EXPECT_EQ(cmd::gdal::hstore_value("\"a\"=>\"1\",\"height\"=>\"12 m\"", "height"), "12 m");
}
