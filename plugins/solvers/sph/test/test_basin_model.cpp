// Water at rest stays at rest in the city model (issue 16 item 2), on the
// particles writer's real output: the writer (loaded through the registry as
// cmdconvert loads it) makes a walled basin, 10 x 10 m of flat ground at
// d0 = 1 m with walls on every side and water up to 6 m, on its default
// lattice (bcc); the solver reads the file as cmdsolve does (load_start) and
// runs it with the default settings (boundary dynamic, density diffusion 0.1
// in its hydrostatic form), only fluid.max-speed given (c0 = 10 sqrt(2 g H)).
// Bars (issue 16): rms speed of the water under 0.005 m/s at 6 s and under
// 0.01 m/s at 20 s, pressure within 1 % of hydrostatic (rho0 g times the
// depth below the water surface, the top particle + a/4) for every particle
// more than 2.5 d0 below it (the top layers are the free surface's).
// The default label runs to 6 s, the long one (SPH_LONG) on to 20 s.
// Measured (AMD EPYC, Release): see MEASURED below.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cmdhub/dataset.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"
#include "run/checkpoint.hpp"
#include "sph_test_util.hpp"

namespace {

struct Rest {
    double t, rms, pressure_error;
};

}  // namespace

TEST(SphBasinModel, WaterAtRestStaysAtRestOnTheWritersModel) {
    const double d0 = 1.0, g = 9.81;
    cmd::GridSpec s;
    s.nx = s.ny = 10;
    s.dx = s.dy = d0;
    cmd::Dataset data;
    data.grids["elevation"] = cmd::GridLayer("elevation", s, 0.0f);
    data.grids["building_height"] = cmd::GridLayer("building_height", s, 0.0f);
    const auto dir = sphtest::scratch("sph_basin_model", "basin");
    const auto model = dir / "basin.h5";
    {
        cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
        auto writer = reg.writer("particles");
        cmd::OptionSet set("particles");
        writer->declare_options(set);
        set.set("d0", "1");
        set.set("walls", "x- x+ y- y+");
        set.set("fluid-box", "0,0,10,10,6");
        cmd::Report report;
        report.quiet = true;
        cmd::Context ctx{report};
        writer->write(data, model, ctx);
        ASSERT_EQ(report.json["particles"]["lattice"].get<std::string>(), "bcc") << "the writer's default";
    }
    const double H0 = 6.0;
    auto cfg = sphtest::make_config({{"fluid.max-speed", std::to_string(std::sqrt(2 * g * H0))},
#ifdef SPH_LONG
                                     {"time.end", "20"}
#else
                                     {"time.end", "6"}
#endif
    });
    ASSERT_EQ(cfg.boundary, "dynamic");
    ASSERT_DOUBLE_EQ(cfg.density_diffusion, 0.1);
    ASSERT_TRUE(cfg.density_diffusion_hydrostatic);
    auto start = cmd::sph::load_start(cfg, model);
    ASSERT_EQ(start.state.lattice, "bcc");
    // The water surface: the top particle + a/4 (half the bcc layer spacing).
    double top = -INFINITY;
    std::size_t nf = 0;
    for (std::size_t i = 0; i < start.state.particles.size(); ++i)
        if (start.state.particles.kind[i] == cmd::kFluid) top = std::max(top, start.state.particles.z[i]), ++nf;
    const double H = top + 0.25 * std::cbrt(2.0) * d0;
    cmd::sph::Simulation sim(cfg, std::move(start.state));
    std::vector<Rest> seen;
    double next = 1;
    while (sim.time() < cfg.end - 0.5 * sim.dt()) {
        sim.step();
        if (sim.time() < next - 0.5 * sim.dt()) continue;
        next += 1;
        const auto& P = sim.state();
        double v2 = 0, perr = 0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < P.n_local; ++i) {
            if (P.kind[i] != cmd::kFluid) continue;
            v2 += P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i];
            ++n;
            const double depth = H - P.z[i];
            if (depth > 2.5 * d0) perr = std::max(perr, std::abs(P.p[i] / (1000 * g * depth) - 1));
        }
        seen.push_back({sim.time(), std::sqrt(v2 / double(n)), perr});
        std::printf("t %5.2f s: rms speed %.5f m/s, worst pressure error below 2.5 d0 %.3f %%\n", sim.time(),
                    seen.back().rms, 100 * perr);
    }
    std::printf("basin: %zu fluid particles, surface %.3f m\n", nf, H);
    for (const auto& r : seen) {
        EXPECT_LT(r.pressure_error, 0.01) << "t " << r.t;
        if (std::abs(r.t - 6) < 1e-6) EXPECT_LT(r.rms, 0.005) << "at 6 s";
        if (std::abs(r.t - 20) < 1e-6) EXPECT_LT(r.rms, 0.01) << "at 20 s";
    }
    ASSERT_FALSE(seen.empty());
    EXPECT_NEAR(seen.back().t, cfg.end, 1e-6);
}
