// Particle shifting (sph.shifting; Lind, Xu, Stansby & Rogers 2012, J.
// Comput. Phys. 231:1499, eq. 12-14): after each step every fluid particle
// is moved down the gradient of the particle concentration C = sum_j V_j W_ij,
// dr_i = -D grad C_i, D = shifting h^2, its velocity and density carried
// with it to first order (phi' = phi + dr . grad phi is left out: the shift
// is a small fraction of d0). Why: under positive pressure the symmetric
// pressure term is a gradient descent on the same concentration, and the
// simple cubic lattice the particle city model is built on is a saddle of
// it at h = 1.2 d0 (test_kernel.cpp, SphLatticeStability): without shifting
// water meant to be at rest falls off the saddle and moves (README,
// "Water at rest"); shifting relaxes the particles into a minimum faster
// than the pressure term can give them speed, and then holds them there.
// At the free surface (grad . r below the bulk's dim, Lind's eq. 14) only the
// shift along the surface is kept, and none where a particle is nearly alone.
#include <algorithm>
#include <cmath>

#include "simulation/simulation.hpp"
#include "simulation/simulation_detail.hpp"

namespace cmd::sph {

void Simulation::concentration_gradient() {
    const std::size_t n = parts_.n_local;
    const ParticleSet& P = parts_;
    gcx_.assign(n, 0.0), gcy_.assign(n, 0.0), gcz_.assign(n, 0.0), divr_.assign(n, 0.0);
    const double s2 = support_ * support_;
    for (std::size_t i = 0; i < n; ++i) {
        if (P.kind[i] != kFluid) continue;
        double cx = 0, cy = 0, cz = 0, dv = 0;
        cells_.for_each_candidate(i, [&](std::size_t j) {
            if (j == i) return;
            const double dx = P.x[i] - P.x[j], dy = P.y[i] - P.y[j], dz = P.z[i] - P.z[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= s2) return;
            // grad_i C = sum V_j F r_ij; grad . r = -sum V_j F r^2 (positive).
            const double VF = P.mass[j] / P.rho[j] * hp_.kernel.F(std::sqrt(r2));
            cx += VF * dx, cy += VF * dy, cz += VF * dz;
            dv -= VF * r2;
        });
        gcx_[i] = cx, gcy_[i] = cy, gcz_[i] = cz, divr_[i] = dv;
    }
}

void Simulation::shift_particles() {
    const std::size_t n = parts_.n_local;
    const double h = hp_.kernel.h();
    const double D = cfg_.shifting * h * h;
    const int dim = cfg_.dimensions;
    // Lind et al. (2012): grad . r is dim in the bulk; below surface_level a
    // particle is at the free surface, below alone_level it has too few
    // neighbours to be shifted at all.
    const double surface_level = dim == 2 ? 1.5 : 2.5, alone_level = dim == 2 ? 1.0 : 1.5;
    const double cap = 0.1 * d0_;  // the most a particle is moved in one step
    for (std::size_t i = 0; i < n; ++i) {
        if (parts_.kind[i] != kFluid || divr_[i] < alone_level) continue;
        double sx = -D * gcx_[i], sy = -D * gcy_[i], sz = -D * gcz_[i];
        if (dim == 2) sy = 0;
        if (divr_[i] < surface_level) {
            // Only along the surface: remove the part along its normal, grad C / |grad C|.
            const double g2 = gcx_[i] * gcx_[i] + gcy_[i] * gcy_[i] + gcz_[i] * gcz_[i];
            if (g2 > 0) {
                const double dn = (sx * gcx_[i] + sy * gcy_[i] + sz * gcz_[i]) / g2;
                sx -= dn * gcx_[i], sy -= dn * gcy_[i], sz -= dn * gcz_[i];
            }
        }
        const double l = std::sqrt(sx * sx + sy * sy + sz * sz);
        if (l > cap) sx *= cap / l, sy *= cap / l, sz *= cap / l;
        parts_.x[i] += sx, parts_.y[i] += sy, parts_.z[i] += sz;
    }
}

}  // namespace cmd::sph
