// Dam break against a wall, Lobovsky et al. (2014), H = 300 mm (SPEC 12:
// "first-impact time and peak of sensor 1 compared and reported"). 2D model,
// the paper's scheme plus delta-SPH density diffusion (0.1), which wall
// pressures need: without it the dynamic boundary's pressure rings.
//
// Compared per sensor: the first-impact time (p first above 0.1 rho0 g H),
// the peak and the mean over T in [3.5, 5.5] (the flow running up and down
// the wall after the impact, a quasi-steady load), with T = t sqrt(g / H).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "hazard/pressure_sensor.hpp"
#include "sph_test_util.hpp"

namespace {

using cmd::sph::FrontPoint;

struct Load {
    double impact = 0, peak = 0, peak_T = 0, plateau = 0;
};

// First T with p above `level`, the peak, the mean over T in [3.5, 5.5].
Load load_of(const std::vector<FrontPoint>& s, double level = 0.1) {
    Load l;
    l.impact = std::numeric_limits<double>::infinity();
    double sum = 0;
    int n = 0;
    for (const auto& [T, p] : s) {
        if (p > level && !std::isfinite(l.impact)) l.impact = T;
        if (p > l.peak) l.peak = p, l.peak_T = T;
        if (T >= 3.5 && T <= 5.5) sum += p, ++n;
    }
    l.plateau = n ? sum / n : 0;
    return l;
}

// p / (rho0 g H) of every sensor, every step, up to T = T_end.
std::vector<std::vector<FrontPoint>> run_lobovsky(int per_H, double T_end,
                                                  const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    const double H = 0.3, g = 9.81, rho0 = 1000;
    std::vector<std::pair<std::string, std::string>> kv = {
        {"sph.dimensions", "2"}, {"fluid.nu", "1e-6"}, {"sph.density-diffusion", "0.1"},
        {"sph.artificial-viscosity", "0.02"},
        {"fluid.max-speed", std::to_string(std::sqrt(2 * g * H))},
        {"time.end", std::to_string(T_end * std::sqrt(H / g))}};
    kv.insert(kv.end(), extra.begin(), extra.end());
    auto cfg = sphtest::make_config(kv);
    cmd::sph::StartState st;
    st.particles = cmd::sph::lobovsky_model(H, per_H, 4.0);
    st.d0 = H / per_H;
    cmd::sph::Simulation sim(cfg, std::move(st));
    const cmd::sph::CubicSplineKernel W(sim.h(), 2);
    const auto& sensors = cmd::sph::lobovsky_sensors();
    std::vector<std::vector<FrontPoint>> out(sensors.size());
    const double xw = cmd::sph::kLobovskyTankOverH * H, tscale = std::sqrt(g / H);
    while (sim.time() < cfg.end - 0.5 * sim.dt()) {
        sim.step();
        for (std::size_t k = 0; k < sensors.size(); ++k) {
            const double p = cmd::sph::sensor_pressure(sim.state(), {xw, 0.0, sensors[k].z_over_H * H}, W);
            out[k].push_back({sim.time() * tscale, p / (rho0 * g * H)});
        }
    }
    return out;
}

// Prints each sensor's figures against Lobovsky's; returns the loads.
std::vector<std::pair<Load, Load>> compare(const std::vector<std::vector<FrontPoint>>& sim) {
    std::vector<std::pair<Load, Load>> r;
    const auto& sensors = cmd::sph::lobovsky_sensors();
    for (std::size_t k = 0; k < sensors.size(); ++k) {
        const Load s = load_of(sim[k]), e = load_of(sensors[k].points);
        std::printf("%-20s impact T %.3f (exp. %.3f, %+.1f %%), peak %.2f at T %.3f (exp. %.2f at %.3f, %+.0f %%), "
                    "mean over T 3.5-5.5 %.3f (exp. %.3f, %+.1f %%)\n",
                    sensors[k].name.c_str(), s.impact, e.impact, 100 * (s.impact - e.impact) / e.impact, s.peak,
                    s.peak_T, e.peak, e.peak_T, 100 * (s.peak - e.peak) / e.peak, s.plateau, e.plateau,
                    100 * (s.plateau - e.plateau) / e.plateau);
        r.push_back({s, e});
    }
    return r;
}

}  // namespace

// SPEC 12 asks for the first-impact time and the peak of sensor 1, compared
// and reported. The impact time is tested (5 %, the bar SPEC 12 sets for the
// surge front); the pressures are printed and reported in the README, not
// tested: they are not right yet (README, "Wall pressure").
#ifndef SPH_LONG
TEST(SphWallPressure, FirstImpactAgainstLobovsky) {
    const auto r = compare(run_lobovsky(30, 6.0));
    EXPECT_LT(std::abs(r[0].first.impact - r[0].second.impact) / r[0].second.impact, 0.05);
}
#else
TEST(SphWallPressureLong, FirstImpactAgainstLobovskyFine) {
    const auto r = compare(run_lobovsky(60, 6.0));
    EXPECT_LT(std::abs(r[0].first.impact - r[0].second.impact) / r[0].second.impact, 0.05);
}
// Issue 16 item 5: the paper's nearly inviscid scheme (no density
// diffusion, no artificial viscosity) at 60 per H used to stop at t =
// 0.67-0.73 s on a splash particle of negative density; with splashes
// removed and counted it runs through (the tank open at the top, as the
// laboratory's: spray over the walls leaves). Measured 2026-12-21: sensor 1
// impact T 2.391 (-1.5 %), peak 99 (+3386 %: the paper's scheme's acoustic
// spikes), plateau 0.870 (+47 %). Asserted: it runs to T = 6 and the impact
// time (SPEC 12's 5 %).
TEST(SphWallPressureLong, PaperSchemeRunsThroughAtSixtyPerH) {
    const auto r = compare(run_lobovsky(60, 6.0, {{"sph.density-diffusion", "0"}, {"sph.artificial-viscosity", "0"},
                                                  {"domain.open", "z+"}}));
    EXPECT_LT(std::abs(r[0].first.impact - r[0].second.impact) / r[0].second.impact, 0.05);
}
#endif

// Exploration: SPH_LOB_PER_H, and case keys as SPH_LOB_KV="key=value;key=value".
TEST(SphWallPressure, DISABLED_Explore) {
    const char* n = std::getenv("SPH_LOB_PER_H");
    std::vector<std::pair<std::string, std::string>> extra;
    if (const char* kv = std::getenv("SPH_LOB_KV")) {
        std::string s = kv;
        for (std::size_t b = 0; b < s.size();) {
            std::size_t e = s.find(';', b);
            if (e == std::string::npos) e = s.size();
            const std::string item = s.substr(b, e - b);
            const std::size_t q = item.find('=');
            if (q != std::string::npos) extra.push_back({item.substr(0, q), item.substr(q + 1)});
            b = e + 1;
        }
    }
    const auto r = run_lobovsky(n ? std::atoi(n) : 30, 6.0, extra);
    compare(r);
    if (const char* dump = std::getenv("SPH_LOB_DUMP")) {  // T, p1, p3, p4 per step
        FILE* f = std::fopen(dump, "w");
        for (std::size_t i = 0; f && i < r[0].size(); ++i)
            std::fprintf(f, "%.5f,%.4f,%.4f,%.4f\n", r[0][i].T, r[0][i].Z, r[1][i].Z, r[2][i].Z);
        if (f) std::fclose(f);
    }
}
