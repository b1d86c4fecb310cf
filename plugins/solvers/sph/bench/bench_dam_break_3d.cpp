// Benchmark: a 3D dam break of about 150,000 particles with the paper's
// settings (h = 1.2 d0, cell 2.5 h, alpha = 0.25, nu = 1e-6, XSPH 0.5), run
// for a few steps. Prints fluid particle-steps per second per core and bytes
// per particle.
//   bench_sph_dam_break_3d [steps = 20] [particles per a = 28] [cross-stream particles = 50]
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>

#include "cmdhub/options.hpp"
#include "cmdhub/report.hpp"
#include "simulation.hpp"
#include "validation_models.hpp"

int main(int argc, char** argv) {
    const int steps = argc > 1 ? std::atoi(argv[1]) : 20;
    const int per_a = argc > 2 ? std::atoi(argv[2]) : 28;
    const int ny = argc > 3 ? std::atoi(argv[3]) : 50;
    const double a = 0.3, g = 9.81;
    cmd::sph::CaseConfig cfg;
    cmd::OptionSet set("sph");
    cfg.declare(set);
    set.set("fluid.nu", "1e-6");
    set.set("fluid.max_speed", std::to_string(std::sqrt(2 * g * 2 * a)));
    cfg.finalize();
    cmd::sph::StartState st;
    st.particles = cmd::sph::dam_break_model(a, per_a, 3.0, false, ny);
    st.d0 = a / per_a;
    cmd::sph::Simulation sim(cfg, std::move(st));
    const std::size_t nf = sim.fluid_count(), nb = sim.boundary_count();
    std::printf("3D dam break: %zu fluid + %zu boundary = %zu particles, d0 = %.4g m, h = %.4g m, dt = %.3g s\n", nf,
                nb, nf + nb, sim.d0(), sim.h(), sim.dt());
    sim.step();  // first step: allocation and first-touch, not timed
    cmd::Stopwatch clock;
    const std::clock_t c0 = std::clock();
    for (int s = 0; s < steps; ++s) sim.step();
    const double wall = clock.seconds();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    // On a shared machine wall time includes waiting for the core; the CPU
    // figure is this process's own time.
    std::printf("%d steps in %.3f s wall, %.3f s CPU\n", steps, wall, cpu);
    std::printf("fluid particle-steps per second per core: %.3g (CPU time), %.3g (wall time; 1 process, 1 thread)\n",
                static_cast<double>(nf) * steps / cpu, static_cast<double>(nf) * steps / wall);
    std::printf("bytes per particle: %.0f held by the solver's arrays; %.0f peak resident memory / particles\n",
                sim.bytes_per_particle(), static_cast<double>(cmd::peak_memory_bytes()) / static_cast<double>(nf + nb));
    return 0;
}
