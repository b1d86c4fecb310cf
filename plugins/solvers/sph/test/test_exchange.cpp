// The particle exchange (Communicator::exchange, issue 15 item 6), run by
// ctest under mpirun at 1-4 ranks: every byte arrives where it was sent, in
// peer (rank) order, with the counts right, both with the neighbour set and
// any rank to any rank; with the largest message lowered to a few bytes, so
// every transfer goes in many pieces, the pieces reassemble the same bytes,
// and a 3D dam break whose halo and migration messages are split into pieces
// smaller than one particle record runs bit for bit as with whole messages.
// (test_exchange_large.cpp sends more than INT_MAX bytes for real.)
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <set>

#include "parallel/communicator.hpp"
#include "sph_test_util.hpp"

using cmd::sph::Communicator;

namespace {

// The byte number k of what rank `from` sends to rank `to`.
char byte_of(int from, int to, std::size_t k) { return static_cast<char>((from * 131 + to * 31 + k * 7 + k / 253) & 0xff); }
// How many bytes rank `from` sends to rank `to` (some zero).
std::size_t bytes_between(int from, int to) { return static_cast<std::size_t>(((from + 1) * (to + 2) * 37) % 101) * ((from + to) % 3); }

struct Limit {  // a lowered largest message for one scope
    explicit Limit(std::size_t b) : saved(Communicator::max_message()) { Communicator::set_max_message(b); }
    ~Limit() { Communicator::set_max_message(saved); }
    std::size_t saved;
};

void check_neighbour_exchange() {
    const Communicator w = Communicator::world();
    const int P = w.size(), me = w.rank();
    // A ring: each rank with the ranks before and after it, and itself.
    std::set<int> s{me, (me + 1) % P, (me + P - 1) % P};
    const std::vector<int> peers(s.begin(), s.end());
    std::vector<char> send;
    std::vector<std::size_t> counts;
    for (int q : peers) {
        counts.push_back(bytes_between(me, q));
        for (std::size_t k = 0; k < counts.back(); ++k) send.push_back(byte_of(me, q, k));
    }
    std::vector<std::size_t> from;
    const std::vector<char> in = w.exchange(send, counts, peers, &from);
    ASSERT_EQ(from.size(), peers.size());
    std::size_t at = 0, bad = 0;
    for (std::size_t i = 0; i < peers.size(); ++i) {
        EXPECT_EQ(from[i], bytes_between(peers[i], me)) << "from rank " << peers[i];
        for (std::size_t k = 0; k < from[i] && at + k < in.size(); ++k) bad += in[at + k] != byte_of(peers[i], me, k);
        at += from[i];
    }
    EXPECT_EQ(at, in.size());
    EXPECT_EQ(bad, 0u);
}

void check_any_to_any_exchange() {
    const Communicator w = Communicator::world();
    const int P = w.size(), me = w.rank();
    std::vector<char> send;
    std::vector<std::size_t> counts;
    for (int q = 0; q < P; ++q) {
        counts.push_back(bytes_between(me, q));
        for (std::size_t k = 0; k < counts.back(); ++k) send.push_back(byte_of(me, q, k));
    }
    std::vector<std::size_t> from;
    const std::vector<char> in = w.exchange(send, counts, &from);
    ASSERT_EQ(from.size(), static_cast<std::size_t>(P));
    std::size_t at = 0, bad = 0;
    for (int q = 0; q < P; ++q) {
        EXPECT_EQ(from[static_cast<std::size_t>(q)], bytes_between(q, me)) << "from rank " << q;
        for (std::size_t k = 0; k < from[static_cast<std::size_t>(q)] && at + k < in.size(); ++k)
            bad += in[at + k] != byte_of(q, me, k);
        at += from[static_cast<std::size_t>(q)];
    }
    EXPECT_EQ(at, in.size());
    EXPECT_EQ(bad, 0u);
}

}  // namespace

TEST(SphExchange, LargestMessageIsIntMaxUnlessLowered) {
    EXPECT_EQ(Communicator::max_message(), static_cast<std::size_t>(INT_MAX));
    {
        Limit l(3);
        EXPECT_EQ(Communicator::max_message(), 3u);
    }
    EXPECT_EQ(Communicator::max_message(), static_cast<std::size_t>(INT_MAX));
    Limit l(std::size_t{1} << 40);  // never above INT_MAX: an MPI count is an int
    EXPECT_EQ(Communicator::max_message(), static_cast<std::size_t>(INT_MAX));
}

TEST(SphExchange, NeighbourExchangeDeliversEveryByte) {
    check_neighbour_exchange();
    for (std::size_t b : {1, 5, 64}) {
        Limit l(b);
        check_neighbour_exchange();
    }
}

TEST(SphExchange, AnyToAnyExchangeDeliversEveryByte) {
    check_any_to_any_exchange();
    for (std::size_t b : {1, 7, 100}) {
        Limit l(b);
        check_any_to_any_exchange();
    }
}

TEST(SphExchange, DamBreakInSmallPiecesBitForBit) {
    // Halo, halo updates and migration (start-up and per step) all split into
    // pieces of 100 bytes, smaller than one particle record.
    const Communicator w = Communicator::world();
    const int P = w.size(), r = w.rank();
    const double a = 0.1, g = 9.81;
    const cmd::ParticleData m = cmd::sph::dam_break_model(a, 8, 2.0, false, 8);
    auto cfg = sphtest::make_config({{"fluid.nu", "1e-6"}, {"fluid.max-speed", std::to_string(std::sqrt(2 * g * 2 * a))},
                                     {"time.end", "10"}});
    auto start = [&] {
        cmd::sph::StartState s;
        for (std::size_t i = static_cast<std::size_t>(r); i < m.size(); i += static_cast<std::size_t>(P))
            s.particles.push(m.x[i], m.y[i], m.z[i], m.kind[i], m.id[i], m.group[i]);
        s.d0 = a / 8;
        return s;
    };
    ASSERT_GT(cmd::sph::ParticleSet::record_bytes(), 100u);
    cmd::sph::Simulation whole(cfg, start(), w);
    const std::uint64_t calls0 = Communicator::exchange_totals().calls;
    std::uint64_t pieces_calls = 0;
    cmd::sph::Simulation pieces = [&] {
        Limit l(100);
        return cmd::sph::Simulation(cfg, start(), w);
    }();
    for (int s = 0; s < 30; ++s) {
        whole.step();
        Limit l(100);
        const std::uint64_t c0 = Communicator::exchange_totals().calls;
        pieces.step();
        pieces_calls += Communicator::exchange_totals().calls - c0;
    }
    EXPECT_GT(Communicator::exchange_totals().calls, calls0);
    EXPECT_GT(pieces_calls, 0u);
    const auto &A = whole.state(), &B = pieces.state();
    ASSERT_EQ(A.n_local, B.n_local);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < A.n_local; ++i)
        differ += A.id[i] != B.id[i] || A.x[i] != B.x[i] || A.y[i] != B.y[i] || A.z[i] != B.z[i] ||
                  A.vx[i] != B.vx[i] || A.vy[i] != B.vy[i] || A.vz[i] != B.vz[i] || A.rho[i] != B.rho[i];
    EXPECT_EQ(w.sum(static_cast<std::uint64_t>(differ)), 0u);
    EXPECT_EQ(w.sum(static_cast<std::uint64_t>(A.n_local)), m.size());
}
