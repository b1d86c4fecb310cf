// cmdhub::parallel_io on several ranks (ctest parallel_io_tests_np_2, under a
// timeout): an error one rank sees is every rank's before the next
// collective, so none is left waiting in it (issue 15).
#include <mpi.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "cmdhub/error.hpp"
#include "cmdhub/parallel_io.hpp"
#include "mpi_world.hpp"

namespace fs = std::filesystem;
using namespace cmd;

using test::world_f;
using test::world_rank;
using test::world_size;

namespace {

// A folder every rank sees, made by rank 0.
fs::path shared_dir(const std::string& name) {
    const fs::path d = fs::path(CMDHUB_BINARY_DIR) / "test-tmp" / ("parallel_io_" + name);
    if (world_rank() == 0) {
        fs::remove_all(d);
        fs::create_directories(d);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    return d;
}

ParticleData some_particles(int rank, int n) {
    ParticleData p;
    for (int i = 0; i < n; ++i)
        p.push(i, rank, 0, i % 2 ? kFluid : kBoundary, static_cast<std::uint64_t>(rank * 1000 + i), i % 2);
    return p;
}

template <class E>
std::exception_ptr as_ptr(const E& e) { return std::make_exception_ptr(e); }

}  // namespace

TEST(AgreeOnErrors, NothingCaughtIsNoError) { EXPECT_NO_THROW(agree_on_errors(nullptr, world_f())); }

TEST(AgreeOnErrors, OneRanksErrorIsEveryRanksWithItsKindAndRank) {
    const int last = world_size() - 1;
    if (last == 0) GTEST_SKIP() << "needs 2 ranks";
    auto mine = world_rank() == last ? as_ptr(InputError("model.h5: no such model file")) : nullptr;
    try {
        agree_on_errors(mine, world_f());
        FAIL() << "rank " << world_rank() << " did not throw";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "model.h5: no such model file (rank " + std::to_string(last) + ")");
    }
}

TEST(AgreeOnErrors, TheLowestFailingRankSpeaks) {
    if (world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
    auto mine = world_rank() == 0 ? as_ptr(OptionError("bad key")) : as_ptr(Error("other"));
    try {
        agree_on_errors(mine, world_f());
        FAIL();
    } catch (const OptionError& e) {
        EXPECT_EQ(std::string(e.what()), "bad key");
    }
}

TEST(CollectiveParticleFile, WritesEveryRanksRows) {
    const fs::path d = shared_dir("ok");
    const auto p = some_particles(world_rank(), 3);
    ParticleAttributes a;
    a.d0 = 0.5;
    EXPECT_EQ(write_particle_file_collective(d / "p.h5", p, a, world_f()), 3u * world_size());
    MPI_Barrier(MPI_COMM_WORLD);
    ParticleAttributes back;
    const auto q = read_particle_file(d / "p.h5", &back);
    EXPECT_EQ(q.size(), 3u * world_size());
    EXPECT_EQ(back.d0, 0.5);
    EXPECT_TRUE(fs::exists(d / "p.h5.xmf"));
}

// The length check comes before H5Fcreate, a collective: with the check
// agreed on, the other ranks do not wait there for the rank that gave up.
TEST(CollectiveParticleFile, ABadPartOnOneRankIsEveryRanksErrorAndLeavesNoFile) {
    if (world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
    const fs::path d = shared_dir("bad");
    auto p = some_particles(world_rank(), 3);
    const int last = world_size() - 1;
    if (world_rank() == last) p.group.pop_back();
    try {
        write_particle_file_collective(d / "p.h5", p, ParticleAttributes{}, world_f());
        FAIL() << "rank " << world_rank() << " did not throw";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), (d / "p.h5").string() + ": particle fields of different lengths (rank " +
                                             std::to_string(last) + ")");
    }
    MPI_Barrier(MPI_COMM_WORLD);
    EXPECT_TRUE(fs::is_empty(d)) << "something was left in " << d;
}
