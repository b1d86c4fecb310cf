// Several sources, one model, end to end (issue 18, item 4): a GSI DEM, a
// bathymetry GeoTIFF where the DEM has no data, and PLATEAU buildings, in
// one cmdconvert chain, then the particles writer on the result. The
// bathymetry is synthetic (a sea floor sloping east, made here with GDAL's
// gdal_translate) and the buildings are the Yokosuka sample moved onto the
// DEM tile (make_city.py): the real files cover different places.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "../core/test/test_util.hpp"
#include "../core/test/tool_test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace fs = std::filesystem;
using cmd::test::sh;
using cmd::test::slurp;
namespace es = cmd::elevation_source;

namespace {

fs::path src() { return fs::path(std::getenv("CMDHUB_SOURCE_DIR")); }
fs::path dem() { return src() / "plugins/readers/fgd/test/data/FG-GML-5238-74-00-DEM5A-20161001.xml"; }

// The synthetic sea floor, z = -2 - 0.02 x (x east in zone VIII), on 10 m
// cells covering the tile with a margin.
double sea_floor(double x) { return -2.0 - 0.02 * x; }

struct Chain : ::testing::Test {
    cmd::TempDir t;
    fs::path bathy = t / "bathy.tif", bldg = t / "moved.gml";
    void SetUp() override {
        std::ofstream a(t / "bathy.asc");
        const int nx = 120, ny = 100;
        const double x0 = -10, y0 = -83230, d = 10;
        a << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << x0 << "\nyllcorner " << y0 << "\ncellsize " << d
          << "\nNODATA_value -9999\n";
        a.precision(10);
        for (int r = 0; r < ny; ++r) {
            for (int i = 0; i < nx; ++i) a << (i ? " " : "") << sea_floor(x0 + (i + 0.5) * d);
            a << "\n";
        }
        a.close();
        ASSERT_EQ(sh("gdal_translate -q -a_srs EPSG:6676 " + (t / "bathy.asc").string() + " " + bathy.string(), t.path()).code, 0);
        auto m = sh("/usr/bin/python3 " + (src() / "plugins/readers/plateau/bench/make_city.py").string() +
                        " --buildings 13 --origin 35.2535 138.5045 --output " + bldg.string(),
                    t.path());
        ASSERT_EQ(m.code, 0) << m.err;
    }
    std::string chain() const {
        return cmd::test::cmdconvert() + " --from fgd --input " + dem().string() + " --from gdal --input " + bathy.string() +
               " --gdal.bathymetry --from plateau --input " + bldg.string() + " --crs EPSG:6676";
    }
};

}  // namespace

TEST_F(Chain, DemBathymetryAndBuildingsMakeOneModel) {
    const fs::path out = t / "city.cmd.h5", rep = t / "city.json";
    auto r = sh(chain() + " --to cmd --output " + out.string() + " --report " + rep.string(), t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    // The DEM alone, for what the merge must keep.
    ASSERT_EQ(sh(cmd::test::cmdconvert() + " --from fgd --input " + dem().string() + " --crs EPSG:6676 --to cmd --output " +
                     (t / "dem.h5").string(),
                 t.path()).code, 0);
    const cmd::Dataset m = cmd::read_cmd_file(out), d = cmd::read_cmd_file(t / "dem.h5");
    EXPECT_EQ(m.meta.crs_epsg, 6676);
    const auto& E = m.grids.at("elevation");
    const auto& C = m.grids.at(es::kLayer);
    const auto& DE = d.grids.at("elevation");
    ASSERT_EQ(E.spec, DE.spec);  // the first source's grid
    std::size_t filled = 0;
    for (std::size_t j = 0; j < E.spec.ny; ++j)
        for (std::size_t i = 0; i < E.spec.nx; ++i) {
            if (!DE.is_nodata(DE.at(i, j))) {  // measured land: the DEM's value, untouched
                ASSERT_EQ(C.at(i, j), es::Data);
                ASSERT_EQ(E.at(i, j), DE.at(i, j));
            } else {  // the DEM's no-data cells: the sea floor (bilinear is exact on a linear field)
                ASSERT_EQ(C.at(i, j), es::Bathymetry) << i << "," << j;
                ASSERT_NEAR(E.at(i, j), sea_floor(E.spec.xc(i)), 1e-3) << i << "," << j;
                ++filled;
            }
        }
    EXPECT_GT(filled, 300u);
    const auto J = nlohmann::json::parse(slurp(rep));
    EXPECT_EQ(J["merge"]["sources"][1]["cells_taken"].get<std::size_t>(), filled);
    EXPECT_EQ(J["merge"]["sources"][1]["over"]["no_data"].get<std::size_t>(), filled);
    EXPECT_EQ(J["merge"]["cells"]["no_data"].get<int>(), 0);
    EXPECT_EQ(J["sources"].size(), 3u);
    EXPECT_NE(r.out.find("merge: gdal (bathy.tif): " + cmd::with_commas(filled) + " cells (bathymetry " + cmd::with_commas(filled) +
                         ") where there was no data " + cmd::with_commas(filled)),
              std::string::npos)
        << r.out;
    // The buildings: PLATEAU's 14 footprints, their measured heights on the grid.
    const auto& B = m.shapes.at("buildings");
    EXPECT_EQ(B.features.size(), 14u);
    std::set<float> heights;
    for (const auto& f : B.features) heights.insert(float(*f.get_real("height")));
    std::size_t cells = 0;
    for (float h : m.grids.at("building_height").values)
        if (h > 0) {
            EXPECT_TRUE(heights.count(h)) << h;
            ++cells;
        }
    EXPECT_GT(cells, 100u);
    EXPECT_EQ(m.grids.at("building_height").spec, E.spec);

    // The particles writer takes it as it takes the DM reader's.
    const fs::path model = t / "city.h5";
    auto p = sh(cmd::test::cmdconvert() + " --from cmd --input " + out.string() + " --to particles --output " + model.string() +
                    " --particles.d0 5 --report " + (t / "p.json").string(),
                t.path());
    ASSERT_EQ(p.code, 0) << p.err;
    const auto P = nlohmann::json::parse(slurp(t / "p.json"));
    EXPECT_GT(P["particles"]["boundary"].get<std::size_t>(), 2u * E.spec.size() - 1);
    cmd::ParticleAttributes a;
    const cmd::ParticleData pd = cmd::read_particle_file(model, &a);
    EXPECT_EQ(a.crs_epsg, 6676);
    std::set<std::uint32_t> groups(pd.group.begin(), pd.group.end());
    EXPECT_GT(groups.size(), 10u);  // ground and the buildings
}

TEST_F(Chain, AlsoInOneStepToParticlesAndToGdal) {
    auto r = sh(chain() + " --to particles --output " + (t / "p.h5").string() + " --particles.d0 5", t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    auto g = sh(chain() + " --to gdal --output " + (t / "gis").string(), t.path());
    ASSERT_EQ(g.code, 0) << g.err;
    auto i = sh("gdalinfo " + (t / "gis/elevation_source.tif").string(), t.path());
    EXPECT_NE(i.out.find("Japan Plane Rectangular CS VIII"), std::string::npos) << i.out;
    auto o = sh("ogrinfo -ro -so " + (t / "gis/layers.gpkg").string() + " buildings", t.path());
    EXPECT_NE(o.out.find("Feature Count: 14"), std::string::npos) << o.out;
}

TEST_F(Chain, DisagreementsAreOneLine) {
    // Different target CRSs.
    auto a = sh(cmd::test::cmdconvert() + " --from fgd --input " + dem().string() + " --fgd.crs 6676 --from gdal --input " +
                    bathy.string() + " --gdal.crs 6677 --to cmd --output " + (t / "x.h5").string(),
                t.path());
    EXPECT_NE(a.code, 0);
    EXPECT_TRUE(cmd::test::one_line(a.err)) << a.err;
    EXPECT_NE(a.err.find("merge: gdal (bathy.tif) is in EPSG:6677, fgd (FG-GML-5238-74-00-DEM5A-20161001.xml) in EPSG:6676"),
              std::string::npos)
        << a.err;
    EXPECT_FALSE(fs::exists(t / "x.h5"));
    // An option for no plugin of the chain; a --from without input; --merge.* with one source.
    auto b = sh(chain() + " --dmd.zone 8 --to cmd --output " + (t / "x.h5").string(), t.path());
    EXPECT_NE(b.code, 0);
    EXPECT_TRUE(cmd::test::one_line(b.err)) << b.err;
    EXPECT_NE(b.err.find("'dmd' is none of the readers (fgd, gdal, plateau)"), std::string::npos) << b.err;
    auto c = sh(chain() + " --from cmd --to cmd --output " + (t / "x.h5").string(), t.path());
    EXPECT_NE(c.code, 0);
    EXPECT_NE(c.err.find("--from cmd has no --input after it"), std::string::npos) << c.err;
    auto d = sh(cmd::test::cmdconvert() + " --from fgd --input " + dem().string() + " --crs 6676 --merge.grid-spacing 10 --to cmd --output " +
                    (t / "x.h5").string(),
                t.path());
    EXPECT_NE(d.code, 0);
    EXPECT_NE(d.err.find("the merge runs only with several --from sources"), std::string::npos) << d.err;
    // --merge.grid-spacing: the model on 10 m cells over the union.
    auto e = sh(chain() + " --merge.grid-spacing 10 --to cmd --output " + (t / "m10.h5").string(), t.path());
    ASSERT_EQ(e.code, 0) << e.err;
    EXPECT_EQ(cmd::read_cmd_file(t / "m10.h5").grids.at("elevation").spec.dx, 10.0);
    auto h = sh(cmd::test::cmdconvert() + " --help-plugin merge", t.path());
    EXPECT_NE(h.out.find("--merge.grid-spacing"), std::string::npos) << h.out;
}
