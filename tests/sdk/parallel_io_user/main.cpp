// Writes a two-particle file with the collective writer on MPI_COMM_WORLD.
//   parallel_io_user OUT.h5
#include <mpi.h>

#include <cstdio>

#include <cmdhub/parallel_io.hpp>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rc = 0;
    try {
        cmd::ParticleData p;
        p.push(0, 0, 0, cmd::kBoundary, 1, cmd::kGroundGroup);
        p.push(1, 0, 0, cmd::kFluid, 2, 1);
        cmd::ParticleAttributes a;
        a.d0 = 1;
        cmd::agree_on_errors(nullptr, static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD)));
        std::printf("%zu\n", cmd::write_particle_file_collective(argv[1], p, a,
                                                                 static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD))));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "parallel_io_user: %s\n", e.what());
        rc = 1;
    }
    MPI_Finalize();
    return rc;
}
