#pragma once
// A pressure sensor on a wall, as a laboratory pressure transducer reads it:
// the Shepard-normalised SPH interpolation of the fluid pressure at a point,
//   p(x) = sum_j p_j W(|x - x_j|) m_j / rho_j  /  sum_j W(|x - x_j|) m_j / rho_j
// over the fluid particles within the kernel support (0 where there is none).
// The Shepard denominator corrects the kernel's truncation at the wall, so the
// point may lie on the wall face itself.
#include "scheme/cubic_spline_kernel.hpp"
#include "parallel/communicator.hpp"
#include "cmdhub/particle_file.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

struct SensorPoint {
    double x, y, z;
};

// Over the LOCAL fluid particles of every rank, combined with `comm`
// (collective; every rank gets the result). Brute force over the particles:
// meant for a few sensors sampled every step, not for maps.
double sensor_pressure(const ParticleSet& p, const SensorPoint& at, const CubicSplineKernel& W,
                       const Communicator& comm = Communicator());

}  // namespace cmd::sph
