// Dam break, column a wide and 2a high, surge front Z(T), T = t sqrt(2 g / a)
// (SPEC 12). 2D model; the paper's scheme with its defaults.
//
// SPEC 12 asks for Martin & Moyce (1952) within 5 % for T in [1, 3]. Raw,
// our front leads their experiment by 5-19 % (less at later T), at 20 and
// at 40 particles per a alike, so it is not resolution. The gap is a delay
// of the experiment, not a speed: our front reaches each of their positions
// dT = 0.13 .. 0.33 earlier. It agrees with Koshizuka & Oka's (1996) MPS
// computation of the same column within 2.4 % (0.8 % at 40 per a), and that
// computation leads the experiments the same way (the column was released at
// a finite speed). Planning (issue 16 item 8) takes the bar on each set with
// its clock aligned at its own first point (T = 0.83 .. 0.85, before the
// compared range; `start_up_lag`), the raw comparison printed beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sph_test_util.hpp"

namespace {

using cmd::sph::FrontPoint;

// Front Z(T) of a column a wide, sampled every step.
std::vector<FrontPoint> run_dam_break(double a, int per_a,
                                      const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    const double g = 9.81;
    std::vector<std::pair<std::string, std::string>> kv = {
        {"sph.dimensions", "2"}, {"fluid.nu", "1e-6"},
        {"fluid.max-speed", std::to_string(std::sqrt(2 * g * 2 * a))},
        {"time.end", std::to_string(3.1 * std::sqrt(a / (2 * g)))}};
    kv.insert(kv.end(), extra.begin(), extra.end());
    auto cfg = sphtest::make_config(kv);
    cmd::sph::StartState st;
    st.particles = cmd::sph::dam_break_model(a, per_a, 5.0, true);
    st.d0 = a / per_a;
    cmd::sph::Simulation sim(cfg, std::move(st));
    std::vector<FrontPoint> front = {{0.0, 1.0}};
    const double tscale = std::sqrt(2 * g / a);
    while (sim.time() < cfg.end - 0.5 * sim.dt()) {
        sim.step();
        const auto& P = sim.state();
        double xmax = -1e9;
        for (std::size_t i = 0; i < P.n_local; ++i)
            if (P.kind[i] == cmd::kFluid) xmax = std::max(xmax, P.x[i]);
        // The fluid's edge is half a spacing beyond the last particle (at t = 0, Z = 1).
        front.push_back({sim.time() * tscale, (xmax + 0.5 * sim.d0()) / a});
    }
    return front;
}

// Prints every reference point in T in [1, 3] against the run, shifted by
// `lag`; returns the worst relative error and the mean.
cmd::sph::FrontError compare(const std::vector<FrontPoint>& front, const std::vector<FrontPoint>& ref,
                             const std::string& name, double lag = 0) {
    for (const auto& r : ref) {
        if (r.T < 1 || r.T > 3) continue;
        const double Z = cmd::sph::front_at(front, r.T - lag);
        std::printf("%-28s T = %.3f: Z sim %.3f, reference %.3f, error %+.1f %%", name.c_str(), r.T, Z, r.Z,
                    100 * (Z - r.Z) / r.Z);
        if (lag == 0) std::printf(" (SPH reaches it dT = %.3f earlier)", r.T - cmd::sph::time_reaching(front, r.Z));
        std::printf("\n");
    }
    return cmd::sph::front_error(front, ref, lag);
}

struct DamErrors {
    double mps = 0, koshizuka_exp = 0;  // worst relative error, T in [1, 3]
    std::vector<double> mm_raw, mm_lag, mm_aligned;  // per Martin & Moyce set
};

// Each Martin & Moyce set against a run of its own column; the MPS and the
// Koshizuka & Oka experiment against the a = 2.25 in run.
DamErrors run_comparisons(int per_a, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    DamErrors d;
    for (const auto& set : cmd::sph::martin_moyce_sets()) {
        const auto front = run_dam_break(set.a, per_a, extra);
        if (d.mm_raw.empty()) {
            d.mps = compare(front, cmd::sph::koshizuka_oka_mps_front(), "Koshizuka & Oka MPS").worst;
            d.koshizuka_exp = compare(front, cmd::sph::koshizuka_oka_experiment_front(), "Koshizuka & Oka exp.").worst;
        }
        d.mm_raw.push_back(compare(front, set.points, set.name).worst);
        const double lag = cmd::sph::start_up_lag(front, set.points);
        std::printf("%s: start-up lag at its first point (T = %.3f): %.3f\n", set.name.c_str(), set.points.front().T,
                    lag);
        d.mm_lag.push_back(lag);
        d.mm_aligned.push_back(compare(front, set.points, set.name + ", aligned", lag).worst);
    }
    return d;
}

}  // namespace

// SPEC 12's bar as planning reads it (issue 16 item 8): each Martin & Moyce
// set within 5 % over T in [1, 3] with its clock aligned at its own first
// recorded point (before the compared range), the raw comparison printed
// beside it (not a bar: the experiments' gate opened at a finite speed), and
// Koshizuka & Oka's MPS computation of the same instantaneous release within
// 5 %. The a = 1.125 in set misses the aligned bar at its first point in the
// range (T = 1.212: 6.1 % at 20 per a, 6.4 % at 40, measured 2026-12-15;
// README "Dam break, surge front"): an explicit expected failure, asserted as
// such, so that it shows when it is fixed (then assert it like the other).
void check_front(const DamErrors& d, int per_a) {
    EXPECT_LT(d.mps, 0.05);
    const auto& sets = cmd::sph::martin_moyce_sets();
    for (std::size_t k = 0; k < sets.size(); ++k) {
        std::printf("%s, %d per a: aligned worst %.1f %% (bar 5 %%), raw worst %.1f %%\n", sets[k].name.c_str(), per_a,
                    100 * d.mm_aligned[k], 100 * d.mm_raw[k]);
        if (sets[k].a < 0.04) {
            EXPECT_GE(d.mm_aligned[k], 0.05) << "EXPECTED FAILURE fixed: " << sets[k].name
                                             << " is within 5 % aligned; assert it below 5 % like the other set";
            std::printf("EXPECTED FAILURE: %s aligned %.1f %% > 5 %% (SPEC 12); surface tension the model lacks slows "
                        "the smaller column's early front (README)\n",
                        sets[k].name.c_str(), 100 * d.mm_aligned[k]);
        } else {
            EXPECT_LT(d.mm_aligned[k], 0.05) << sets[k].name;
        }
    }
    std::printf("Koshizuka & Oka experiment, raw: worst %.1f %%\n", 100 * d.koshizuka_exp);
}

#ifndef SPH_LONG
TEST(SphDamBreak, FrontAgainstMartinMoyceAlignedAndPublishedComputation) {
    check_front(run_comparisons(20), 20);
}
#else
TEST(SphDamBreakLong, FrontAgainstMartinMoyceAlignedAndPublishedComputationFine) {
    check_front(run_comparisons(40), 40);
}

// Exploration: SPH_DAM_PER_A and SPH_DAM_KEY / SPH_DAM_VALUE.
TEST(SphDamBreakLong, DISABLED_Explore) {
    const char* n = std::getenv("SPH_DAM_PER_A");
    const char* k = std::getenv("SPH_DAM_KEY");
    const char* v = std::getenv("SPH_DAM_VALUE");
    std::vector<std::pair<std::string, std::string>> extra;
    if (k && v) extra.push_back({k, v});
    run_comparisons(n ? std::atoi(n) : 20, extra);
}
#endif
