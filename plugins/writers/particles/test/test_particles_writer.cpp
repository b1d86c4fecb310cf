// The particles writer as cmdconvert runs it: loaded through the registry,
// writing a real HDF5 particle file that is read back. Expected values come
// from the paper's rule evaluated by brute force (particle_test_support.hpp)
// or from counts worked out by hand for simple cities. Heights are surfaces
// (particle schema 2): a column's top boundary particle stands d0/2 below its
// Z = z + h, a fluid region's top particle d0/2 below its water surface.
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "cmdhub/cmd_file.hpp"
#include "particle_test_support.hpp"

using pt::Options;

namespace {

constexpr double kTol = 1e-9;

// Flat ground at z0 with one box building [bi0, bi1) x [bj0, bj1) of height H.
struct BoxCity {
    cmd::GridLayer z, h, id;
    BoxCity(std::size_t nx, std::size_t ny, double d0, float z0, std::size_t bi0, std::size_t bi1, std::size_t bj0,
            std::size_t bj1, float H, float bid = 7)
        : z("elevation", pt::spec(nx, ny, d0), z0), h("building_height", pt::spec(nx, ny, d0), 0.0f),
          id("building_id", pt::spec(nx, ny, d0), 0.0f) {
        for (std::size_t j = bj0; j < bj1; ++j)
            for (std::size_t i = bi0; i < bi1; ++i) {
                h.at(i, j) = H;
                id.at(i, j) = bid;
            }
    }
};

void expect_column(const std::vector<double>& got, const std::vector<double>& want, const std::string& where) {
    ASSERT_EQ(got.size(), want.size()) << where;
    for (std::size_t a = 0; a < want.size(); ++a) EXPECT_NEAR(got[a], want[a], kTol) << where << " layer " << a;
}

}  // namespace

TEST(ParticlesWriter, RandomGridsMatchBruteForceRule) {
    std::mt19937 rng(20240605);
    std::uniform_real_distribution<float> ground(0.0f, 6.0f), height(0.0f, 25.0f), coin(0.0f, 1.0f);
    const double spacings[] = {0.5, 1.0, 2.0};
    for (int trial = 0; trial < 12; ++trial) {
        const std::size_t nx = 1 + rng() % 23, ny = 1 + rng() % 19;  // includes 1 x N strips
        const double d0 = spacings[trial % 3];
        const int n0 = 1 + trial % 4;
        cmd::GridLayer z("elevation", pt::spec(nx, ny, d0, 100.0, -50.0));
        cmd::GridLayer h("building_height", z.spec, 0.0f);
        for (auto& v : z.values) v = ground(rng);
        for (auto& v : h.values) v = coin(rng) < 0.3f ? height(rng) : 0.0f;
        auto run = pt::run_writer(pt::city(z, h), {{"d0", std::to_string(d0)}, {"n0", std::to_string(n0)}},
                                  "random.h5");
        const auto want = pt::brute_force_boundary(z, h, d0, n0);
        auto got = pt::by_column(run.p, cmd::kBoundary, z.spec);
        ASSERT_EQ(got.misplaced, 0u);
        std::size_t total = 0;
        for (std::size_t k = 0; k < want.size(); ++k) {
            total += want[k].size();
            expect_column(got.z[k], want[k], "trial " + std::to_string(trial) + " column " + std::to_string(k));
        }
        EXPECT_EQ(run.p.size(), total);
        EXPECT_EQ(run.report["particles"]["boundary"].get<std::size_t>(), total);
        EXPECT_EQ(run.report["particles"]["fluid"].get<std::size_t>(), 0u);
    }
}

TEST(ParticlesWriter, FlatGroundGivesExactlyN0Layers) {
    for (int n0 = 1; n0 <= 4; ++n0)
        for (double d0 : {0.5, 1.0, 2.5}) {
            const float z0 = 3.25f;
            cmd::GridLayer z("elevation", pt::spec(17, 11, d0), z0), h("building_height", z.spec, 0.0f);
            auto run = pt::run_writer(pt::city(z, h), {{"d0", std::to_string(d0)}, {"n0", std::to_string(n0)}},
                                      "flat.h5");
            ASSERT_EQ(run.p.size(), 17u * 11u * static_cast<std::size_t>(n0));
            auto cols = pt::by_column(run.p, cmd::kBoundary, z.spec);
            for (std::size_t k = 0; k < z.spec.size(); ++k) {
                ASSERT_EQ(cols.z[k].size(), static_cast<std::size_t>(n0));
                for (int a = 0; a < n0; ++a) EXPECT_NEAR(cols.z[k][a], z0 - (a + 0.5) * d0, kTol);
            }
            std::set<std::uint64_t> ids(run.p.id.begin(), run.p.id.end());
            EXPECT_EQ(ids.size(), run.p.size()) << "ids must be unique";
            EXPECT_EQ(run.attr.n0, n0);
            EXPECT_DOUBLE_EQ(run.attr.d0, d0);
            EXPECT_DOUBLE_EQ(run.attr.smoothing_length, 1.2 * d0);
        }
}

// One box building, 15 x 12 columns, height 7 d0 on flat ground (d0 = 1):
// columns of the footprint within n0 of the ground form walls from the roof
// down to the ground's lowest layer; the interior gets only the n0 roof layers.
TEST(ParticlesWriter, BoxBuildingWallsAreN0Thick) {
    for (int n0 : {1, 2, 3}) {
        const float z0 = 2.0f, H = 7.0f;
        const std::size_t bi0 = 10, bi1 = 25, bj0 = 8, bj1 = 20;
        BoxCity c(40, 30, 1.0, z0, bi0, bi1, bj0, bj1, H, 42);
        auto run = pt::run_writer(pt::city(c.z, c.h, &c.id), {{"d0", "1"}, {"n0", std::to_string(n0)}}, "box.h5");
        auto cols = pt::by_column(run.p, cmd::kBoundary, c.z.spec);
        std::size_t wall_columns = 0;
        for (std::size_t j = 0; j < 30; ++j)
            for (std::size_t i = 0; i < 40; ++i) {
                const auto& got = cols.at(i, j);
                const bool in = i >= bi0 && i < bi1 && j >= bj0 && j < bj1;
                // Chebyshev distance from the footprint's outside.
                const long di = std::min<long>(static_cast<long>(i - bi0), static_cast<long>(bi1 - 1 - i));
                const long dj = std::min<long>(static_cast<long>(j - bj0), static_cast<long>(bj1 - 1 - j));
                const bool wall = in && std::min(di, dj) < n0;
                std::vector<double> want;
                if (!in) {
                    for (int a = 0; a < n0; ++a) want.push_back(z0 - a - 0.5);
                } else if (wall) {
                    // Roof surface at z0 + H, particles from d0/2 below it down to
                    // the ground's lowest layer z0 - (n0 - 1/2): H + n0 particles.
                    for (int a = 0; a < static_cast<int>(H) + n0; ++a) want.push_back(z0 + H - a - 0.5);
                    ++wall_columns;
                } else {
                    for (int a = 0; a < n0; ++a) want.push_back(z0 + H - a - 0.5);
                }
                expect_column(got, want, "n0 " + std::to_string(n0) + " (" + std::to_string(i) + "," +
                                             std::to_string(j) + ")");
                // Building particles above the ground surface carry the building
                // id (H of them in a wall column), the rest are ground.
                for (std::size_t a = 0; a < got.size(); ++a)
                    EXPECT_EQ(cols.group[j * 40 + i][a], in && got[a] > z0 ? 42 : 0);
            }
        // The wall ring: footprint minus its interior shrunk by n0 on each side.
        const std::size_t ring = 15 * 12 - (15 - 2 * n0) * (12 - 2 * n0);
        EXPECT_EQ(wall_columns, ring);
        const std::size_t want_total = (40 * 30 - 15 * 12) * n0 + ring * (7 + n0) + (15 * 12 - ring) * n0;
        EXPECT_EQ(run.p.size(), want_total);
        // Nothing under the interior between roof and ground.
        for (std::size_t q = 0; q < run.p.size(); ++q) {
            const double x = run.p.x[q], y = run.p.y[q];
            const bool interior = x > bi0 + n0 && x < bi1 - n0 && y > bj0 + n0 && y < bj1 - n0;
            if (interior) EXPECT_GT(run.p.z[q], z0 + H - n0) << x << "," << y;
        }
    }
}

// A building cut by the model's edge is closed there (issue 15 item 3):
// beyond the edge the ground continues, the building does not, so the cut
// side gets a wall n0 thick down to the ground's lowest layer like any other
// side (the old writer clipped the neighbourhood and left it an open shell).
// Building columns [0, 8) x [0, 6) of a 20 x 6 model: it is cut on x-, y-
// and y+; only columns [2, 6) x [2, 4) are more than n0 from the ground.
TEST(ParticlesWriter, BuildingsCutByTheExtentAreClosed) {
    const int n0 = 2;
    BoxCity c(20, 6, 1.0, 0.0f, 0, 8, 0, 6, 5.0f);
    auto run = pt::run_writer(pt::city(c.z, c.h), {{"d0", "1"}, {"n0", "2"}}, "edge.h5");
    auto cols = pt::by_column(run.p, cmd::kBoundary, c.z.spec);
    for (std::size_t j = 0; j < 6; ++j)
        for (std::size_t i = 0; i < 20; ++i) {
            const bool interior = i >= 2 && i < 6 && j >= 2 && j < 4;
            const std::size_t want = i < 8 ? (interior ? n0 : 5 + n0) : n0;
            EXPECT_EQ(cols.at(i, j).size(), want) << i << "," << j;
        }
    // Cut through the middle of a building by --particles.extent: the same.
    BoxCity big(30, 20, 1.0, 0.0f, 5, 15, 5, 15, 6.0f);
    auto cut = pt::run_writer(pt::city(big.z, big.h), {{"d0", "1"}, {"extent", "10,0,30,20"}}, "cut.h5");
    auto cc = pt::by_column(cut.p, cmd::kBoundary, pt::spec(20, 20, 1.0, 10, 0));
    for (std::size_t j = 5; j < 15; ++j) {
        EXPECT_EQ(cc.at(0, j).size(), 6u + n0) << "the cut side's wall, row " << j;
        EXPECT_EQ(cc.at(1, j).size(), 6u + n0) << "the cut side's wall, row " << j;
        EXPECT_NEAR(cc.at(0, j).back(), -1.5, kTol) << "down to the ground's lowest layer";
    }
    EXPECT_EQ(cc.at(2, 10).size(), static_cast<std::size_t>(n0)) << "the interior has the roof only";
    // The cut side's wall faces out of the model: its normals point to -x.
    std::size_t seen = 0;
    for (std::size_t q = 0; q < cut.p.size(); ++q)
        if (cut.p.kind[q] == cmd::kBoundary && std::abs(cut.p.x[q] - 10.5) < 1e-9 && std::abs(cut.p.y[q] - 10.5) < 1e-9 &&
            std::abs(cut.p.z[q] - 2.5) < 1e-9) {
            EXPECT_NEAR(cut.p.normal_x[q], -0.5, 1e-7);
            EXPECT_NEAR(cut.p.normal_z[q], 0.0, 1e-7);
            ++seen;
        }
    EXPECT_EQ(seen, 1u);
}

TEST(ParticlesWriter, FluidBoxFillsLatticeUpToTheSurface) {
    // Flat ground at 2 m, d0 = 1, water surface 7.5: levels 7.0, 6.0, 5.0,
    // 4.0, 3.0 (the top d0/2 below the surface; 2.0 is below the ground plus
    // the clearance of d0/2): 5 per column, a depth of 5 m for the 5.5 asked.
    cmd::GridLayer z("elevation", pt::spec(30, 20, 1.0), 2.0f), h("building_height", z.spec, 0.0f);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "5,5,15,10,7.5"}}, "fluid.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
    ASSERT_EQ(fl.misplaced, 0u);
    std::size_t n = 0;
    for (std::size_t j = 0; j < 20; ++j)
        for (std::size_t i = 0; i < 30; ++i) {
            const bool in = i >= 5 && i < 15 && j >= 5 && j < 10;  // centres i + 0.5 in [5, 15)
            if (!in) {
                EXPECT_TRUE(fl.at(i, j).empty());
                continue;
            }
            expect_column(fl.at(i, j), {7.0, 6.0, 5.0, 4.0, 3.0}, "fluid column");
            for (auto g : fl.group[j * 30 + i]) EXPECT_EQ(g, 1);
            n += 5;
        }
    EXPECT_EQ(n, 250u);
    EXPECT_EQ(pt::count_kind(run.p, cmd::kFluid), 250u);
    EXPECT_EQ(run.report["particles"]["fluid"].get<std::size_t>(), 250u);
    EXPECT_EQ(run.report["particles"]["fluid_regions"][0]["particles"].get<std::size_t>(), 250u);
    EXPECT_EQ(run.report["particles"]["boundary"].get<std::size_t>(), 30u * 20u * 2u);
}

TEST(ParticlesWriter, FluidClearanceIsConfigurable) {
    cmd::GridLayer z("elevation", pt::spec(10, 10, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    // Water surface 6 over ground 0: the default clearance (d0/2 from the
    // ground surface) gives 6 layers, 5.5 .. 0.5, the lowest resting on the
    // ground; clearance 2 d0: centres at least 2 m up, 5.5 .. 2.5.
    auto dflt = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "0,0,10,10,6"}}, "clear0.h5");
    auto fd = pt::by_column(dflt.p, cmd::kFluid, z.spec);
    for (std::size_t k = 0; k < 100; ++k) expect_column(fd.z[k], {5.5, 4.5, 3.5, 2.5, 1.5, 0.5}, "clearance 1/2");
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "0,0,10,10,6"}, {"fluid-clearance", "2"}},
                              "clear.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
    for (std::size_t k = 0; k < 100; ++k) expect_column(fl.z[k], {5.5, 4.5, 3.5, 2.5}, "clearance 2");
    // A depth that is not a whole number of d0, 5.7 m: rounded down to 5
    // layers by default (the lowest 1.2 m up), to the nearest, 6, with
    // clearance 0 (the lowest centre 0.2 m up, its cube 0.3 m into the ground).
    auto down = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "0,0,10,10,5.7"}}, "clear57.h5");
    auto fdn = pt::by_column(down.p, cmd::kFluid, z.spec);
    for (std::size_t k = 0; k < 100; ++k) expect_column(fdn.z[k], {5.2, 4.2, 3.2, 2.2, 1.2}, "5.7 m, clearance 1/2");
    auto nearest = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "0,0,10,10,5.7"}, {"fluid-clearance", "0"}},
                                  "clear57n.h5");
    auto fn = pt::by_column(nearest.p, cmd::kFluid, z.spec);
    for (std::size_t k = 0; k < 100; ++k) expect_column(fn.z[k], {5.2, 4.2, 3.2, 2.2, 1.2, 0.2}, "5.7 m, clearance 0");
}

TEST(ParticlesWriter, FluidDepthFollowsTheGround) {
    // Ground rises 0.3 m per column; depth 3 m: levels z + 2.5, z + 1.5, z + 0.5.
    cmd::GridLayer z("elevation", pt::spec(12, 8, 1.0)), h("building_height", z.spec, 0.0f);
    for (std::size_t j = 0; j < 8; ++j)
        for (std::size_t i = 0; i < 12; ++i) z.at(i, j) = 0.3f * static_cast<float>(i);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-depth", "0,0,6,8,3"}}, "depth.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
    for (std::size_t j = 0; j < 8; ++j)
        for (std::size_t i = 0; i < 12; ++i) {
            const double g = static_cast<double>(z.at(i, j));
            if (i < 6)
                expect_column(fl.at(i, j), {g + 2.5, g + 1.5, g + 0.5}, "depth column");
            else
                EXPECT_TRUE(fl.at(i, j).empty());
        }
    EXPECT_EQ(pt::count_kind(run.p, cmd::kFluid), 6u * 8u * 3u);
}

// Side walls stand outside the extent: n0 columns of ground at the wall top
// (default: the water surface 7.5 + 2 d0 = 9.5) beyond x-, y- and y+, the
// corners between them too; the extent's columns are as without walls (a
// building on its edge stays), the water fills the whole extent up to the
// walls' inner faces and none is in the walls; the x+ side is left open; the
// report says where each wall stands. Bad sides are errors naming the option.
TEST(ParticlesWriter, SideWallsStandOutsideTheExtent) {
    BoxCity c(20, 12, 1.0, 2.0f, 0, 3, 4, 6, 5.0f);  // a 5 m building on the x- edge
    auto run = pt::run_writer(pt::city(c.z, c.h, &c.id),
                              {{"d0", "1"}, {"fluid-box", "0,0,10,12,7.5"}, {"walls", "x-, y- y+"}}, "walls.h5");
    // The model: x in [-2, 20), y in [-2, 14), 22 x 16 columns.
    const auto ms = pt::spec(22, 16, 1.0, -2, -2);
    auto bc = pt::by_column(run.p, cmd::kBoundary, ms);
    auto fl = pt::by_column(run.p, cmd::kFluid, ms);
    ASSERT_EQ(bc.misplaced + fl.misplaced, 0u);
    std::size_t fluid_columns = 0;
    for (std::size_t j = 0; j < 16; ++j)
        for (std::size_t i = 0; i < 22; ++i) {
            const double x = ms.xc(i), y = ms.yc(j);
            const bool wall = x < 0 || y < 0 || y > 12;
            const bool building = !wall && x < 3 && y > 4 && y < 6;
            const double top = wall ? 9.5 : building ? 7.0 : 2.0;
            ASSERT_FALSE(bc.at(i, j).empty()) << x << "," << y;
            EXPECT_NEAR(bc.at(i, j).front(), top - 0.5, kTol) << x << "," << y;
            if (wall) EXPECT_TRUE(fl.at(i, j).empty()) << x << "," << y;
            if (!wall && !building && x < 10) {
                EXPECT_EQ(fl.at(i, j).size(), 5u) << x << "," << y;
                ++fluid_columns;
            }
        }
    EXPECT_EQ(fluid_columns, 10u * 12u - 3u * 2u);
    for (std::size_t q = 0; q < run.p.size(); ++q)
        if (run.p.kind[q] == cmd::kBoundary && run.p.x[q] < 0) EXPECT_EQ(run.p.group[q], 0) << "walls are ground";
    const auto& w = run.report["particles"]["walls"];
    EXPECT_EQ(w["sides"].get<std::string>(), "x- y- y+");
    EXPECT_NEAR(w["top"].get<double>(), 9.5, kTol);
    EXPECT_NEAR(w["thickness"].get<double>(), 2.0, kTol);
    ASSERT_EQ(w["faces"].size(), 3u);
    EXPECT_EQ(w["faces"][0]["side"].get<std::string>(), "x-");
    EXPECT_NEAR(w["faces"][0]["inner_face"].get<double>(), 0.0, kTol);
    EXPECT_NEAR(w["faces"][0]["outer_face"].get<double>(), -2.0, kTol);
    EXPECT_NEAR(w["faces"][2]["inner_face"].get<double>(), 12.0, kTol);
    EXPECT_NEAR(w["faces"][2]["outer_face"].get<double>(), 14.0, kTol);
    const auto& e = run.report["particles"]["extent"];
    EXPECT_NEAR(e["xmin"].get<double>(), 0.0, kTol);
    EXPECT_NEAR(e["ymax"].get<double>(), 12.0, kTol);
    EXPECT_EQ(e["columns_x"].get<std::size_t>(), 20u);
    bool said = false;
    for (const auto& l : run.report["summary"])
        said |= l.get<std::string>() ==
                "particles: walls outside the extent, 2 columns (2.0 m) thick, top at z = 9.5 m: x- x -2.0 .. 0.0, "
                "y- y -2.0 .. 0.0, y+ y 12.0 .. 14.0 m (inner faces on the extent's edges)";
    EXPECT_TRUE(said) << run.report["summary"].dump();
    // A wall top given: 20 m; the building on the x- edge is not walled.
    auto high = pt::run_writer(pt::city(c.z, c.h, &c.id),
                               {{"d0", "1"}, {"fluid-box", "0,0,10,12,7.5"}, {"walls", "y+"}, {"wall-top", "20"}},
                               "walls20.h5");
    auto hb = pt::by_column(high.p, cmd::kBoundary, pt::spec(20, 14, 1.0));
    EXPECT_NEAR(hb.at(5, 12).front(), 19.5, kTol);
    EXPECT_NEAR(hb.at(5, 13).front(), 19.5, kTol);
    EXPECT_NEAR(hb.at(5, 11).front(), 1.5, kTol);
    EXPECT_NEAR(hb.at(0, 5).front(), 6.5, kTol);
    // A model one column wide can be walled (the walls are outside it).
    cmd::GridLayer sz("elevation", pt::spec(1, 12, 1.0), 0.0f), sh("building_height", sz.spec, 0.0f);
    auto thin = pt::run_writer(pt::city(sz, sh), {{"d0", "1"}, {"fluid-box", "0,0,1,12,3"}, {"walls", "x- x+"}},
                               "walls_thin.h5");
    EXPECT_EQ(pt::count_kind(thin.p, cmd::kFluid), 12u * 3u);
    // Bad sides name the option.
    const std::string msg = pt::write_error(pt::city(c.z, c.h, &c.id),
                                            {{"d0", "1"}, {"fluid-box", "0,0,4,12,7.5"}, {"walls", "x- z+"}},
                                            pt::scratch("bad_walls.h5"));
    EXPECT_NE(msg.find("particles.walls: unknown side 'z+'"), std::string::npos) << msg;
}

// A tank drawn as the extent, 3.22 x 1 m at d0 = 0.02 m, walled on every
// side: the water fills exactly the 161 x 50 columns of the extent, the
// walls' inner faces are its edges (their normals point into the tank), and
// nothing is reported rounded. An extent 3.23 m long (not whole columns) and
// a fluid box 1.228 m long are reported rounded to 3.22 and 1.22 m.
TEST(ParticlesWriter, TankWallsAndRoundedLengths) {
    const double d0 = 0.02;
    cmd::GridLayer z("elevation", pt::spec(161, 50, d0), 0.0f), h("building_height", z.spec, 0.0f);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "0.02"}, {"fluid-box", "0,0,3.22,1,0.2"},
                                               {"walls", "x- x+ y- y+"}, {"wall-top", "0.3"}},
                              "tank.h5");
    const auto ms = pt::spec(165, 54, d0, -0.04, -0.04);
    auto fl = pt::by_column(run.p, cmd::kFluid, ms);
    auto bc = pt::by_column(run.p, cmd::kBoundary, ms);
    ASSERT_EQ(fl.misplaced + bc.misplaced, 0u);
    std::size_t columns = 0;
    for (std::size_t j = 0; j < 54; ++j)
        for (std::size_t i = 0; i < 165; ++i) {
            const bool in = i >= 2 && i < 163 && j >= 2 && j < 52;
            EXPECT_EQ(fl.at(i, j).size(), in ? 10u : 0u) << i << "," << j;
            EXPECT_NEAR(bc.at(i, j).front(), in ? -0.01 : 0.29, 1e-9) << i << "," << j;
            columns += in && !fl.at(i, j).empty();
        }
    EXPECT_EQ(columns, 161u * 50u);
    EXPECT_TRUE(run.report["particles"]["rounded"].empty()) << run.report["particles"]["rounded"].dump();
    // The x- wall's inner column, at z = 0.09: its normal points into the tank, to the face at x = 0.
    for (std::size_t q = 0; q < run.p.size(); ++q)
        if (run.p.kind[q] == cmd::kBoundary && std::abs(run.p.x[q] + 0.01) < 1e-9 && std::abs(run.p.y[q] - 0.51) < 1e-9 &&
            std::abs(run.p.z[q] - 0.09) < 1e-9) {
            EXPECT_NEAR(run.p.normal_x[q], 0.01, 1e-7);
            EXPECT_NEAR(run.p.normal_y[q], 0.0, 1e-7);
            EXPECT_NEAR(run.p.normal_z[q], 0.0, 1e-7);
        }
    // Rounded: the extent 3.23 m long on a 3.3 m grid, the fluid box 1.228 m long.
    cmd::GridLayer z2("elevation", pt::spec(165, 50, d0), 0.0f), h2("building_height", z2.spec, 0.0f);
    auto r2 = pt::run_writer(pt::city(z2, h2), {{"d0", "0.02"}, {"extent", "0,0,3.23,1"},
                                                 {"fluid-box", "0,0,1.228,1,0.2"}},
                             "tank_rounded.h5");
    const auto& rd = r2.report["particles"]["rounded"];
    ASSERT_EQ(rd.size(), 2u) << rd.dump();
    EXPECT_EQ(rd[0]["what"].get<std::string>(), "extent x");
    EXPECT_NEAR(rd[0]["asked"][1].get<double>(), 3.23, 1e-9);
    EXPECT_NEAR(rd[0]["made"][1].get<double>(), 3.22, 1e-9);
    EXPECT_EQ(rd[1]["what"].get<std::string>(), "fluid 1 box x");
    EXPECT_NEAR(rd[1]["made"][1].get<double>(), 1.22, 1e-9);
    bool said = false;
    for (const auto& l : r2.report["summary"])
        said |= l.get<std::string>() ==
                "particles: rounded to whole columns of d0 = 0.0200 m: extent x 0.000 .. 3.230 -> 0.000 .. 3.220 m; "
                "fluid 1 box x 0.000 .. 1.228 -> 0.000 .. 1.220 m";
    EXPECT_TRUE(said) << r2.report["summary"].dump();
}

TEST(ParticlesWriter, FluidNeverInsideABuilding) {
    // Building of height 4 on ground 2 (roof 6) under water up to 7.5: over
    // the roof only the level 7.0 is at least d0/2 above it.
    BoxCity c(20, 20, 1.0, 2.0f, 5, 10, 5, 10, 4.0f);
    auto run = pt::run_writer(pt::city(c.z, c.h), {{"d0", "1"}, {"fluid-box", "0,0,20,20,7.5"}}, "roof.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, c.z.spec);
    for (std::size_t j = 0; j < 20; ++j)
        for (std::size_t i = 0; i < 20; ++i) {
            const bool in = i >= 5 && i < 10 && j >= 5 && j < 10;
            if (in)
                expect_column(fl.at(i, j), {7.0}, "over the roof");
            else
                expect_column(fl.at(i, j), {7.0, 6.0, 5.0, 4.0, 3.0}, "over the ground");
        }
    // Water below the roof: no fluid over the building at all.
    auto low = pt::run_writer(pt::city(c.z, c.h), {{"d0", "1"}, {"fluid-box", "0,0,20,20,6.5"}}, "roof2.h5");
    for (std::size_t q = 0; q < low.p.size(); ++q)
        if (low.p.kind[q] == cmd::kFluid)
            EXPECT_FALSE(low.p.x[q] > 5 && low.p.x[q] < 10 && low.p.y[q] > 5 && low.p.y[q] < 10);
    EXPECT_EQ(pt::count_kind(low.p, cmd::kFluid), (400u - 25u) * 4u);
}

TEST(ParticlesWriter, SeveralRegionsFirstOneWins) {
    cmd::GridLayer z("elevation", pt::spec(20, 10, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    // Region 1: x in [0, 10) surface 3 (3 levels); region 2: x in [5, 20)
    // surface 2 (2 levels) but only x >= 10 is left to it.
    auto run = pt::run_writer(pt::city(z, h),
                              {{"d0", "1"}, {"fluid-box", "0,0,10,10,3"}, {"fluid-box", "5,0,20,10,2"}}, "two.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 20; ++i) {
            if (i < 10) {
                expect_column(fl.at(i, j), {2.5, 1.5, 0.5}, "region 1");
                for (auto g : fl.group[j * 20 + i]) EXPECT_EQ(g, 1);
            } else {
                expect_column(fl.at(i, j), {1.5, 0.5}, "region 2");
                for (auto g : fl.group[j * 20 + i]) EXPECT_EQ(g, 2);
            }
        }
    EXPECT_EQ(run.report["particles"]["fluid_regions"][0]["particles"].get<std::size_t>(), 300u);
    EXPECT_EQ(run.report["particles"]["fluid_regions"][1]["particles"].get<std::size_t>(), 200u);
    // A column belongs to the first region whose water surface is above it,
    // even where that water is too shallow for a particle (0.2 m at d0 = 1
    // over ground 1.8 for x < 5): the second region does not fill it.
    cmd::GridLayer z2("elevation", pt::spec(20, 10, 1.0), 0.0f);
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 5; ++i) z2.at(i, j) = 1.8f;
    auto shallow = pt::run_writer(pt::city(z2, h),
                                  {{"d0", "1"}, {"fluid-box", "0,0,10,10,2"}, {"fluid-box", "0,0,20,10,3"}}, "two2.h5");
    auto fs = pt::by_column(shallow.p, cmd::kFluid, z2.spec);
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 20; ++i)
            EXPECT_EQ(fs.at(i, j).size(), i < 5 ? 0u : (i < 10 ? 2u : 3u)) << i << "," << j;
    const auto& r1 = shallow.report["particles"]["fluid_regions"][0];
    EXPECT_EQ(r1["open_columns"].get<std::size_t>(), 100u);
    EXPECT_NEAR(r1["volume_asked"].get<double>(), 50 * 0.2 + 50 * 2.0, 1e-5);
    EXPECT_EQ(r1["layers"]["min"].get<std::size_t>(), 0u);
}

// Random terrain with buildings under deep water: (a) no fluid particle
// within d0/2 of any boundary particle (all pairs); (b) no leak path: every
// column within n0 of a fluid column has a contiguous boundary stack from its
// top down to below that fluid column's surface Z (n0 >= 2), so water cannot
// pass between columns under the surface.
TEST(ParticlesWriter, NoFluidNearBoundaryAndNoLeakPath) {
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> ground(0.0f, 4.0f), height(0.0f, 12.0f), coin(0.0f, 1.0f);
    for (int n0 : {1, 2, 3}) {
        const double d0 = 1.0;
        const std::size_t nx = 18, ny = 16;
        cmd::GridLayer z("elevation", pt::spec(nx, ny, d0)), h("building_height", z.spec, 0.0f);
        for (auto& v : z.values) v = ground(rng);
        for (auto& v : h.values) v = coin(rng) < 0.2f ? height(rng) : 0.0f;
        auto run = pt::run_writer(pt::city(z, h),
                                  {{"d0", "1"}, {"n0", std::to_string(n0)}, {"fluid-box", "0,0,18,16,9.3"}}, "leak.h5");
        ASSERT_GT(pt::count_kind(run.p, cmd::kFluid), 0u);
        double closest = INFINITY;
        for (std::size_t f = 0; f < run.p.size(); ++f) {
            if (run.p.kind[f] != cmd::kFluid) continue;
            for (std::size_t b = 0; b < run.p.size(); ++b) {
                if (run.p.kind[b] != cmd::kBoundary) continue;
                const double dx = run.p.x[f] - run.p.x[b], dy = run.p.y[f] - run.p.y[b], dz = run.p.z[f] - run.p.z[b];
                closest = std::min(closest, std::sqrt(dx * dx + dy * dy + dz * dz));
            }
        }
        EXPECT_GE(closest, 0.5 * d0) << "n0 " << n0;

        auto bc = pt::by_column(run.p, cmd::kBoundary, z.spec);
        auto fc = pt::by_column(run.p, cmd::kFluid, z.spec);
        for (std::size_t j = 0; j < ny; ++j)
            for (std::size_t i = 0; i < nx; ++i) {
                const auto& water = fc.at(i, j);
                if (water.empty()) continue;
                const auto& own = bc.at(i, j);
                ASSERT_FALSE(own.empty());
                const double floor_z = own.front();  // the fluid column's top boundary particle, Z - d0/2
                EXPECT_GE(water.back() - floor_z, d0 - kTol);
                for (long dj = -n0; dj <= n0; ++dj)
                    for (long di = -n0; di <= n0; ++di) {
                        const long ii = static_cast<long>(i) + di, jj = static_cast<long>(j) + dj;
                        if (ii < 0 || jj < 0 || ii >= static_cast<long>(nx) || jj >= static_cast<long>(ny)) continue;
                        const auto& s = bc.at(static_cast<std::size_t>(ii), static_cast<std::size_t>(jj));
                        ASSERT_FALSE(s.empty());
                        for (std::size_t a = 1; a < s.size(); ++a) ASSERT_NEAR(s[a - 1] - s[a], d0, kTol);
                        // floor((Z'-m)/d0 + 1/2) >= (Z'-m)/d0 - 1/2 puts the bottom
                        // at most (3/2 - n0) d0 above the neighbourhood minimum.
                        if (n0 >= 2)
                            EXPECT_LT(s.back(), floor_z) << "leak next to (" << i << "," << j << ")";
                        else
                            EXPECT_LE(s.back(), floor_z + 0.5 * d0 + kTol);
                    }
            }
    }
}

TEST(ParticlesWriter, CoarseGridsAreResampledToD0) {
    // A 2 m grid with a 2-cell (4 m) building at cells [5, 10) x [4, 8), read at
    // d0 = 1: the footprint becomes columns [10, 20) x [8, 16).
    const int n0 = 2;
    BoxCity c(20, 12, 2.0, 1.0f, 5, 10, 4, 8, 6.0f, 5);
    auto run = pt::run_writer(pt::city(c.z, c.h, &c.id), {{"d0", "1"}, {"n0", "2"}}, "coarse.h5");
    EXPECT_TRUE(run.report["particles"]["grid"]["resampled"].get<bool>());
    EXPECT_EQ(run.report["particles"]["grid"]["nx"].get<std::size_t>(), 40u);
    EXPECT_EQ(run.report["particles"]["grid"]["ny"].get<std::size_t>(), 24u);
    const std::size_t fw = 10, fh = 8, ring = fw * fh - (fw - 2 * n0) * (fh - 2 * n0);
    EXPECT_EQ(run.p.size(), (40u * 24u - fw * fh) * n0 + ring * (6 + n0) + (fw * fh - ring) * n0);
    auto cols = pt::by_column(run.p, cmd::kBoundary, pt::spec(40, 24, 1.0));
    EXPECT_EQ(cols.misplaced, 0u);
    EXPECT_EQ(cols.at(10, 8).size(), 8u);
    EXPECT_NEAR(cols.at(10, 8).front(), 6.5, kTol);
    EXPECT_EQ(cols.at(9, 8).size(), 2u);
    EXPECT_EQ(cols.group[8 * 40 + 10].front(), 5);
}

TEST(ParticlesWriter, ExtentCropsTheModel) {
    cmd::GridLayer z("elevation", pt::spec(30, 20, 1.0, 1000, 2000), 0.0f), h("building_height", z.spec, 0.0f);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"extent", "1005,2002,1015,2010"}}, "extent.h5");
    EXPECT_EQ(run.p.size(), 10u * 8u * 2u);
    for (std::size_t q = 0; q < run.p.size(); ++q) {
        EXPECT_GT(run.p.x[q], 1005);
        EXPECT_LT(run.p.x[q], 1015);
        EXPECT_GT(run.p.y[q], 2002);
        EXPECT_LT(run.p.y[q], 2010);
    }
    const auto& b = run.report["particles"]["bounds"];
    EXPECT_DOUBLE_EQ(b["xmin"].get<double>(), 1005.5);
    EXPECT_DOUBLE_EQ(b["xmax"].get<double>(), 1014.5);
    EXPECT_DOUBLE_EQ(b["ymin"].get<double>(), 2002.5);
    EXPECT_DOUBLE_EQ(b["zmin"].get<double>(), -1.5);
    EXPECT_DOUBLE_EQ(b["zmax"].get<double>(), -0.5);
}

TEST(ParticlesWriter, FileAttributesAndReport) {
    cmd::GridLayer z("elevation", pt::spec(8, 8, 0.5), 1.0f), h("building_height", z.spec, 0.0f);
    auto data = pt::city(z, h);
    data.meta.crs_epsg = 6677;
    // d0 not given: the elevation grid's cell size.
    auto run = pt::run_writer(data, {{"fluid-box", "0,0,2,2,3"}}, "attrs.h5");
    EXPECT_DOUBLE_EQ(run.attr.d0, 0.5);
    EXPECT_EQ(run.attr.n0, 2);
    EXPECT_DOUBLE_EQ(run.attr.smoothing_length, 0.6);
    EXPECT_EQ(run.attr.crs_epsg, 6677);
    EXPECT_TRUE(std::filesystem::exists(run.file.string() + ".xmf"));
    const auto& r = run.report["particles"];
    EXPECT_EQ(r["boundary"].get<std::size_t>(), pt::count_kind(run.p, cmd::kBoundary));
    EXPECT_EQ(r["fluid"].get<std::size_t>(), pt::count_kind(run.p, cmd::kFluid));
    // 4 x 4 columns, levels 2.75, 2.25, 1.75, 1.25 (>= ground 1 + clearance 0.25).
    EXPECT_EQ(r["fluid"].get<std::size_t>(), 16u * 4u);
    EXPECT_GT(r["peak_memory_bytes"].get<std::size_t>(), 0u);
    EXPECT_GE(r["seconds"].get<double>(), 0.0);
    EXPECT_EQ(r["total"].get<std::size_t>(), run.p.size());
}

// Bad input: one clear error, and neither the file nor its sidecar appears.
TEST(ParticlesWriter, BadInputFailsWithoutOutput) {
    cmd::GridLayer z("elevation", pt::spec(10, 10, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    const auto good = pt::city(z, h);
    cmd::Dataset no_height;
    no_height.grids["elevation"] = z;
    auto nan = good;
    nan.grids["elevation"].at(3, 4) = NAN;
    auto nodata = good;
    nodata.grids["building_height"].at(1, 1) = nodata.grids["building_height"].nodata;
    auto negative = good;
    negative.grids["building_height"].at(2, 2) = -3.0f;
    auto tall = good;
    tall.grids["building_height"].at(2, 2) = 1e9f;
    // Every other column 5 km high at d0 = 1 cm: 5 x 10^5 layers each, 1.2 x
    // 10^9 particles in all, refused before anything is allocated.
    cmd::GridLayer cz("elevation", pt::spec(80, 60, 0.01), 0.0f), ch("building_height", cz.spec, 0.0f);
    for (std::size_t j = 0; j < 60; ++j)
        for (std::size_t i = 0; i < 80; ++i) ch.at(i, j) = (i + j) % 2 ? 5000.0f : 0.0f;
    const auto huge = pt::city(cz, ch);

    struct Case {
        const char* name;
        const cmd::Dataset* data;
        Options opts;
        const char* message;
    };
    const Case cases[] = {
        {"missing building_height", &no_height, {{"d0", "1"}}, "building_height"},
        {"NaN elevation", &nan, {{"d0", "1"}}, "NaN"},
        {"nodata height", &nodata, {{"d0", "1"}}, "nodata"},
        {"negative height", &negative, {{"d0", "1"}}, "negative"},
        {"absurd height", &tall, {{"d0", "1"}}, "particle layers"},
        {"too many particles", &huge, {{"d0", "0.01"}}, "more than 1,000,000,000"},
        {"negative d0", &good, {{"d0", "-1"}}, "d0"},
        {"n0 zero", &good, {{"n0", "0"}}, "n0"},
        {"extent of 3 numbers", &good, {{"extent", "0,0,5"}}, "four numbers"},
        {"extent outside the grid", &good, {{"extent", "0,0,50,5"}}, "outside"},
        {"extent inverted", &good, {{"extent", "5,0,1,5"}}, "xmin < xmax"},
        {"fluid box of 4 numbers", &good, {{"fluid-box", "0,0,5,5"}}, "five numbers"},
        {"fluid box text", &good, {{"fluid-box", "0,0,5,5,deep"}}, "not a finite number"},
        {"fluid box outside", &good, {{"fluid-box", "100,100,105,105,3"}}, "holds no particle column"},
        {"fluid box far outside", &good, {{"fluid-box", "1e300,1e300,2e300,2e300,3"}}, "holds no particle column"},
        {"fluid below ground", &good, {{"fluid-box", "0,0,5,5,0.5"}}, "makes no fluid particle"},
        {"negative depth", &good, {{"fluid-depth", "0,0,5,5,-2"}}, "depth must be positive"},
        {"clearance negative", &good, {{"fluid-clearance", "-0.1"}, {"fluid-box", "0,0,5,5,3"}}, "at least 0"},
    };
    for (const auto& c : cases) {
        const auto out = pt::scratch(std::string("bad_") + std::to_string(&c - cases) + ".h5");
        std::filesystem::remove(out);
        const std::string msg = pt::write_error(*c.data, c.opts, out);
        EXPECT_NE(msg.find(c.message), std::string::npos) << c.name << ": got '" << msg << "'";
        EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name << ": one line";
        EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
        EXPECT_FALSE(std::filesystem::exists(out.string() + ".xmf")) << c.name;
    }
}

// ------------------------------------------------------------------ normals

namespace {

// The normal written for every boundary particle of a run, against the brute
// force (particle_test_support.hpp) on the grids; fluid particles have none.
// `beyond` is the top of the solid beyond the model's edge next to edge
// column (i, j).
template <class Beyond>
void expect_normals_match_brute_force(const pt::Run& run, const cmd::GridLayer& z, const cmd::GridLayer& h,
                                      Beyond beyond, const std::string& what) {
    const cmd::GridSpec& s = z.spec;
    auto top = [&](std::size_t i, std::size_t j) {
        return static_cast<double>(z.at(i, j)) + static_cast<double>(h.at(i, j));
    };
    ASSERT_TRUE(run.p.has_normals()) << what;
    ASSERT_EQ(run.p.normal_x.size(), run.p.size()) << what;
    std::size_t checked = 0;
    for (std::size_t q = 0; q < run.p.size(); ++q) {
        const double gx = run.p.normal_x[q], gy = run.p.normal_y[q], gz = run.p.normal_z[q];
        if (run.p.kind[q] == cmd::kFluid) {
            ASSERT_EQ(gx, 0.0) << what;
            ASSERT_EQ(gy, 0.0) << what;
            ASSERT_EQ(gz, 0.0) << what;
            continue;
        }
        const pt::Vec3 want = pt::brute_force_normal(s, top, beyond, run.p.x[q], run.p.y[q], run.p.z[q]);
        // float32 on disk
        const double tol = 1e-6 * (1 + std::abs(want.x) + std::abs(want.y) + std::abs(want.z));
        ASSERT_NEAR(gx, want.x, tol) << what << " particle " << q << " at (" << run.p.x[q] << ", " << run.p.y[q]
                                     << ", " << run.p.z[q] << ")";
        ASSERT_NEAR(gy, want.y, tol) << what << " particle " << q;
        ASSERT_NEAR(gz, want.z, tol) << what << " particle " << q;
        ++checked;
    }
    EXPECT_EQ(checked, pt::count_kind(run.p, cmd::kBoundary)) << what;
}

// The normals of the particles of column (i, j) of a d0 = 1 lattice from
// (0, 0), from the top.
std::vector<pt::Vec3> column_normals(const pt::Run& run, std::size_t i, std::size_t j) {
    std::vector<std::pair<double, pt::Vec3>> v;
    for (std::size_t q = 0; q < run.p.size(); ++q)
        if (run.p.kind[q] == cmd::kBoundary && std::abs(run.p.x[q] - (i + 0.5)) < 1e-9 &&
            std::abs(run.p.y[q] - (j + 0.5)) < 1e-9)
            v.push_back({run.p.z[q], {run.p.normal_x[q], run.p.normal_y[q], run.p.normal_z[q]}});
    std::sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.first > b.first; });
    std::vector<pt::Vec3> out;
    for (auto& [z, n] : v) out.push_back(n);
    return out;
}

void expect_vec(const pt::Vec3& got, double x, double y, double z, const std::string& where) {
    EXPECT_NEAR(got.x, x, 1e-6) << where;
    EXPECT_NEAR(got.y, y, 1e-6) << where;
    EXPECT_NEAR(got.z, z, 1e-6) << where;
}

}  // namespace

// Random grids with buildings (strips of one column included): every normal
// equals the brute-force nearest point of the fluid side over the whole
// solid, the model's edge columns' ground continuing outwards.
TEST(ParticlesWriterNormals, RandomGridsMatchBruteForce) {
    std::mt19937 rng(16);
    std::uniform_real_distribution<float> ground(0.0f, 4.0f), height(0.0f, 9.0f), coin(0.0f, 1.0f);
    const double spacings[] = {0.5, 1.0, 2.0};
    for (int trial = 0; trial < 9; ++trial) {
        const std::size_t nx = 1 + rng() % 15, ny = 1 + rng() % 13;
        const double d0 = spacings[trial % 3];
        const int n0 = 1 + trial % 3;
        cmd::GridLayer z("elevation", pt::spec(nx, ny, d0, -20.0, 35.0));
        cmd::GridLayer h("building_height", z.spec, 0.0f);
        for (auto& v : z.values) v = ground(rng);
        // Some heights on whole d0 (exact ties between faces), some not.
        for (auto& v : h.values) v = coin(rng) < 0.3f ? (coin(rng) < 0.5f ? std::round(height(rng)) : height(rng)) : 0.0f;
        auto run = pt::run_writer(pt::city(z, h),
                                  {{"d0", std::to_string(d0)}, {"n0", std::to_string(n0)},
                                   {"fluid-box", "-20,35,-10,45,12"}},
                                  "normals_random.h5");
        // Beyond the edge the edge columns' ground continues (not their buildings).
        auto beyond = [&](std::size_t i, std::size_t j) { return static_cast<double>(z.at(i, j)); };
        expect_normals_match_brute_force(run, z, h, beyond, "trial " + std::to_string(trial));
    }
}

// Hand cases at d0 = 1, n0 = 2.
TEST(ParticlesWriterNormals, FlatGroundPointsUp) {
    cmd::GridLayer z("elevation", pt::spec(6, 5, 1.0), 3.0f), h("building_height", z.spec, 0.0f);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"n0", "3"}}, "normals_flat.h5");
    for (std::size_t j = 0; j < 5; ++j)
        for (std::size_t i = 0; i < 6; ++i) {
            const auto n = column_normals(run, i, j);
            ASSERT_EQ(n.size(), 3u);
            // Layer a: (0, 0, (a + 1/2) d0), also at the model's edge (not sideways).
            for (int a = 0; a < 3; ++a) expect_vec(n[a], 0, 0, a + 0.5, "flat layer " + std::to_string(a));
        }
}

// A box building 4 m high (columns [3, 9) x [2, 8)) on ground 0: the roof
// points up, a wall horizontally to its nearer face, a wall particle below the
// ground surface to the edge at the wall's foot; the street beside points up.
TEST(ParticlesWriterNormals, BoxBuilding) {
    BoxCity c(12, 10, 1.0, 0.0f, 3, 9, 2, 8, 4.0f);
    auto run = pt::run_writer(pt::city(c.z, c.h, &c.id), {{"d0", "1"}, {"n0", "2"}}, "normals_box.h5");
    // West wall column i = 3, j = 5: particles 3.5 .. -1.5 (roof 4, ground's lowest layer -1.5).
    const auto w = column_normals(run, 3, 5);
    ASSERT_EQ(w.size(), 6u);
    expect_vec(w[0], 0, 0, 0.5, "roof particle of the wall (tie with the face: up)");
    expect_vec(w[1], -0.5, 0, 0, "wall at 2.5");
    expect_vec(w[2], -0.5, 0, 0, "wall at 1.5");
    expect_vec(w[3], -0.5, 0, 0, "wall at 0.5");
    expect_vec(w[4], -0.5, 0, 0.5, "below the ground surface: to the edge at the wall's foot");
    expect_vec(w[5], -0.5, 0, 1.5, "deepest");
    // Second wall column i = 4: one more column from the west face.
    const auto w2 = column_normals(run, 4, 5);
    ASSERT_EQ(w2.size(), 6u);
    expect_vec(w2[0], 0, 0, 0.5, "roof");
    expect_vec(w2[1], 0, 0, 1.5, "the roof and the west face both 1.5 away: up");
    expect_vec(w2[2], -1.5, 0, 0, "the west face 1.5 away");
    // Roof interior: the n0 roof layers point up.
    const auto in = column_normals(run, 5, 5);
    ASSERT_EQ(in.size(), 2u);
    expect_vec(in[0], 0, 0, 0.5, "roof interior");
    expect_vec(in[1], 0, 0, 1.5, "roof interior, second layer");
    // The street beside the wall: up.
    const auto st = column_normals(run, 2, 5);
    ASSERT_EQ(st.size(), 2u);
    expect_vec(st[0], 0, 0, 0.5, "street");
    expect_vec(st[1], 0, 0, 1.5, "street, second layer");
    // The building's south-west corner column (3, 2): the west and south
    // faces are equally near (the smaller x component wins); below the ground
    // the two edges at the walls' feet (again west).
    const auto cw = column_normals(run, 3, 2);
    ASSERT_EQ(cw.size(), 6u);
    expect_vec(cw[1], -0.5, 0, 0, "corner column at 2.5");
    expect_vec(cw[4], -0.5, 0, 0.5, "corner column below the ground");
    // The east wall points east.
    const auto e = column_normals(run, 8, 5);
    ASSERT_EQ(e.size(), 6u);
    expect_vec(e[2], 0.5, 0, 0, "east wall");
}

// A corner of the fluid side: column (0, 0) with its two side neighbours
// high and the diagonal one low: deep in it the nearest fluid point is the
// corner point of the low column's box.
TEST(ParticlesWriterNormals, CornerPoint) {
    cmd::GridLayer z("elevation", pt::spec(4, 4, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    // Everything 5 m high except column (2, 2) and beyond it.
    for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i < 4; ++i) h.at(i, j) = (i >= 2 && j >= 2) ? 0.0f : 5.0f;
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"n0", "2"}}, "normals_corner.h5");
    // Column (1, 1): its neighbours (2, 1) and (1, 2) are 5 m, (2, 2) 0 m.
    const auto n = column_normals(run, 1, 1);
    // A = floor(5 + 1/2) + 1 = 6: particles 4.5 .. -1.5.
    ASSERT_EQ(n.size(), 7u);
    expect_vec(n[0], 0, 0, 0.5, "top");
    expect_vec(n[1], 0.5, 0.5, 0, "to the vertical edge of the low column");
    expect_vec(n[5], 0.5, 0.5, 0.5, "below the ground: to the corner point");
    expect_vec(n[6], 0.5, 0.5, 1.5, "deepest: to the corner point");
}

// A step in the ground, 1 d0 down to the east: the upper column's top
// particle points up (tie with the face: up), the next to the step's foot
// edge, the lower column up.
TEST(ParticlesWriterNormals, GroundStep) {
    cmd::GridLayer z("elevation", pt::spec(6, 3, 1.0)), h("building_height", z.spec, 0.0f);
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t i = 0; i < 6; ++i) z.at(i, j) = i < 3 ? 1.0f : 0.0f;
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"n0", "2"}}, "normals_step.h5");
    const auto up = column_normals(run, 2, 1);
    ASSERT_EQ(up.size(), 3u);  // A = floor(1 + 1/2) + 1 = 2
    expect_vec(up[0], 0, 0, 0.5, "upper top");
    expect_vec(up[1], 0.5, 0, 0.5, "upper, at the lower ground's top layer: the step's foot");
    expect_vec(up[2], 0.5, 0, 1.5, "upper, deepest");
    const auto low = column_normals(run, 3, 1);
    ASSERT_EQ(low.size(), 2u);
    expect_vec(low[0], 0, 0, 0.5, "lower top");
    expect_vec(low[1], 0, 0, 1.5, "lower second");
    // Every ghost node (position + 2 normal) lies on the fluid side, above the
    // column it is over.
    for (std::size_t q = 0; q < run.p.size(); ++q) {
        if (run.p.kind[q] != cmd::kBoundary) continue;
        const double gx = run.p.x[q] + 2 * run.p.normal_x[q], gz = run.p.z[q] + 2 * run.p.normal_z[q];
        const double ground = gx < 3 ? 1.0 : 0.0;
        EXPECT_GE(gz, ground - 1e-6) << "ghost of particle at x " << run.p.x[q] << " z " << run.p.z[q];
    }
}

// ------------------------------------------------------------------ the water asked and made

// A laboratory column: 0.55 m of water at d0 = 0.02 m is 27.5 layers. The
// default rounds the depth down to 27 layers (0.54 m: the top particle at
// 0.54, d0/2 below the water surface, the lowest at 0.02, 3 d0/2 above the
// floor); clearance 0 rounds to the nearest, 28 (0.56 m). The report gives the
// depth and volume asked and made.
TEST(ParticlesWriterWater, DepthAndVolumeMadeAgainstAsked) {
    const double d0 = 0.02;
    cmd::GridLayer z("elevation", pt::spec(100, 50, d0), 0.0f), h("building_height", z.spec, 0.0f);
    for (const char* clearance : {"0.5", "0"}) {
        const bool down = std::string(clearance) == "0.5";
        auto run = pt::run_writer(pt::city(z, h), {{"d0", "0.02"}, {"fluid-box", "0,0,1.22,1,0.55"},
                                                  {"fluid-clearance", clearance}},
                                  "tank_column.h5");
        const std::size_t layers = down ? 27 : 28;
        auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
        ASSERT_EQ(fl.misplaced, 0u);
        ASSERT_EQ(fl.at(0, 0).size(), layers);
        EXPECT_NEAR(fl.at(0, 0).front(), 0.54, 1e-9) << "top particle d0/2 below the water surface";
        EXPECT_NEAR(fl.at(0, 0).back(), down ? 0.02 : 0.0, 1e-9);
        const auto& r = run.report["particles"]["fluid_regions"][0];
        EXPECT_EQ(r["columns"].get<std::size_t>(), 61u * 50u);
        EXPECT_EQ(r["open_columns"].get<std::size_t>(), 61u * 50u);
        EXPECT_NEAR(r["open_area"].get<double>(), 1.22, 1e-9);
        EXPECT_NEAR(r["surface"]["min"].get<double>(), 0.55, 1e-9);
        EXPECT_NEAR(r["depth_asked"]["max"].get<double>(), 0.55, 1e-9);
        EXPECT_NEAR(r["depth_made"]["min"].get<double>(), layers * d0, 1e-9);
        EXPECT_NEAR(r["depth_made"]["max"].get<double>(), layers * d0, 1e-9);
        EXPECT_EQ(r["layers"]["max"].get<std::size_t>(), layers);
        EXPECT_NEAR(r["volume_asked"].get<double>(), 0.55 * 1.22 * 1.0, 1e-9);
        EXPECT_NEAR(r["volume_made"].get<double>(), 61 * 50 * layers * d0 * d0 * d0, 1e-9);
        EXPECT_NEAR(r["volume_difference_percent"].get<double>(), 100.0 * (layers * d0 - 0.55) / 0.55, 1e-6);
        EXPECT_NEAR(r["largest_depth_difference"].get<double>(), layers * d0 - 0.55, 1e-9);
        // The printed line a user checks.
        bool said = false;
        for (const auto& l : run.report["summary"]) {
            const std::string line = l.get<std::string>();
            if (line.rfind("particles: fluid 1 ", 0) != 0) continue;
            said = true;
            const std::string want = std::string("depth asked 0.550 m, made ") + (down ? "0.540" : "0.560") +
                                     " m (" + std::to_string(layers) + " layers); volume asked 0.6710 m3, made " +
                                     (down ? "0.6588" : "0.6832") + " m3 (" + (down ? "-1.82" : "+1.82") +
                                     " %); largest depth difference " + (down ? "-0.010" : "+0.010") + " m";
            EXPECT_NE(line.find(want), std::string::npos) << line;
            EXPECT_NE(line.find("water surface 0.550 m over 3,050 columns (1.220 m2)"), std::string::npos) << line;
        }
        EXPECT_TRUE(said);
    }
}

// One water surface over a slope and a building: the depth asked varies by
// column; each open column (water surface above the ground or roof) gets
// floor(S - Z) layers at d0 = 1 (the lowest at least d0/2 above the surface);
// volumes and the largest difference summed independently here.
TEST(ParticlesWriterWater, SlopeUnderOneSurface) {
    cmd::GridLayer z("elevation", pt::spec(20, 6, 1.0)), h("building_height", z.spec, 0.0f);
    for (std::size_t j = 0; j < 6; ++j)
        for (std::size_t i = 0; i < 20; ++i) z.at(i, j) = 0.37f * static_cast<float>(i);
    // A building 1.5 m high on columns 2..3 (roofs 2.24, 2.61), one 9 m high on column 5 (dry).
    for (std::size_t j = 0; j < 6; ++j) h.at(2, j) = h.at(3, j) = 1.5f, h.at(5, j) = 9.0f;
    const double S = 4.3;
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"fluid-box", "0,0,20,6,4.3"}}, "slope_water.h5");
    auto fl = pt::by_column(run.p, cmd::kFluid, z.spec);
    double asked = 0, largest = 0;
    std::size_t open = 0, made = 0;
    for (std::size_t j = 0; j < 6; ++j)
        for (std::size_t i = 0; i < 20; ++i) {
            const double Z = static_cast<double>(z.at(i, j)) + static_cast<double>(h.at(i, j)), depth = S - Z;
            const std::size_t n = depth > 0 ? static_cast<std::size_t>(std::floor(depth + 1e-9)) : 0;
            ASSERT_EQ(fl.at(i, j).size(), n) << i << "," << j;
            if (n) {
                EXPECT_NEAR(fl.at(i, j).front(), S - 0.5, 1e-9);
                EXPECT_GE(fl.at(i, j).back() - Z, 0.5 - 1e-9);
                EXPECT_LT(fl.at(i, j).back() - Z, 1.5);
            }
            if (depth <= 0) continue;
            ++open;
            made += n;
            asked += depth;
            if (std::abs(n - depth) > std::abs(largest)) largest = n - depth;
        }
    const auto& r = run.report["particles"]["fluid_regions"][0];
    EXPECT_EQ(r["open_columns"].get<std::size_t>(), open);
    EXPECT_EQ(r["columns"].get<std::size_t>(), 120u);
    EXPECT_EQ(r["particles"].get<std::size_t>(), made);
    EXPECT_NEAR(r["volume_asked"].get<double>(), asked, 1e-6);
    EXPECT_NEAR(r["volume_made"].get<double>(), static_cast<double>(made), 1e-9);
    EXPECT_NEAR(r["largest_depth_difference"].get<double>(), largest, 1e-6);
    EXPECT_NEAR(r["depth_asked"]["max"].get<double>(), S, 1e-9);
    EXPECT_EQ(r["layers"]["min"].get<std::size_t>(), 0u);  // the shallow columns up the slope
    EXPECT_EQ(r["layers"]["max"].get<std::size_t>(), 4u);
}

// ------------------------------------------------------------------ elevation_source

// A hand-made elevation_source grid (issue 18 item 7): 10 x 10 columns, code 2
// (extrapolated) on x < 2, y < 8; code 3 (water level, depth unknown) on
// y >= 8; code 4 (bathymetry) on x >= 8, y < 8; the rest 1. Water over
// x < 5. One warning line with the counts and shares (walls outside the
// extent not counted); code 0 inside the extent is an error, outside it not.
TEST(ParticlesWriterSource, WarnsOnInventedGroundAndRefusesNoData) {
    cmd::GridLayer z("elevation", pt::spec(10, 10, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    cmd::GridLayer src("elevation_source", z.spec, 1.0f);
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 10; ++i)
            src.at(i, j) = j >= 8 ? 3.0f : (i < 2 ? 2.0f : (i >= 8 ? 4.0f : 1.0f));
    auto data = pt::city(z, h);
    data.grids["elevation_source"] = src;
    auto run = pt::run_writer(data, {{"d0", "1"}, {"fluid-box", "0,0,5,10,3"}, {"walls", "x- y-"}}, "source.h5");
    const auto& es = run.report["particles"]["elevation_source"];
    EXPECT_EQ(es["columns"].get<std::size_t>(), 100u);
    EXPECT_EQ(es["extrapolated"]["columns"].get<std::size_t>(), 16u);
    EXPECT_NEAR(es["extrapolated"]["share_percent"].get<double>(), 16.0, 1e-9);
    EXPECT_EQ(es["extrapolated"]["fluid_columns"].get<std::size_t>(), 16u);
    EXPECT_EQ(es["water_level_only"]["columns"].get<std::size_t>(), 20u);
    EXPECT_EQ(es["water_level_only"]["fluid_columns"].get<std::size_t>(), 10u);
    EXPECT_EQ(es["bathymetry"]["columns"].get<std::size_t>(), 16u);
    EXPECT_EQ(es["data"]["columns"].get<std::size_t>(), 48u);
    const std::string want =
        "particles: warning: of the model's 100 columns, 16 (16.0 %) on elevation extrapolated beyond the data "
        "(elevation_source 2, 16 with fluid) and 20 (20.0 %) on sea or water whose level is known but not its depth "
        "(elevation_source 3, 10 with fluid): their boundary particles stand on an invented ground; check the model "
        "there, or give an extent without them or bathymetry";
    ASSERT_EQ(run.report["particles"]["warnings"].size(), 1u);
    EXPECT_EQ(run.report["particles"]["warnings"][0].get<std::string>(), want);
    bool said = false;
    for (const auto& l : run.report["summary"]) said |= l.get<std::string>() == want;
    EXPECT_TRUE(said);
    // Only data and bathymetry: no warning.
    auto clean = data;
    for (auto& v : clean.grids["elevation_source"].values) v = v == 4.0f ? 4.0f : 1.0f;
    auto quiet = pt::run_writer(clean, {{"d0", "1"}}, "source_clean.h5");
    EXPECT_TRUE(quiet.report["particles"]["warnings"].empty());
    // Code 0 inside the extent: an error naming the layer, the count and the first column; outside it: fine.
    auto hole = data;
    hole.grids["elevation_source"].at(6, 2) = 0.0f;
    const std::string msg = pt::write_error(hole, {{"d0", "1"}}, pt::scratch("source_hole.h5"));
    EXPECT_NE(msg.find("grid layer 'elevation_source' says there is no elevation data (code 0) at 1 particle columns "
                       "inside the model extent, first at (6.5, 2.5)"),
              std::string::npos) << msg;
    EXPECT_FALSE(std::filesystem::exists(pt::scratch("source_hole.h5")));
    auto ok = pt::run_writer(hole, {{"d0", "1"}, {"extent", "0,3,10,10"}}, "source_cropped.h5");
    EXPECT_EQ(ok.report["particles"]["elevation_source"]["columns"].get<std::size_t>(), 70u);
    // Not a code.
    auto bad = data;
    bad.grids["elevation_source"].at(1, 1) = 7.0f;
    EXPECT_NE(pt::write_error(bad, {{"d0", "1"}}, pt::scratch("source_bad.h5")).find("a code other than 0 .. 4"),
              std::string::npos);
}

// Issue 17 item 4: a 2D x-z model along a line of the elevation grid. A
// slope z = 0.1 x with a 5 m building (id 3) on it, the line from (2, 2) to
// (30, 30) (39.6 m, 79 columns of 0.5 m), water up to z = 2 m over the box
// 0,0,12,12 (map coordinates). The model: every particle at y = 0; column i
// at s = (i + 1/2) d0 has its top boundary particle d0/2 below the solid
// surface Z(x(s), y(s)) (+ 5 m in the building), normals in the x-z plane;
// fluid only where the line is in the box (s <= 10 sqrt 2 = 14.14 m) and
// below the surface; the line's ground as a CMD grid of one row beside it.
TEST(ParticlesWriter, TransectIsAnXZModelAlongTheLine) {
    const double d = 1.0, d0 = 0.5;
    cmd::GridLayer z("elevation", pt::spec(40, 40, d), 0.0f), h("building_height", pt::spec(40, 40, d), 0.0f),
        id("building_id", pt::spec(40, 40, d), 0.0f);
    for (std::size_t j = 0; j < 40; ++j)
        for (std::size_t i = 0; i < 40; ++i) {
            z.at(i, j) = static_cast<float>(0.1 * z.spec.xc(i));
            if (i >= 20 && i < 24 && j >= 18 && j < 26) h.at(i, j) = 5.0f, id.at(i, j) = 3.0f;
        }
    const auto data = pt::city(z, h, &id);
    auto run = pt::run_writer(data, {{"d0", "0.5"}, {"transect", "2,2,30,30"}, {"fluid-box", "0,0,12,12,2.0"}},
                              "transect.h5");
    const double L = std::hypot(28.0, 28.0), c = 1 / std::sqrt(2.0);
    const auto n = static_cast<std::size_t>(std::floor(L / d0));
    EXPECT_EQ(run.report["particles"]["transect"]["columns"].get<std::size_t>(), n);
    EXPECT_NEAR(run.report["particles"]["transect"]["length"].get<double>(), L, 1e-9);
    EXPECT_EQ(run.attr.crs_epsg, 0) << "the model's plane is not the map's";
    ASSERT_TRUE(run.p.has_normals());
    // The solid surface at s, as the writer samples it (bilinear elevation, nearest building).
    auto surface = [&](double s) {
        const double x = 2 + s * c, y = 2 + s * c;
        const auto i = static_cast<std::size_t>(std::floor(x)), j = static_cast<std::size_t>(std::floor(y));
        const double ground = 0.1 * std::clamp(x, 0.5, 39.5);
        return ground + h.at(i, j);
    };
    std::vector<double> top(n, -1e9);
    std::size_t fluid = 0, boundary = 0, building = 0;
    for (std::size_t q = 0; q < run.p.size(); ++q) {
        ASSERT_EQ(run.p.y[q], 0.0);
        const double s = run.p.x[q];
        const auto i = static_cast<std::size_t>(std::floor(s / d0));
        ASSERT_LT(i, n);
        EXPECT_NEAR(s, (static_cast<double>(i) + 0.5) * d0, 1e-9);
        if (run.p.kind[q] == cmd::kFluid) {
            ++fluid;
            EXPECT_LT(s, 10 * std::sqrt(2.0)) << "fluid only where the line is in the box";
            EXPECT_LE(run.p.z[q], 2.0 - 0.5 * d0 + 1e-9);
            EXPECT_GE(run.p.z[q], surface(s) + 0.5 * d0 - 1e-9);
            continue;
        }
        ++boundary;
        building += run.p.group[q] == 3;
        top[i] = std::max(top[i], run.p.z[q]);
        EXPECT_EQ(run.p.normal_y[q], 0.0) << "normals in the x-z plane";
        const double nx = run.p.normal_x[q], nz = run.p.normal_z[q];
        EXPECT_GT(std::hypot(nx, nz), 0.0) << "a boundary particle without a normal at s = " << s;
        // Its image point p + n lies on the solid's surface: at or above the
        // top of the column it is in (or, on a column's side, of a neighbour).
        const double xs = s + nx, zs = run.p.z[q] + nz;
        if (std::abs(std::remainder(xs, d0)) > 1e-9) {  // on a column's top
            const auto k = static_cast<std::size_t>(std::floor(xs / d0));
            EXPECT_NEAR(zs, surface((static_cast<double>(k) + 0.5) * d0), 1e-6) << "s = " << s << " z " << run.p.z[q];
        } else {  // on the side between two columns: between their tops
            const double k = std::round(xs / d0);
            const double a = surface((k - 0.5) * d0), b = surface((k + 0.5) * d0);
            EXPECT_GE(zs, std::min(a, b) - 1e-6) << "s = " << s << " z " << run.p.z[q];
            EXPECT_LE(zs, std::max(a, b) + 1e-6) << "s = " << s << " z " << run.p.z[q];
        }
    }
    EXPECT_GT(fluid, 0u);
    EXPECT_GT(building, 0u) << "the line crosses building 3";
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_NEAR(top[i], surface((static_cast<double>(i) + 0.5) * d0) - 0.5 * d0, 1e-5) << "column " << i;
    // The ground of the line for the solver's hazard.grid.
    const std::filesystem::path g = std::filesystem::path(run.file).replace_extension("").string() + ".transect.cmd.h5";
    ASSERT_TRUE(std::filesystem::exists(g));
    const cmd::Dataset t = cmd::read_cmd_file(g);
    const auto& e = t.grids.at("elevation");
    EXPECT_EQ(e.spec.nx, n);
    EXPECT_EQ(e.spec.ny, 1u);
    EXPECT_NEAR(e.spec.y0, -0.5 * d0, 1e-12);
    for (std::size_t i = 0; i < n; ++i) {
        const double s = (static_cast<double>(i) + 0.5) * d0;
        EXPECT_NEAR(e.at(i, 0) + t.grids.at("building_height").at(i, 0), surface(s), 1e-5) << i;
    }
    // Errors: one line each.
    EXPECT_NE(pt::write_error(data, {{"d0", "0.5"}, {"transect", "2,2,30,30"}, {"extent", "0,0,10,10"}},
                              pt::scratch("t1.h5"))
                  .find("give either particles.transect or particles.extent"),
              std::string::npos);
    EXPECT_NE(pt::write_error(data, {{"d0", "0.5"}, {"transect", "2,2,30,30"}, {"walls", "y-"}, {"wall-top", "9"}},
                              pt::scratch("t2.h5"))
                  .find("a transect has the sides x- and x+ only"),
              std::string::npos);
    EXPECT_NE(pt::write_error(data, {{"d0", "0.5"}, {"transect", "2,2,50,30"}}, pt::scratch("t3.h5")).find("leaves grid"),
              std::string::npos);
    EXPECT_NE(pt::write_error(data, {{"d0", "0.5"}, {"transect", "2,2,2,2"}}, pt::scratch("t4.h5")).find("same point"),
              std::string::npos);
}

// Issue 15 item 4: d0, extent and wall-top are "not given" rather than 0: a
// given 0 is an error, not the default.
TEST(ParticlesWriter, D0ZeroIsAnErrorNotTheDefault) {
    cmd::GridLayer z("elevation", pt::spec(10, 10, 1.0), 0.0f), h("building_height", pt::spec(10, 10, 1.0), 0.0f);
    EXPECT_NE(pt::write_error(pt::city(z, h), {{"d0", "0"}}, pt::scratch("d0zero.h5")).find("particles.d0: must be positive"),
              std::string::npos);
    auto run = pt::run_writer(pt::city(z, h), {}, "d0default.h5");
    EXPECT_EQ(run.attr.d0, 1.0) << "not given: the grid's cell";
}
