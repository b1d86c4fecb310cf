// The time step's limits (SPEC 10, issue 15 item 2) and splash removal
// (issue 16 item 5): what the run says and does when a step or a particle
// leaves what the scheme can carry.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sph_test_util.hpp"

namespace {

using KV = std::vector<std::pair<std::string, std::string>>;

bool any_contains(const std::vector<std::string>& lines, const std::string& what) {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
}

// A small 2D tank at rest (d0 = 0.1 m: h = 0.12 m), with its solver fields
// (rho0, at rest) so that tests can set a particle's state.
cmd::sph::StartState small_tank() {
    cmd::sph::TankSpec s;
    s.d0 = 0.1;
    s.nx = s.fx = 8;
    s.fz = 4;
    s.nz_wall = 6;
    cmd::sph::StartState st;
    st.particles = cmd::sph::tank_model(s);
    st.d0 = s.d0;
    auto& m = st.particles;
    m.vx.assign(m.size(), 0), m.vy.assign(m.size(), 0), m.vz.assign(m.size(), 0);
    m.density.assign(m.size(), 1000), m.pressure.assign(m.size(), 0);
    return st;
}

void add_fluid(cmd::ParticleData& m, double x, double z, double vz, double rho) {
    m.push(x, 0, z, cmd::kFluid, m.size() + 100000, 0);
    m.vx.push_back(0), m.vy.push_back(0), m.vz.push_back(vz);
    m.density.push_back(rho), m.pressure.push_back(0);
    if (m.has_normals() && m.normal_x.size() < m.size()) m.normal_x.push_back(0), m.normal_y.push_back(0), m.normal_z.push_back(0);
}

}  // namespace

// Each of SPEC 10's limits, exceeded by a fixed step, is named at the start
// with its value: d0 = 0.1, c0 = 10 m/s (acoustic 0.25 d0 / c0 = 2.5 ms),
// nu = 1 (viscous 0.125 h^2 / nu = 1.8 ms), body force 1e4 m/s^2 (force
// 0.25 sqrt(h / |a|) = 0.87 ms); a step under all three says nothing.
TEST(SphTimeStep, AFixedStepOverALimitIsNamedAtTheStart) {
    auto warnings = [](const KV& extra) {
        KV kv = {{"sph.dimensions", "2"}, {"fluid.c0", "10"}, {"fluid.hydrostatic-start", "false"}};
        kv.insert(kv.end(), extra.begin(), extra.end());
        cmd::sph::Simulation sim(sphtest::make_config(kv), small_tank());
        return sim.warnings();
    };
    EXPECT_TRUE(warnings({{"time.dt", "0.0002"}}).empty());
    EXPECT_TRUE(any_contains(warnings({{"time.dt", "0.003"}}), "acoustic limit 0.25 d0 / c0 = 0.0025 s"));
    EXPECT_TRUE(any_contains(warnings({{"time.dt", "0.002"}, {"fluid.nu", "1"}}), "viscous limit 0.125 h^2 / nu = 0.0018 s"));
    EXPECT_TRUE(any_contains(warnings({{"time.dt", "0.001"}, {"forces.body-force", "0 0 10000"}}),
                             "force limit 0.25 sqrt(h / |g + body force|)"));
    EXPECT_TRUE(any_contains(warnings({{"time.alpha", "0.3"}}), "time.alpha = 0.3 is above the 0.25"));
    // The adaptive step keeps under every limit, so nothing to say: the
    // viscous one shortens it (1.8 ms, below alpha d0 / c0 = 2.5 ms).
    cmd::sph::Simulation sim(sphtest::make_config({{"sph.dimensions", "2"}, {"fluid.c0", "10"}, {"fluid.nu", "1"},
                                                   {"time.adaptive", "true"}}),
                             small_tank());
    sim.step();
    EXPECT_LE(sim.dt(), 0.125 * 0.12 * 0.12 / 1.0 * (1 + 1e-12));
}

// During the run the force limit follows the largest acceleration: a fluid
// particle set 0.5 d0 above a floor whose boundary particles are compressed
// to 1.3 rho0 (p = B (1.3^7 - 1) = 7.5e4 Pa at c0 = 10 m/s) is pushed at a
// few hundred m/s^2 (a neighbour at d0 alone: m p / rho^2 |grad W| = 120
// m/s^2), whose limit (about 5 ms at 300 m/s^2) is below the fixed 10 ms
// step: said once, with the time. (The step also exceeds the acoustic
// limit: that is said at the start.)
TEST(SphTimeStep, TheForceLimitIsCheckedDuringTheRun) {
    auto st = small_tank();
    auto& m = st.particles;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (m.kind[i] != cmd::kFluid && m.z[i] < 0) m.density[i] = 1300;
    cmd::sph::Simulation sim(sphtest::make_config({{"sph.dimensions", "2"}, {"fluid.c0", "10"}, {"time.dt", "0.01"},
                                                   {"fluid.hydrostatic-start", "false"}, {"time.end", "1"}}),
                             std::move(st));
    std::vector<std::string> said;
    for (int k = 0; k < 3; ++k) {
        try {
            sim.step();
        } catch (const cmd::sph::SolverFault&) {
            break;  // a step this long may blow up: what matters is that the limit was said first
        }
        for (auto& w : sim.take_run_warnings()) said.push_back(w);
    }
    for (auto& w : sim.take_run_warnings()) said.push_back(w);
    EXPECT_EQ(std::count_if(said.begin(), said.end(),
                            [](const std::string& w) { return w.find("exceeds the force limit 0.25 sqrt(h / max|a|)") != std::string::npos; }),
              1);
}

// Splashes are removed and counted, and the run goes on: a lone particle
// of density 650 (below 700 = rho0 (1 - 0.3), the default band; alone, its
// density does not change) goes at the first step; a lone particle thrown
// up at 40 m/s leaves the closed domain box (10 h above the model's top, the
// first particle 0.5 m above the walls) within 1.7 / (40 dt) + 1 steps and goes too. The tank's own water
// stays; the counts survive in removed_splash(), not in removed_fluid().
TEST(SphTimeStep, SplashesAreRemovedAndCountedAndTheRunGoesOn) {
    auto st = small_tank();
    const std::size_t fluid0 =
        static_cast<std::size_t>(std::count(st.particles.kind.begin(), st.particles.kind.end(), cmd::kFluid));
    double top = -1e9;
    for (double z : st.particles.z) top = std::max(top, z);
    add_fluid(st.particles, 0.35, top + 0.5, 0, 650);  // over the tank, 0.5 m above its walls: alone
    add_fluid(st.particles, 0.45, top, 40, 1000);      // between the walls' tops, 0.35 m from each
    cmd::sph::Simulation sim(sphtest::make_config({{"sph.dimensions", "2"}, {"fluid.c0", "20"},
                                                   {"fluid.hydrostatic-start", "false"}, {"time.end", "1"}}),
                             std::move(st));
    EXPECT_EQ(sim.fluid_count(), fluid0 + 2);
    sim.step();
    EXPECT_EQ(sim.removed_splash(), 1u);
    const int steps = static_cast<int>(1.7 / (40 * sim.dt())) + 2;
    std::vector<std::string> said;
    for (int k = 0; k < steps; ++k) {
        sim.step();
        for (auto& w : sim.take_run_warnings()) said.push_back(w);
    }
    EXPECT_EQ(sim.removed_splash(), 2u);
    EXPECT_EQ(sim.removed_fluid(), 0u);
    EXPECT_EQ(sim.fluid_count(), fluid0);
    // 2 of 34 fluid particles: over the default 0.1 % warning share.
    EXPECT_TRUE(any_contains(said, "removed as splashes"));
}
