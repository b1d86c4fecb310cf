// main() of a GoogleTest executable run under mpirun (cmd_add_test MPI_MAIN):
// one rank prints, and a failure on any rank fails every rank's exit code
// (and so mpirun's).
#include <mpi.h>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) {
        auto& l = ::testing::UnitTest::GetInstance()->listeners();
        delete l.Release(l.default_result_printer());
    }
    const int rc = RUN_ALL_TESTS();
    int worst = rc;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return worst;
}
