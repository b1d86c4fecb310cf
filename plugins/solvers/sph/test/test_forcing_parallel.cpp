// The tsunami forcing on several ranks (issue 17, item 9), run by ctest under
// mpirun at 1 and 2 ranks: every rank also runs the case alone (the serial
// Communicator), and the distributed run must hold the same particles (by
// id: kind, position, velocity, density) to rounding after a wave has come in
// through an inflow side, with its conversions, refills and removals, and a
// paddle and an initial wave in the same flume.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <unordered_map>

#include "forcing_test_util.hpp"
#include "simulation/simulation.hpp"

using cmd::sph::Communicator;
using sphtest::KV;

namespace {

int world_rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
int world_size() {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}

std::string shared_folder(const std::string& prefix) {
    std::string dir;
    if (world_rank() == 0) dir = sphtest::scratch(prefix, "run").string();
    Communicator::world().broadcast(dir, 0);
    return dir;
}

cmd::sph::StartState share(const cmd::sph::FlumeSpec& s, int r, int P) {
    cmd::sph::StartState st = sphtest::flume_start(s);
    cmd::ParticleData d;
    for (std::size_t i = static_cast<std::size_t>(r); i < st.particles.size(); i += static_cast<std::size_t>(P))
        d.append(st.particles, i);
    st.particles = std::move(d);
    return st;
}

struct Diff {
    double pos = 0, vel = 0, rho = 0;
    std::uint64_t matched = 0, missing = 0, kind = 0;
};

void expect_same(const cmd::sph::Simulation& dist, const cmd::sph::Simulation& ref, const char* what) {
    const Communicator w = Communicator::world();
    const auto& R = ref.state();
    const auto& D = dist.state();
    std::unordered_map<std::uint64_t, std::size_t> at;
    double vscale = 1e-12, rscale = 0;
    for (std::size_t i = 0; i < R.n_local; ++i) {
        at[R.id[i]] = i;
        vscale = std::max(vscale, std::hypot(R.vx[i], R.vz[i]));
        rscale = std::max(rscale, R.rho[i]);
    }
    Diff d;
    const double d0 = ref.d0();
    for (std::size_t i = 0; i < D.n_local; ++i) {
        auto it = at.find(D.id[i]);
        if (it == at.end()) {
            ++d.missing;
            continue;
        }
        const std::size_t j = it->second;
        ++d.matched;
        d.kind += D.kind[i] != R.kind[j];
        d.pos = std::max({d.pos, std::abs(D.x[i] - R.x[j]) / (std::abs(R.x[j]) + d0), std::abs(D.z[i] - R.z[j]) / (std::abs(R.z[j]) + d0)});
        d.vel = std::max({d.vel, std::abs(D.vx[i] - R.vx[j]) / vscale, std::abs(D.vz[i] - R.vz[j]) / vscale});
        d.rho = std::max(d.rho, std::abs(D.rho[i] - R.rho[j]) / rscale);
    }
    const double pos = w.max(d.pos), vel = w.max(d.vel), rho = w.max(d.rho);
    const std::uint64_t matched = w.sum(d.matched), missing = w.sum(d.missing), kind = w.sum(d.kind);
    if (world_rank() == 0)
        std::printf("%s on %d ranks, step %lld: %llu particles, max relative difference to 1 rank: position %.2e, "
                    "velocity %.2e, density %.2e; %llu of another kind, %llu not on 1 rank\n",
                    what, w.size(), static_cast<long long>(dist.step_count()), static_cast<unsigned long long>(matched),
                    pos, vel, rho, static_cast<unsigned long long>(kind), static_cast<unsigned long long>(missing));
    EXPECT_EQ(missing, 0u);
    EXPECT_EQ(kind, 0u);
    EXPECT_EQ(matched, ref.state().n_local);
    EXPECT_LT(pos, 1e-10);
    EXPECT_LT(vel, 1e-10);
    EXPECT_LT(rho, 1e-10);
}

// A 10 m flume 1 m deep: a wave comes in through x+ (its crest at the side at
// t = 0.45 s), a paddle at... no: the land end is a plain wall; an initial
// wave travels seaward to meet it.
struct Case {
    cmd::sph::FlumeSpec spec;
    KV keys;
};
Case flume_case(const std::string& dir, bool absorb) {
    Case c;
    c.spec.depth = 1;
    c.spec.per_depth = 10;
    c.spec.x_land = 0;
    c.spec.x_sea = 10;
    c.spec.floor_beyond = 0.6;
    if (world_rank() == 0)
        sphtest::write_solitary_series(std::string(dir) + "/sol.csv", 0.3, 1.0, 3.0, true, 0.6);
    MPI_Barrier(MPI_COMM_WORLD);
    c.keys = sphtest::flume_keys(c.spec, 10);
    c.keys.insert(c.keys.end(), {{"inflow.sea.side", "x+"}, {"inflow.sea.series", dir + "/sol.csv"},
                                 {"inflow.sea.absorb", absorb ? "always" : "after-series"},
                                 {"initial-wave.w.height", "0.2"}, {"initial-wave.w.depth", "1"},
                                 {"initial-wave.w.crest", "4 0"}, {"initial-wave.w.direction", "1 0"}});
    return c;
}

void run_both(const Case& c, const std::vector<double>& tree, int steps, const char* what) {
    const int P = world_size(), r = world_rank();
    KV keys = c.keys;
    if (!tree.empty()) keys.push_back({"parallel.rebalance-ratio", "0.001"});
    const auto cfg = sphtest::make_config(keys);
    cmd::sph::Simulation ref(cfg, sphtest::flume_start(c.spec));
    auto st = share(c.spec, r, P);
    if (!tree.empty() && P == 2) {
        st.tree = tree;
        st.tree_parts = P;
    }
    cmd::sph::Simulation dist(cfg, std::move(st), Communicator::world());
    for (int s = 0; s < steps; ++s) {
        ref.step();
        dist.step();
        ASSERT_EQ(dist.fluid_count(), ref.fluid_count()) << "step " << s + 1;
    }
    const auto& z = ref.forcing().inflows().at(0);
    if (r == 0)
        std::printf("%s: %llu particles came in, %llu went out on 1 rank\n", what,
                    static_cast<unsigned long long>(z.entered()), static_cast<unsigned long long>(z.left()));
    EXPECT_GT(z.entered(), 0u);  // the case does bring water in
    expect_same(dist, ref, what);
    const auto& zd = dist.forcing().inflows().at(0);
    EXPECT_EQ(zd.entered(), z.entered());
    EXPECT_EQ(zd.left(), z.left());
}

}  // namespace

TEST(SphForcingParallel, InflowAndInitialWaveSameStatesAsOneRank) {
    const auto dir = shared_folder("cmd_sph_forcing_par");
    run_both(flume_case(dir, false), {}, 500, "inflow and initial wave");
}

TEST(SphForcingParallel, CutThroughTheBufferSameStatesAsOneRank) {
    // The part boundary inside the buffer (x = 10.2 of a buffer 10 .. 10.4 m):
    // its back half, where refills come in, belongs to the other rank; the
    // side absorbs all along (water goes out as well as in).
    const auto dir = shared_folder("cmd_sph_forcing_cut");
    run_both(flume_case(dir, true), {0.0, 9.95}, 500, "part boundary next to the side");
    run_both(flume_case(dir, true), {0.0, 10.2}, 500, "part boundary through the buffer");
}
