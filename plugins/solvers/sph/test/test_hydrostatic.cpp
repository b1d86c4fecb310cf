// A tank of water at rest stays at rest, with hydrostatic pressure
// p = rho0 g depth (SPEC 12: within 2 % below the top layers).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "sph_test_util.hpp"

namespace {

struct TankResult {
    double max_speed_ratio;   // max |v| over the run / sqrt(g H)
    double late_speed_ratio;  // the same over the second half
    double late_rms_ratio;    // largest rms |v| over the fluid in the second half / sqrt(g H)
    double worst_pressure;    // max over layers below the top 3 d0 (and above the bottom d0)
                              // of |<p> - rho0 g depth| / (rho0 g depth)
};

// A tank `n` cells wide and deep (cells of d0, or with bcc of a = 2^(1/3) d0),
// full of water at rest; in 3D a periodic slab `ny` cells thick.
TankResult run_tank(int dims, double d0, int n, double t_end,
                    const std::vector<std::pair<std::string, std::string>>& extra = {}, bool bcc = false) {
    const double g = 9.81, rho0 = 1000;
    cmd::sph::TankSpec s;
    s.d0 = d0;
    s.nx = s.fx = n;
    s.fz = n;
    s.nz_wall = n + 2;
    s.ny = s.fy = dims == 2 ? 0 : (std::getenv("SPH_TANK_NY") ? std::atoi(std::getenv("SPH_TANK_NY")) : 3);
    s.walls_y = false;
    s.bcc = bcc && dims == 3;
    const double cell = s.bcc ? cmd::sph::bcc_cube_side(d0) : d0;  // lattice period
    const double layer_dz = s.bcc ? 0.5 * cell : d0;                // spacing of the particle layers
    const double H = n * cell;                                      // water depth (top layer + half a spacing)
    std::vector<std::pair<std::string, std::string>> kv = {
        {"fluid.rho0", "1000"}, {"fluid.nu", "1e-6"}, {"fluid.max-speed", std::to_string(std::sqrt(2 * g * H))},
        {"time.end", std::to_string(t_end)}, {"forces.gravity", "0 0 -9.81"},
        {"sph.dimensions", std::to_string(dims)}};
    if (dims == 3) kv.push_back({"domain.periodic", "y"});
    if (s.bcc) {
        // The default period (the particles' extent + d0) is the simple cubic
        // lattice's; the bcc slab's is ny a. x and z: 1 m beyond the walls.
        const double lo = -s.layers * cell - 1, hi = (s.nx + s.layers) * cell + 1;
        kv.push_back({"domain.min", std::to_string(lo) + " 0 " + std::to_string(lo)});
        kv.push_back({"domain.max", std::to_string(hi) + " " + std::to_string(s.ny * cell) + " " +
                                        std::to_string((s.nz_wall + 1) * cell + 1)});
    }
    kv.insert(kv.end(), extra.begin(), extra.end());
    auto cfg = sphtest::make_config(kv);
    cmd::sph::StartState st;
    st.particles = cmd::sph::tank_model(s);
    st.d0 = d0;
    cmd::sph::Simulation sim(cfg, std::move(st));
    std::map<long, std::pair<double, double>> layer;  // by layer: sum of p, sum of rho0 g depth
    double vmax = 0, vlate = 0, rmslate = 0;
    while (sim.time() < t_end - 0.5 * sim.dt()) {
        sim.step();
        vmax = std::max(vmax, sim.max_speed());
        if (sim.time() < 0.5 * t_end) continue;
        vlate = std::max(vlate, sim.max_speed());
        const auto& P = sim.state();
        double m = 0, rms = 0;
        std::size_t w = 0, nf = 0;
        for (std::size_t i = 0; i < P.n_local; ++i) {
            if (P.kind[i] != cmd::kFluid) continue;
            const double v2 = P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i];
            rms += v2, ++nf;
            if (v2 > m) m = v2, w = i;
            auto& a = layer[std::lround(P.z[i] / layer_dz - 0.5)];
            a.first += P.p[i];
            a.second += rho0 * g * (H - P.z[i]);
        }
        rms = std::sqrt(rms / nf);
        rmslate = std::max(rmslate, rms);
        if (std::getenv("SPH_TANK_WHERE") && sim.step_count() % 200 == 0)
            std::printf("t %.3f max %.4f at (%.3f %.3f %.3f) rms %.5f\n", sim.time(), std::sqrt(m), P.x[w], P.y[w],
                        P.z[w], rms);
    }
    const double vref = std::sqrt(g * H);
    TankResult r{vmax / vref, vlate / vref, rmslate / vref, 0};
    for (const auto& [k, a] : layer) {
        // The top layers (within 3 d0 of the surface) feel the free surface;
        // the bottom one the dynamic boundary particles (printed, not tested).
        const double z = (k + 0.5) * layer_dz, depth = H - z;
        if (depth < 3 * d0) continue;
        const double e = a.first / a.second - 1;
        std::printf("layer %2ld depth %.3f m: <p> / (rho0 g depth) - 1 = %+.2f %%%s\n", k, depth, 100 * e,
                    z < d0 ? " (bottom, not tested)" : "");
        if (z >= d0) r.worst_pressure = std::max(r.worst_pressure, std::abs(e));
    }
    std::printf("max |v| / sqrt(g H) = %.4f over the run, %.4f over its second half; rms |v| / sqrt(g H) <= %.4f "
                "over the second half; worst layer pressure error %.2f %%\n",
                r.max_speed_ratio, r.late_speed_ratio, r.late_rms_ratio, 100 * r.worst_pressure);
    return r;
}

}  // namespace

#ifndef SPH_LONG
// The paper's scheme as written (density diffusion, on by default since
// issue 16, off), 2D, 20 layers.
TEST(SphHydrostatic, TankAtRest2D) {
    auto r = run_tank(2, 0.05, 20, 1.0, {{"sph.density-diffusion", "0"}});
    EXPECT_LT(r.worst_pressure, 0.02);
    EXPECT_LT(r.max_speed_ratio, 0.02);
}

#else
// 3D, a periodic slab three cells thick, 1 m of water, d0 = 0.05 m.
//
// On the simple cubic lattice this does not stay at rest, whatever the
// boundary or density-diffusion treatment: at h = 1.2 d0 the simple cubic
// lattice is an unstable equilibrium of the symmetric pressure term under
// positive pressure (test_kernel.cpp, SphLatticeStability), the mode growing
// as exp(t sqrt(0.195 p / rho0) / d0) (x-z zigzag modes in the slab): with the
// paper's scheme the rms speed grows from 0.001 to 0.1 m/s by t = 0.6 s
// (measured 2026-12-15); with delta-SPH 0.1 and artificial viscosity 0.1 the
// bulk is damped but modes beside the walls still grow to 0.033 m/s. The
// body-centred cubic lattice of the same particle volume is a stable
// equilibrium at h = 1.2 d0, so the 3D tank is built on it.
//
// Bar: rms speed over the fluid below 1 % of sqrt(g H) and max |v| below 2 %
// of it over the second half of the run; layer pressure within 2 % of
// rho0 g depth below the top 3 d0 and above the bottom d0.
TEST(SphHydrostaticLong, TankAtRest3DSlabWithDensityDiffusion) {
    std::vector<std::pair<std::string, std::string>> extra = {{"sph.density-diffusion", "0.1"},
                                                              {"sph.density-diffusion-hydrostatic", "true"},
                                                              {"sph.artificial-viscosity", "0.1"}};
    // SPH_TANK_KEY / SPH_TANK_VALUE add a key (for exploring).
    if (std::getenv("SPH_TANK_KEY") && std::getenv("SPH_TANK_VALUE"))
        extra.push_back({std::getenv("SPH_TANK_KEY"), std::getenv("SPH_TANK_VALUE")});
    auto r = run_tank(3, 0.05, 16, 1.0, extra, true);
    EXPECT_LT(r.worst_pressure, 0.02);
    EXPECT_LT(r.late_rms_ratio, 0.01);
    EXPECT_LT(r.late_speed_ratio, 0.02);
}

// The paper's scheme as written (density diffusion off) on the bcc lattice, to t = 2 s.
TEST(SphHydrostaticLong, TankAtRest3DSlabPaperScheme) {
    auto r = run_tank(3, 0.05, 16, 2.0, {{"sph.density-diffusion", "0"}}, true);
    EXPECT_LT(r.worst_pressure, 0.02);
    EXPECT_LT(r.late_rms_ratio, 0.01);
    EXPECT_LT(r.late_speed_ratio, 0.02);
}

// The simple cubic lattice (the model of the issue): fails, kept to show it
// (--gtest_also_run_disabled_tests; SPH_TANK_WHERE=1 prints where the fastest
// particle is).
TEST(SphHydrostaticLong, DISABLED_TankAtRest3DSlabSimpleCubic) {
    std::vector<std::pair<std::string, std::string>> extra = {{"sph.density-diffusion", "0.1"},
                                                              {"sph.density-diffusion-hydrostatic", "true"},
                                                              {"sph.artificial-viscosity", "0.1"}};
    auto r = run_tank(3, 0.05, 20, 1.0, extra, false);
    EXPECT_LT(r.worst_pressure, 0.02);
    EXPECT_LT(r.late_rms_ratio, 0.01);
    EXPECT_LT(r.late_speed_ratio, 0.02);
}
#endif
