// More than INT_MAX bytes through the particle exchange for real (issue 15
// item 6: an int count overflows past 2 GiB): on 2 ranks, rank 0 sends
// INT_MAX + 4099 bytes to rank 1, once any rank to any rank (a start-up
// migration shipping a whole share) and once over the neighbour set (a
// halo); every byte is checked. About 4.3 GiB of memory a run: label long.
#include <gtest/gtest.h>

#include <climits>
#include <cstdint>

#include "parallel/communicator.hpp"

using cmd::sph::Communicator;

namespace {
char byte_at(std::size_t k) { return static_cast<char>((k * 2654435761u) >> 13); }
}  // namespace

TEST(SphExchangeLarge, MoreThanIntMaxBytesArriveWhole) {
    const Communicator w = Communicator::world();
    if (w.size() != 2) GTEST_SKIP() << "runs on 2 ranks";
    const std::size_t n = static_cast<std::size_t>(INT_MAX) + 4099;
    for (int neighbour = 0; neighbour < 2; ++neighbour) {
        std::vector<char> send;
        std::vector<std::size_t> counts = {0, 0};
        if (w.rank() == 0) {
            send.resize(n);
            for (std::size_t k = 0; k < n; ++k) send[k] = byte_at(k);
            counts[1] = n;
        }
        std::vector<std::size_t> from;
        const std::vector<char> in =
            neighbour ? w.exchange(send, counts, std::vector<int>{0, 1}, &from) : w.exchange(send, counts, &from);
        std::vector<char>().swap(send);
        if (w.rank() == 1) {
            ASSERT_EQ(in.size(), n);
            EXPECT_EQ(from[0], n);
            std::size_t bad = 0;
            for (std::size_t k = 0; k < n; ++k) bad += in[k] != byte_at(k);
            EXPECT_EQ(bad, 0u);
        } else {
            EXPECT_TRUE(in.empty());
        }
    }
}
