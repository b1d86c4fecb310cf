// Target CRS parsing and the PROJ transformations readers share.
#include <gtest/gtest.h>

#include <cmath>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"

using namespace cmd;

namespace {
std::string error_of(const std::string& text) {
    try {
        parse_projected_crs(text, "fgd: option crs");
    } catch (const OptionError& e) {
        return e.what();
    }
    return {};
}
}  // namespace

TEST(Crs, ProjectedCrsByCodeNumberAndName) {
    EXPECT_EQ(parse_projected_crs("EPSG:6677", "x"), 6677);
    EXPECT_EQ(parse_projected_crs("6676", "x"), 6676);
    EXPECT_EQ(parse_projected_crs(" epsg:6669 ", "x"), 6669);
    EXPECT_EQ(parse_projected_crs("JGD2011 / Japan Plane Rectangular CS IX", "x"), 6677);
    EXPECT_EQ(parse_projected_crs("EPSG:32654", "x"), 32654);  // UTM 54N: any projected CRS
    EXPECT_TRUE(crs_is_projected(6687));
    EXPECT_FALSE(crs_is_projected(6668));
}

TEST(Crs, GeographicAndUnknownRefusedWithOneLine) {
    for (const char* bad : {"EPSG:6668", "EPSG:6697", "4326", "EPSG:999999", "not a crs", ""}) {
        const std::string m = error_of(bad);
        ASSERT_FALSE(m.empty()) << bad;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind("fgd: option crs: ", 0), 0u) << m;
        EXPECT_NE(m.find("EPSG:6669-6687"), std::string::npos) << m;
    }
    EXPECT_NE(error_of("EPSG:6668").find("JGD2011) is geographic"), std::string::npos) << error_of("EPSG:6668");
}

// GEODATA.md: EPSG:6668 -> 6677 maps 139.6917 E 35.6895 N to (-12818.78, -34439.19) m.
TEST(Crs, TransformInGisAxisOrder) {
    CrsTransform t(6668, 6677);
    double x = 139.6917, y = 35.6895;
    ASSERT_TRUE(t.forward(x, y));
    EXPECT_NEAR(x, -12818.78, 0.01);
    EXPECT_NEAR(y, -34439.19, 0.01);
    ASSERT_TRUE(t.inverse(x, y));
    EXPECT_NEAR(x, 139.6917, 1e-9);
    EXPECT_NEAR(y, 35.6895, 1e-9);
    std::vector<double> xs{139.6917, 139.8}, ys{35.6895, 35.7};
    t.forward(xs, ys);
    EXPECT_NEAR(xs[0], -12818.78, 0.01);
    EXPECT_GT(xs[1], xs[0]);
    // The origin of zone IX (139 50' E, 36 N) is (0, 0).
    double ox = 139.0 + 50.0 / 60.0, oy = 36.0;
    t.forward(ox, oy);
    EXPECT_NEAR(ox, 0.0, 1e-6);
    EXPECT_NEAR(oy, 0.0, 1e-6);
}

TEST(Crs, HorizontalPartOfCompoundAndThreeDimensionalCrs) {
    EXPECT_EQ(horizontal_crs(6697), 6668);  // PLATEAU's JGD2011 + JGD2011 (vertical) height
    EXPECT_EQ(horizontal_crs(6668), 6668);
    EXPECT_EQ(horizontal_crs(6677), 6677);
    EXPECT_EQ(horizontal_crs(4979), 4979);  // WGS 84 3D: as it is
    CrsTransform t(4979, 32654);              // ... and it transforms 2D points
    double x = 141.0, y = 35.0;
    EXPECT_TRUE(t.forward(x, y));
    EXPECT_NEAR(x, 500000.0, 1e-6);
    EXPECT_EQ(horizontal_crs(999999), 0);
}

TEST(Crs, NearestZoneHint) {
    EXPECT_EQ(nearest_plane_rectangular_zone(139.6917, 35.6895), 6677);  // Tokyo: IX
    EXPECT_EQ(nearest_plane_rectangular_zone(138.5, 35.25), 6676);       // Shizuoka: VIII
    EXPECT_EQ(nearest_plane_rectangular_zone(131.6, 33.2), 6670);        // Oita: II
}
