// The sea side of a coastline and the elevation_source codes (issue 18 item 7).
#include <gtest/gtest.h>

#include <cmath>

#include "cmdhub/terrain/coast.hpp"

using namespace cmd;
using namespace cmd::terrain;

namespace {

ShapeLayer line_layer(std::vector<Ring> parts) {
    ShapeLayer l;
    l.name = "code_5106";
    l.geometry = GeometryType::Polyline;
    for (auto& p : parts) {
        Feature f;
        f.parts.push_back(std::move(p));
        l.features.push_back(std::move(f));
    }
    return l;
}

// 100 x 80 cells of 5 m; a coastline from the south edge to the north edge at
// x = 150..170 m (a slanted line), land samples east of it.
const GridSpec kSpec = grid_spec_for(Extent{0, 0, 500, 400}, 5);

Samples east_land() {
    Samples s;
    for (double x = 250; x < 500; x += 20)
        for (double y = 10; y < 400; y += 20) s.push(x, y, 1 + 0.01 * x);
    return s;
}

std::size_t count(const std::vector<unsigned char>& m) {
    std::size_t n = 0;
    for (auto v : m) n += v;
    return n;
}

}  // namespace

TEST(Coast, SeaIsTheSideWithoutLandReachingTheEdgeWhicheverWayTheLineRuns) {
    const Ring north{Node{150, 0}, Node{170, 400}};
    const Ring south{Node{170, 400}, Node{150, 0}};
    for (const Ring& r : {north, south}) {
        std::size_t nsea = 0, nreg = 0;
        const auto sea = sea_mask(line_layer({r}), east_land(), kSpec, &nsea, &nreg);
        EXPECT_EQ(nreg, 2u);
        EXPECT_EQ(nsea, 1u);
        for (std::size_t j = 0; j < kSpec.ny; ++j)
            for (std::size_t i = 0; i < kSpec.nx; ++i) {
                const double x = kSpec.xc(i), y = kSpec.yc(j), xl = 150 + 20 * y / 400;  // the line at y
                const bool s = sea[j * kSpec.nx + i];
                if (x < xl - 5) EXPECT_TRUE(s) << x << " " << y;   // west of the line, beyond its cells
                if (x > xl + 5) EXPECT_FALSE(s) << x << " " << y;  // east: the land samples' side
            }
    }
    // Land samples on the west side instead: the east side is the sea.
    Samples west;
    for (double y = 10; y < 400; y += 20) west.push(50, y, 3);
    const auto sea = sea_mask(line_layer({north}), west, kSpec);
    EXPECT_FALSE(sea[kSpec.nx * 40 + 5]);
    EXPECT_TRUE(sea[kSpec.nx * 40 + 90]);
}

TEST(Coast, AnIslandWithoutSamplesIsLandAndTheCoastPiecesJoin) {
    // The coastline in two pieces meeting at (160, 200); an island ring in the sea.
    const Ring a{Node{150, 0}, Node{160, 200}}, b{Node{160, 200}, Node{170, 400}};
    const Ring island{Node{40, 180}, Node{80, 180}, Node{80, 220}, Node{40, 220}, Node{40, 180}};
    std::size_t nsea = 0, nreg = 0;
    const auto sea = sea_mask(line_layer({a, b, island}), east_land(), kSpec, &nsea, &nreg);
    EXPECT_EQ(nreg, 3u);
    EXPECT_EQ(nsea, 1u);
    EXPECT_FALSE(sea[std::size_t(200 / 5) * kSpec.nx + std::size_t(60 / 5)]);  // inside the island
    EXPECT_TRUE(sea[std::size_t(100 / 5) * kSpec.nx + std::size_t(60 / 5)]);   // sea beside it
    // A coastline that does not divide the grid (a short piece) leaves no sea.
    const auto none = sea_mask(line_layer({Ring{Node{150, 100}, Node{160, 300}}}), east_land(), kSpec);
    EXPECT_EQ(count(none), 0u);
}

TEST(Coast, CoastlineSamplesAreAtTheStillWaterLevelDensified) {
    const auto s = coastline_samples(line_layer({Ring{Node{0, 0}, Node{0, 100}}}), 5, 0.4);
    ASSERT_EQ(s.size(), 21u);  // every 5 m, both ends
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_DOUBLE_EQ(s.z[k], 0.4);
}

TEST(Coast, ElevationSourceFromDataBetweenSamplesExtrapolatedBeyondSea) {
    // Two north-south lines of samples 150 m apart at x = 100 and 250; nothing east of 250.
    Samples s;
    for (double y = 0; y < 400; y += 5) {
        s.push(100, y, 1);
        s.push(250, y, 2);
    }
    std::vector<unsigned char> sea(kSpec.size(), 0);
    for (std::size_t j = 0; j < kSpec.ny; ++j) sea[j * kSpec.nx + kSpec.nx - 1] = 1;  // the east column
    const GridLayer g = elevation_source_grid(s, kSpec, &sea, 200);
    EXPECT_EQ(g.name, "elevation_source");
    EXPECT_EQ(g.units, "1");
    auto at = [&](double x, double y) {
        return int(g.at(std::size_t(x / 5), std::size_t(y / 5)));
    };
    EXPECT_EQ(at(102, 200), int(ElevationSource::FromData));      // on the samples
    EXPECT_EQ(at(175, 200), int(ElevationSource::FromData));      // between, 75 m from each
    EXPECT_EQ(at(262, 200), int(ElevationSource::FromData));      // 2 cells beside the samples
    EXPECT_EQ(at(400, 200), int(ElevationSource::Extrapolated));  // 150 m east of the last samples
    EXPECT_EQ(at(30, 200), int(ElevationSource::Extrapolated));   // 70 m west of x = 100: samples on one side only
    EXPECT_EQ(at(497, 200), int(ElevationSource::Sea));
    // Closer reach: the middle between the two lines is extrapolated.
    const GridLayer h = elevation_source_grid(s, kSpec, nullptr, 50);
    EXPECT_EQ(int(h.at(std::size_t(175 / 5), 40)), int(ElevationSource::Extrapolated));
    const auto c = count_sources(g);
    EXPECT_EQ(c.sea, kSpec.ny);
    EXPECT_EQ(c.from_data + c.extrapolated + c.sea, kSpec.size());
}
