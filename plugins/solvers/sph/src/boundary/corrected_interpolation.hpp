#pragma once
// The first-order corrected SPH interpolation at a point from the particles
// around it (English et al. 2022, Comp. Part. Mech. 9, eq. 7-9, after Liu &
// Liu 2006): with d = x_g - x_j, V_j = m_j / rho_j and grad W = F d, a field
// f is fitted as f_j = f_g + grad f_g . (x_j - x_g), weighted by V W and
// V grad W:
//   [ sum V W      -sum V W d^T     ] [ f_g      ]   [ sum V f W   ]
//   [ sum V F d    -sum V F d d^T   ] [ grad f_g ] = [ sum V f F d ].
// 2D models use the x and z components (N = 3), 3D models all three (N = 4);
// K fields share the matrix. Two users: the modified dynamic boundary's ghost
// nodes (wall_boundary.cpp, the density behind a wall) and the inflow
// buffers' ghost nodes (forcing/inflow.cpp, the density of the water behind
// an open side; Tafuni et al. 2018).
#include <cmath>
#include <cstddef>
#include <optional>

#include <Eigen/Dense>

#include "neighbours/cell_list.hpp"
#include "scheme/cubic_spline_kernel.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

template <int N, int K>
struct CorrectedMoments {
    Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Matrix<double, N, K> b = Eigen::Matrix<double, N, K>::Zero();
    int n = 0;  // particles taken
    // The kernel sum sum V W (the Shepard denominator; about 1 inside the fluid).
    double shepard() const { return A(0, 0); }
};

// Adds every particle j within the kernel support of (gx, gy, gz) that
// accept(j) takes: values(j, V, W, vf) writes V_j f_k(j) into vf[0 .. K)
// (for the density V rho = m, exactly) and may keep sums of its own.
template <int N, int K, class Accept, class Values>
void gather_moments(CorrectedMoments<N, K>& M, double gx, double gy, double gz, const ParticleSet& p,
                    const CellList& cells, const CubicSplineKernel& kernel, Accept&& accept, Values&& values) {
    const double s2 = kernel.support() * kernel.support();
    cells.for_each_candidate_at(gx, gy, gz, [&](std::size_t j) {
        if (!accept(j)) return;
        const double dx = gx - p.x[j], dy = gy - p.y[j], dz = gz - p.z[j];
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= s2) return;
        double F, W;
        kernel.F_W(std::sqrt(r2), F, W);
        const double V = p.mass[j] / p.rho[j];
        double vf[K];
        values(j, V, W, vf);
        Eigen::Matrix<double, N - 1, 1> d;
        if constexpr (N == 4) d << dx, dy, dz;
        else d << dx, dz;
        M.A(0, 0) += V * W;
        M.A.block(0, 1, 1, N - 1) -= V * W * d.transpose();
        M.A.block(1, 0, N - 1, 1) += V * F * d;
        M.A.block(1, 1, N - 1, N - 1) -= V * F * d * d.transpose();
        for (int k = 0; k < K; ++k) {
            M.b(0, k) += vf[k] * W;
            M.b.block(1, k, N - 1, 1) += vf[k] * F * d;
        }
        ++M.n;
    });
}

// [f_g; grad f_g] for each field when the system is well conditioned:
// |det A| >= 1e-3 and the scaled condition number d0^2 ||A||_inf ||A^-1||_inf
// <= 50 (DualSPHysics 5.4's test: a point with particles on one side only
// gives a gradient the data do not determine). Otherwise nothing, and the
// caller falls back to the Shepard value b(0) / A(0, 0) or its own.
template <int N, int K>
std::optional<Eigen::Matrix<double, N, K>> solve_first_order(const CorrectedMoments<N, K>& M, double d0) {
    if (std::abs(M.A.determinant()) < 1e-3) return std::nullopt;
    const Eigen::Matrix<double, N, N> inv = M.A.inverse();
    const double cond = d0 * d0 * M.A.cwiseAbs().rowwise().sum().maxCoeff() * inv.cwiseAbs().rowwise().sum().maxCoeff();
    if (cond > 50) return std::nullopt;
    return Eigen::Matrix<double, N, K>(inv * M.b);
}

}  // namespace cmd::sph
