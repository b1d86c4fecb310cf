// The model builder's parts, called directly: the neighbourhood minimum,
// resampling, and the fluid-region parser.
#include <cmath>
#include <random>

#include "cmdhub/error.hpp"
#include "particle_city_model.hpp"
#include "particle_test_support.hpp"

using namespace cmd::particles;

TEST(BoundaryParticleSampler, NeighbourhoodMinMatchesDirectScan) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-10, 10);
    for (int trial = 0; trial < 30; ++trial) {
        const std::size_t nx = 1 + rng() % 17, ny = 1 + rng() % 13;
        const int r = trial % 5;
        std::vector<double> Z(nx * ny);
        for (auto& v : Z) v = u(rng);
        const auto m = BoundaryParticleSampler::neighbourhood_min(Z, nx, ny, r);
        for (long j = 0; j < static_cast<long>(ny); ++j)
            for (long i = 0; i < static_cast<long>(nx); ++i) {
                double want = INFINITY;
                for (long jj = j - r; jj <= j + r; ++jj)
                    for (long ii = i - r; ii <= i + r; ++ii)
                        if (ii >= 0 && jj >= 0 && ii < static_cast<long>(nx) && jj < static_cast<long>(ny))
                            want = std::min(want, Z[static_cast<std::size_t>(jj) * nx + static_cast<std::size_t>(ii)]);
                EXPECT_EQ(m[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)], want);
            }
    }
}

TEST(BoundaryParticleSampler, RejectsBadParameters) {
    EXPECT_THROW(BoundaryParticleSampler(0.0, 2), cmd::OptionError);
    EXPECT_THROW(BoundaryParticleSampler(NAN, 2), cmd::OptionError);
    EXPECT_THROW(BoundaryParticleSampler(1.0, 0), cmd::OptionError);
    EXPECT_THROW(FluidParticleSampler(1.0, -0.1), cmd::OptionError);
    EXPECT_NO_THROW(FluidParticleSampler(1.0, 0.0));  // clearance from the surface (schema 2): 0 allowed
}

TEST(ParticlesResample, BilinearReproducesALinearField) {
    // z = 3 + 0.25 x - 0.5 y on 2 m cells; bilinear interpolation is exact for
    // a linear field between cell centres (x in [1, 19], y in [1, 13]).
    cmd::GridLayer z("elevation", pt::spec(10, 7, 2.0));
    auto f = [](double x, double y) { return 3 + 0.25 * x - 0.5 * y; };
    for (std::size_t j = 0; j < 7; ++j)
        for (std::size_t i = 0; i < 10; ++i) z.at(i, j) = static_cast<float>(f(z.spec.xc(i), z.spec.yc(j)));
    const auto t = pt::spec(40, 28, 0.5);
    const auto v = resample(z, t, Resampling::Bilinear);
    std::size_t checked = 0;
    for (std::size_t j = 0; j < t.ny; ++j)
        for (std::size_t i = 0; i < t.nx; ++i) {
            const double x = t.xc(i), y = t.yc(j);
            if (x < 1 || x > 19 || y < 1 || y > 13) continue;
            EXPECT_NEAR(v[j * t.nx + i], f(x, y), 1e-5) << x << "," << y;
            ++checked;
        }
    EXPECT_EQ(checked, 36u * 24u);  // centres 1.25 .. 18.75 by 12.75
}

TEST(ParticlesResample, NearestTakesTheContainingCell) {
    cmd::GridLayer h("building_height", pt::spec(5, 4, 3.0, 10, 20));
    for (std::size_t k = 0; k < h.values.size(); ++k) h.values[k] = static_cast<float>(k);
    const auto t = pt::spec(15, 12, 1.0, 10, 20);
    const auto v = resample(h, t, Resampling::Nearest);
    for (std::size_t j = 0; j < t.ny; ++j)
        for (std::size_t i = 0; i < t.nx; ++i)  // 1 m column i lies in 3 m cell i / 3
            EXPECT_EQ(v[j * t.nx + i], static_cast<double>((j / 3) * 5 + i / 3));
}

TEST(ParticlesResample, AlignedGridsAreCopiedExactly) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0, 50);
    cmd::GridLayer z("elevation", pt::spec(9, 6, 0.7, 3.1, -2.2));
    for (auto& v : z.values) v = u(rng);
    // Target offset by whole cells: every value is one input cell, unchanged.
    const auto t = pt::spec(5, 3, 0.7, 3.1 + 2 * 0.7, -2.2 + 0.7);
    const auto v = resample(z, t, Resampling::Bilinear);
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(v[j * 5 + i], static_cast<double>(z.at(i + 2, j + 1)));
}

TEST(ParticlesResample, NodataNextToAnExactCopyDoesNotSpread) {
    cmd::GridLayer z("elevation", pt::spec(4, 4, 1.0), 1.0f);
    z.at(2, 2) = z.nodata;
    // Target cells are input cells (1..2, 1..2): only the nodata cell itself is NaN.
    const auto v = resample(z, pt::spec(2, 2, 1.0, 1, 1), Resampling::Bilinear);
    EXPECT_EQ(v[0], 1.0);
    EXPECT_EQ(v[1], 1.0);
    EXPECT_EQ(v[2], 1.0);
    EXPECT_TRUE(std::isnan(v[3]));
    // Interpolating between it and its neighbours gives NaN, which make_model_grid rejects.
    const auto half = pt::spec(8, 8, 0.5);
    EXPECT_TRUE(std::isnan(resample(z, half, Resampling::Bilinear)[4 * 8 + 4]));
    EXPECT_EQ(resample(z, half, Resampling::Bilinear)[1 * 8 + 1], 1.0);
}

TEST(ParticlesModelGrid, OnLatticeInputIsNotResampled) {
    cmd::GridLayer z("elevation", pt::spec(6, 5, 1.0), 2.0f), h("building_height", z.spec, 0.0f);
    auto g = make_model_grid(pt::city(z, h), 1.0, std::nullopt);
    EXPECT_FALSE(g.resampled);
    EXPECT_EQ(g.spec, z.spec);
    auto g2 = make_model_grid(pt::city(z, h), 0.5, std::nullopt);
    EXPECT_TRUE(g2.resampled);
    EXPECT_EQ(g2.spec.nx, 12u);
    EXPECT_EQ(g2.spec.ny, 10u);
}

TEST(ParticlesFluidRegion, ParsesBoxAndRejectsNonsense) {
    auto r = FluidRegion::parse("1, 2, 30, 40, 5.5", FluidRegion::Form::Surface, "particles.fluid-box");
    EXPECT_EQ(r.box.xmin, 1);
    EXPECT_EQ(r.box.ymax, 40);
    EXPECT_EQ(r.value, 5.5);
    EXPECT_THROW(FluidRegion::parse("1,2,3,4", FluidRegion::Form::Surface, "o"), cmd::OptionError);
    EXPECT_THROW(FluidRegion::parse("1,2,3,4,5,6", FluidRegion::Form::Surface, "o"), cmd::OptionError);
    EXPECT_THROW(FluidRegion::parse("3,2,1,4,5", FluidRegion::Form::Surface, "o"), cmd::OptionError);
    EXPECT_THROW(FluidRegion::parse("1,2,3,4,nan", FluidRegion::Form::Surface, "o"), cmd::OptionError);
    EXPECT_THROW(FluidRegion::parse("1,2,3,4,0", FluidRegion::Form::Depth, "o"), cmd::OptionError);
}

// Progress (issue 15 item 8): the samplers tell the writer how many particles
// they have made, now and then (about every 2^16) and at the end, in order;
// the writer passes it to the core's cmd::Progress.
TEST(ParticlesProgress, SamplersReportParticlesMade) {
    cmd::GridLayer z("elevation", pt::spec(300, 200, 1.0), 0.0f), h("building_height", z.spec, 0.0f);
    for (std::size_t i = 100; i < 120; ++i) h.at(i, 50) = 30.0f;
    auto g = make_model_grid(pt::city(z, h), 1.0, std::nullopt);
    BoundaryParticleSampler b(1.0, 2);
    const auto counts = b.column_counts(g);
    cmd::ParticleData p;
    std::uint64_t id = 0;
    std::vector<std::size_t> seen;
    const std::size_t nb = b.sample(g, counts, p, id, [&](std::size_t d) { seen.push_back(d); });
    ASSERT_GT(nb, 120000u);
    ASSERT_GE(seen.size(), 2u);
    EXPECT_EQ(seen.back(), nb);
    for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_LE(seen[k - 1], seen[k]);
    EXPECT_GE(seen.size(), nb / 70000) << "about every 2^16 particles";
    FluidParticleSampler f(1.0, 0.5);
    const std::vector<FluidRegion> regions = {
        FluidRegion::parse("0,0,300,200,3", FluidRegion::Form::Surface, "particles.fluid-box")};
    const auto cols = f.columns(g, regions);
    seen.clear();
    const std::size_t nf = f.sample(g, regions, cols, p, id, [&](std::size_t d) { seen.push_back(d); });
    ASSERT_GT(nf, 150000u);
    ASSERT_GE(seen.size(), 2u);
    EXPECT_EQ(seen.back(), nf);
    for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_LE(seen[k - 1], seen[k]);
}
