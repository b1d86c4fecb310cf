// The particles writer's body-centred cubic lattice (issue 16 item 2, the 3D
// default; particle_city_model.hpp): cube side a = 2^(1/3) d0, cells of a/2,
// A columns at cells with i - i0 and j - j0 even, B columns where both are
// odd; boundary A at Z - a/4 - k a, B at Z - 3a/4 - k a, fluid B at
// Z + a/4 + k a, A at Z + 3a/4 + k a. Expected values are worked out from
// those rules in the tests, never taken from the writer's output.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "particle_test_support.hpp"

using pt::Options;

namespace {

constexpr double kTol = 1e-9;
const double kA = std::cbrt(2.0);  // cube side at d0 = 1
const double kCell = 0.5 * kA;     // cell of the model grid
// bcc nearest-neighbour distance, sqrt(3)/2 a.
const double kNearest = 0.5 * std::sqrt(3.0) * kA;

// Particles of `kind` by cell of a grid of `cell` from (x0, y0).
struct Cells {
    std::size_t nx, ny;
    std::vector<std::vector<double>> z;
    std::size_t misplaced = 0;
    const std::vector<double>& at(std::size_t i, std::size_t j) const { return z[j * nx + i]; }
};
Cells by_cell(const cmd::ParticleData& p, std::uint8_t kind, double x0, double y0, std::size_t nx, std::size_t ny) {
    Cells c{nx, ny, std::vector<std::vector<double>>(nx * ny)};
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (p.kind[q] != kind) continue;
        const double u = (p.x[q] - x0) / kCell - 0.5, v = (p.y[q] - y0) / kCell - 0.5;
        const long i = std::lround(u), j = std::lround(v);
        if (std::abs(u - i) > 1e-6 || std::abs(v - j) > 1e-6 || i < 0 || j < 0 || i >= long(nx) || j >= long(ny)) {
            ++c.misplaced;
            continue;
        }
        c.z[std::size_t(j) * nx + std::size_t(i)].push_back(p.z[q]);
    }
    for (auto& col : c.z) std::sort(col.begin(), col.end(), std::greater<double>());
    return c;
}

// Smallest distance between two particles of the file (all pairs), and the
// number of pairs closer than `d`.
std::pair<double, std::size_t> closest_pair(const cmd::ParticleData& p, double d) {
    double best = INFINITY;
    std::size_t closer = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t b = a + 1; b < p.size(); ++b) {
            const double dx = p.x[a] - p.x[b], dy = p.y[a] - p.y[b], dz = p.z[a] - p.z[b];
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            best = std::min(best, r);
            if (r < d) ++closer;
        }
    return {best, closer};
}

std::size_t cells_in(double length) { return static_cast<std::size_t>(std::floor(length / kCell + 1e-6)); }

}  // namespace

// Flat ground: n0 particles in each column, A at Z - a/4 - k a, B at
// Z - 3a/4 - k a, none between columns; the particles are a bcc lattice
// (no two closer than sqrt(3)/2 a); normals straight up to the surface;
// mass per particle unchanged (the file's d0 is the particle spacing d0).
TEST(ParticlesBcc, FlatGroundIsABccLattice) {
    const double z0 = 3.25;
    cmd::GridLayer z("elevation", pt::spec(10, 8, 1.0), float(z0)), h("building_height", z.spec, 0.0f);
    for (int n0 : {1, 2, 3}) {
        auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"n0", std::to_string(n0)}, {"lattice", "bcc"}},
                                  "bcc_flat.h5");
        const std::size_t nx = cells_in(10), ny = cells_in(8);  // 15 x 12 cells of a/2
        EXPECT_EQ(run.report["particles"]["grid"]["nx"].get<std::size_t>(), nx);
        EXPECT_EQ(run.report["particles"]["lattice"].get<std::string>(), "bcc");
        auto cols = by_cell(run.p, cmd::kBoundary, 0, 0, nx, ny);
        ASSERT_EQ(cols.misplaced, 0u);
        std::size_t columns = 0;
        for (std::size_t j = 0; j < ny; ++j)
            for (std::size_t i = 0; i < nx; ++i) {
                const auto& got = cols.at(i, j);
                if ((i + j) % 2) {
                    EXPECT_TRUE(got.empty()) << "a cell between columns, " << i << "," << j;
                    continue;
                }
                ++columns;
                ASSERT_EQ(got.size(), std::size_t(n0)) << i << "," << j;
                const double top = i % 2 ? 0.75 * kA : 0.25 * kA;
                for (int k = 0; k < n0; ++k) EXPECT_NEAR(got[k], z0 - top - k * kA, kTol);
            }
        EXPECT_EQ(run.p.size(), columns * std::size_t(n0));
        for (std::size_t q = 0; q < run.p.size(); ++q) {
            EXPECT_NEAR(run.p.normal_x[q], 0.0, 1e-7);
            EXPECT_NEAR(run.p.normal_y[q], 0.0, 1e-7);
            EXPECT_NEAR(run.p.normal_z[q], z0 - run.p.z[q], 1e-6);
        }
        const auto [closest, closer] = closest_pair(run.p, kNearest - 1e-6);
        EXPECT_NEAR(closest, kNearest, 1e-6) << "n0 " << n0;
        EXPECT_EQ(closer, 0u);
        EXPECT_DOUBLE_EQ(run.attr.d0, 1.0);
        EXPECT_DOUBLE_EQ(run.attr.smoothing_length, 1.2);
    }
}

// A walled basin (the at-rest case of issue 16 item 2, smaller): flat ground
// at 0, walls on every side up to the default top (surface + 2 d0 = 8 m,
// rounded up to a whole number of cube sides, 7 a), water up to 6 m. The
// water is laid from the ground up in half-layers of a/2 whose centre is
// below the surface (the nearest whole number of half-layers:
// floor(6 / (a/2) + 1/2) = 10), B columns taking the even ones, A the odd;
// walls, ground and water together are one bcc lattice.
TEST(ParticlesBcc, WalledBasinIsOneLattice) {
    cmd::GridLayer z("elevation", pt::spec(6, 6, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    const int n0 = 2;
    auto run = pt::run_writer(pt::city(z, h),
                              {{"d0", "1"}, {"n0", "2"}, {"lattice", "bcc"}, {"walls", "x- x+ y- y+"},
                               {"fluid-box", "0,0,6,6,6"}},
                              "bcc_basin.h5");
    const std::size_t n = cells_in(6);                     // 9 cells of a/2 across the extent
    const std::size_t t = 2 * n0, N = n + 2 * t;            // walls n0 a = 2 n0 cells thick
    const double x0 = -double(t) * kCell;
    const double wall_top = std::ceil(8.0 / kA - 1e-9) * kA;
    EXPECT_NEAR(run.report["particles"]["walls"]["top"].get<double>(), wall_top, 1e-9);
    auto b = by_cell(run.p, cmd::kBoundary, x0, x0, N, N);
    auto f = by_cell(run.p, cmd::kFluid, x0, x0, N, N);
    ASSERT_EQ(b.misplaced + f.misplaced, 0u);
    const std::size_t half_layers = std::size_t(std::floor(6.0 / kCell + 0.5));
    std::size_t fluid = 0, boundary = 0;
    for (std::size_t j = 0; j < N; ++j)
        for (std::size_t i = 0; i < N; ++i) {
            const bool column = (i + j) % 2 == 0, B = i % 2 == 1;
            const bool wall = i < t || j < t || i >= t + n || j >= t + n;
            const double Z = wall ? wall_top : 0.0;
            std::vector<double> wb, wf;
            if (column) {
                // Wall columns reach from their top to n0 a below the ground
                // (neighbourhood minimum 0): floor(Z / a + 1/2) + n0 particles.
                const std::size_t nb = std::size_t(std::floor(Z / kA + 0.5)) + n0;
                for (std::size_t k = 0; k < nb; ++k) wb.push_back(Z - (B ? 0.75 : 0.25) * kA - double(k) * kA);
                if (!wall)
                    for (std::size_t m = B ? 0 : 1; m < half_layers; m += 2) wf.push_back((m + 0.5) * kCell);
            }
            std::reverse(wf.begin(), wf.end());
            ASSERT_EQ(b.at(i, j).size(), wb.size()) << i << "," << j;
            for (std::size_t k = 0; k < wb.size(); ++k) EXPECT_NEAR(b.at(i, j)[k], wb[k], kTol);
            ASSERT_EQ(f.at(i, j).size(), wf.size()) << i << "," << j;
            for (std::size_t k = 0; k < wf.size(); ++k) EXPECT_NEAR(f.at(i, j)[k], wf[k], kTol);
            fluid += wf.size(), boundary += wb.size();
        }
    EXPECT_EQ(pt::count_kind(run.p, cmd::kFluid), fluid);
    EXPECT_EQ(pt::count_kind(run.p, cmd::kBoundary), boundary);
    const auto [closest, closer] = closest_pair(run.p, kNearest - 1e-6);
    EXPECT_NEAR(closest, kNearest, 1e-6);
    EXPECT_EQ(closer, 0u) << "walls, ground and water on one bcc lattice";
    // The volume made is N d0^3; asked: 6 m over the extent's cells.
    const auto& r = run.report["particles"]["fluid_regions"][0];
    EXPECT_NEAR(r["volume_asked"].get<double>(), 6.0 * double(n * n) * kCell * kCell, 1e-6);
    EXPECT_NEAR(r["volume_made"].get<double>(), double(fluid), 1e-9);
    EXPECT_EQ(r["layers"]["max"].get<std::size_t>(), half_layers);
    // Wall normals: a wall column next to the x- face at x = 0, at mid-depth,
    // points +x to the face.
    std::size_t seen = 0;
    for (std::size_t q = 0; q < run.p.size(); ++q)
        if (run.p.kind[q] == cmd::kBoundary && std::abs(run.p.x[q] + 0.25 * kA) < 1e-9 && run.p.z[q] > 1 &&
            run.p.z[q] < 5 && run.p.y[q] > 1 && run.p.y[q] < 5) {
            EXPECT_NEAR(run.p.normal_x[q], 0.25 * kA, 1e-7);
            EXPECT_NEAR(run.p.normal_y[q], 0.0, 1e-7);
            EXPECT_NEAR(run.p.normal_z[q], 0.0, 1e-7);
            ++seen;
        }
    EXPECT_GT(seen, 0u);
}

// Random terrain with buildings under deep water, grids on the cells of a/2
// (copied as they are): (a) no fluid particle within d0/2 of a boundary
// particle; (b) no leak path: every column within 2 n0 cells (n0 a) of a
// fluid column has a contiguous stack, a apart, reaching at least 3a/4 below
// that column's surface Z (the rule gives floor((Z' - m) / a + 1/2) + n0
// particles from Z' - a/4 or Z' - 3a/4, so the bottom is at most
// m + (5/4 - n0) a <= Z - 3a/4 for n0 = 2, m <= Z the neighbourhood minimum);
// (c) the fluid column's water starts a/4 or 3a/4 above Z, and none is
// inside a building.
TEST(ParticlesBcc, NoFluidNearBoundaryAndNoLeakPath) {
    std::mt19937 rng(78);
    std::uniform_real_distribution<float> ground(0.0f, 4.0f), height(0.0f, 12.0f), coin(0.0f, 1.0f);
    const int n0 = 2;
    const std::size_t nx = 22, ny = 18;
    cmd::GridLayer z("elevation", pt::spec(nx, ny, kCell)), h("building_height", z.spec, 0.0f);
    for (auto& v : z.values) v = ground(rng);
    for (auto& v : h.values) v = coin(rng) < 0.2f ? height(rng) : 0.0f;
    auto run = pt::run_writer(pt::city(z, h),
                              {{"d0", "1"}, {"n0", "2"}, {"lattice", "bcc"}, {"fluid-box", "0,0,20,20,9.3"}},
                              "bcc_leak.h5");
    EXPECT_FALSE(run.report["particles"]["grid"]["resampled"].get<bool>());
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
    EXPECT_GE(closest, 0.5);
    auto bc = by_cell(run.p, cmd::kBoundary, 0, 0, nx, ny);
    auto fc = by_cell(run.p, cmd::kFluid, 0, 0, nx, ny);
    ASSERT_EQ(bc.misplaced + fc.misplaced, 0u);
    const long r = 2 * n0;
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const auto& water = fc.at(i, j);
            if (water.empty()) continue;
            const double Z = double(z.at(i, j)) + double(h.at(i, j));
            EXPECT_NEAR(water.back() - Z, (i % 2 ? 0.25 : 0.75) * kA, 1e-5) << "from the surface up";
            for (long dj = -r; dj <= r; ++dj)
                for (long di = -r; di <= r; ++di) {
                    const long ii = long(i) + di, jj = long(j) + dj;
                    if (ii < 0 || jj < 0 || ii >= long(nx) || jj >= long(ny) || (ii + jj) % 2) continue;
                    const auto& s = bc.at(std::size_t(ii), std::size_t(jj));
                    ASSERT_FALSE(s.empty());
                    for (std::size_t a = 1; a < s.size(); ++a) ASSERT_NEAR(s[a - 1] - s[a], kA, 1e-6);
                    EXPECT_LE(s.back(), Z - 0.75 * kA + 1e-5) << "leak next to (" << i << "," << j << ")";
                }
        }
}

// A building cut by the model's extent is closed on the cut side (issue 15
// item 3) on the bcc lattice too: beyond the edge the ground continues, so
// the columns within n0 a (2 n0 cells) of the cut reach from the roof down
// to below the ground, floor(H / a + 1/2) + n0 particles; the interior has
// the roof's n0. Grids on the cells of a/2; building cells [0, 10) x [0, 12)
// of a 24 x 12 grid, 6 m high: cut on x-, y- and y+.
TEST(ParticlesBcc, BuildingsCutByTheExtentAreClosed) {
    const int n0 = 2;
    const double H = 6;
    cmd::GridLayer z("elevation", pt::spec(24, 12, kCell), 0.0f), h("building_height", z.spec, 0.0f);
    for (std::size_t j = 0; j < 12; ++j)
        for (std::size_t i = 0; i < 10; ++i) h.at(i, j) = float(H);
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"n0", "2"}, {"lattice", "bcc"}}, "bcc_cut.h5");
    auto bc = by_cell(run.p, cmd::kBoundary, 0, 0, 24, 12);
    ASSERT_EQ(bc.misplaced, 0u);
    const std::size_t wall = std::size_t(std::floor(H / kA + 0.5)) + n0;
    for (std::size_t j = 0; j < 12; ++j)
        for (std::size_t i = 0; i < 24; ++i) {
            if ((i + j) % 2) continue;
            const auto& s = bc.at(i, j);
            const bool in = i < 10;
            // Cells from the nearest ground (beyond the edges, or the open side x >= 10).
            const std::size_t from_ground = std::min({i + 1, 10 - std::min<std::size_t>(i, 10), j + 1, 12 - j});
            const bool near = in && from_ground <= std::size_t(2 * n0);
            const std::size_t want = !in ? std::size_t(n0) : near ? wall : std::size_t(n0);
            ASSERT_EQ(s.size(), want) << i << "," << j;
            if (near) EXPECT_LT(s.back(), 0.0) << "the wall goes into the ground, " << i << "," << j;
        }
}

// Water volume on a slope: the depths rounded to the nearest half-layer of
// a/2 cell by cell, so the shortfall of the simple cubic writer (whole d0
// layers rounded down from the surface, 7.7 % on the city's slope) is gone
// to within the rounding's spread. The expected particle count comes from
// the rule worked out here; the bar, 1 % of the asked volume, is a fifth of
// the largest possible bias of one half-layer rounding (a/4 over a mean depth
// of 2.5 m is 12.6 %) — the rounding is unbiased where the depths spread
// evenly over many half-layers, as on a slope.
TEST(ParticlesBcc, SlopeVolumeMadeAgainstAsked) {
    const std::size_t nx = 60, ny = 10;
    cmd::GridLayer z("elevation", pt::spec(nx, ny, kCell)), h("building_height", z.spec, 0.0f);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) z.at(i, j) = float(0.13 * kCell * (double(i) + 0.5));
    const double S = 5.0;
    auto run = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"lattice", "bcc"}, {"fluid-box", "0,0,100,100,5"}},
                              "bcc_slope.h5");
    std::size_t want = 0;
    double asked = 0;
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const double d = S - double(z.at(i, j));
            if (!(d > 0)) continue;
            asked += d * kCell * kCell;
            const long nh = std::max(0L, long(std::floor(d / kCell - 0.5 + 1e-9)) + 1);
            if ((i + j) % 2 == 0) want += std::size_t(i % 2 ? (nh + 1) / 2 : nh / 2);
        }
    ASSERT_EQ(pt::count_kind(run.p, cmd::kFluid), want);
    const auto& r = run.report["particles"]["fluid_regions"][0];
    EXPECT_NEAR(r["volume_asked"].get<double>(), asked, 1e-6);
    const double pct = 100 * (double(want) - asked) / asked;
    std::printf("bcc slope: volume asked %.2f m3, made %zu m3 (%+.2f %%)\n", asked, want, pct);
    EXPECT_LT(std::abs(pct), 1.0);
    // The simple cubic lattice on the same ground (resampled to d0), for the record.
    auto sc = pt::run_writer(pt::city(z, h), {{"d0", "1"}, {"lattice", "sc"}, {"fluid-box", "0,0,100,100,5"}},
                             "sc_slope.h5");
    std::printf("sc slope: volume difference %+.2f %%\n",
                sc.report["particles"]["fluid_regions"][0]["volume_difference_percent"].get<double>());
}

// The lattice option: bcc is the 3D default; sc and bcc accepted; anything
// else, or bcc for a 2D transect, an error naming the option.
TEST(ParticlesBcc, LatticeOption) {
    cmd::GridLayer z("elevation", pt::spec(8, 8, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto writer = reg.writer("particles");
    cmd::OptionSet set("particles");
    writer->declare_options(set);
    set.set("d0", "1");
    cmd::Report report;
    report.quiet = true;
    cmd::Context ctx{report};
    const auto file = pt::scratch("bcc_default.h5");
    writer->write(pt::city(z, h), file, ctx);
    EXPECT_EQ(report.json["particles"]["lattice"].get<std::string>(), "bcc");
    const std::string bad = pt::write_error(pt::city(z, h), {{"d0", "1"}, {"lattice", "fcc"}}, pt::scratch("x.h5"));
    EXPECT_NE(bad.find("particles.lattice"), std::string::npos) << bad;
    const std::string tr = pt::write_error(pt::city(z, h), {{"d0", "1"}, {"lattice", "bcc"}, {"transect", "0,4,8,4"}},
                                           pt::scratch("y.h5"));
    EXPECT_NE(tr.find("particles.lattice"), std::string::npos) << tr;
}
