#pragma once
// MPI_COMM_WORLD for tests run under mpirun (cmd_add_test MPI_RANKS ... MPI_MAIN).
#include <mpi.h>

namespace cmd::test {

inline int world_rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
inline int world_size() {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}
// Its Fortran handle, as cmdhub's APIs take a communicator.
inline int world_f() { return static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD)); }

}  // namespace cmd::test
