#include "boundary/wall_boundary.hpp"

#include "boundary/corrected_interpolation.hpp"

#include <algorithm>
#include <cmath>


#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

WallTreatment parse_wall_treatment(const std::string& text, const std::string& key) {
    if (text == "dynamic" || text == "dbc") return WallTreatment::Dynamic;
    if (text == "mdbc") return WallTreatment::Modified;
    if (text == "adami") return WallTreatment::Adami;
    throw OptionError("sph: " + key + ": unknown boundary treatment '" + text + "' (dynamic, mdbc, adami)");
}

const char* wall_treatment_name(WallTreatment t) {
    switch (t) {
    case WallTreatment::Modified: return "mdbc";
    case WallTreatment::Adami: return "adami";
    default: return "dynamic";
    }
}

WallBoundary::WallBoundary(WallTreatment t, bool no_suction, int dim, const TaitEquationOfState& eos,
                           const std::array<double, 3>& gravity, double d0, bool gradient)
    : t_(t), no_suction_(no_suction), gradient_(gradient), dim_(dim), d0_(d0), eos_(eos),
      g_(gravity) {}

void WallBoundary::assign(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const {
    counts_ = {};
    if (t_ == WallTreatment::Modified) assign_modified(p, cells, kernel);
    else if (t_ == WallTreatment::Adami) assign_adami(p, cells, kernel);
}

void WallBoundary::assign_modified(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const {
    const double rho0 = eos_.rho0;
    assigned_.assign(p.n_local, 0);
    auto run = [&](auto dim_tag) {
        constexpr int N = decltype(dim_tag)::value;
        for (std::size_t i = 0; i < p.n_local; ++i) {
            if (p.kind[i] == kFluid || !has_normal(p, i)) continue;
            const double nx = p.bnx[i], ny = p.bny[i], nz = p.bnz[i];
            const double gx = p.x[i] + 2 * nx, gy = p.y[i] + 2 * ny, gz = p.z[i] + 2 * nz;
            // The ghost node's density from the water around it (corrected_interpolation.hpp,
            // English et al. 2022 eq. 7-9): fluid particles, and an inflow's buffer particles
            // (the water behind an open side), never boundary particles. `hydro`: sum V W
            // (p_j + rho_j g . (x_b - x_j)), the water's pressures carried to x_b.
            CorrectedMoments<N, 1> M;
            double hydro = 0;
            gather_moments(
                M, gx, gy, gz, p, cells, kernel, [&](std::size_t j) { return p.kind[j] != kBoundary; },
                [&](std::size_t j, double V, double W, double* vf) {
                    vf[0] = p.mass[j];  // V rho
                    hydro += V * W * (p.p[j] + p.rho[j] * (g_[0] * (p.x[i] - p.x[j]) + g_[1] * (p.y[i] - p.y[j]) +
                                                           g_[2] * (p.z[i] - p.z[j])));
                });
            assigned_[i] = 1;
            double rho = rho0;
            if (M.n == 0) {
                ++counts_.dry;
            } else if (M.shepard() < 0.1) {
                // A ghost node at the edge of the water (kernel sum below 0.1):
                // the fluid's pressures carried hydrostatically to the particle
                // and averaged with the ghost's weights, never below 0 (a few
                // drops do not pull on a wall).
                rho = eos_.density(std::max(0.0, hydro / M.shepard()));
                ++counts_.shepard;
            } else {
                const auto s = solve_first_order(M, d0_);  // rho_g, grad rho_g
                if (!s) {
                    // Too few fluid neighbours to fit a gradient: the hydrostatic
                    // Shepard mean at the particle (Adami et al. 2012's form).
                    rho = eos_.density(std::max(hydro / M.shepard(), -0.999 * eos_.B()));
                    ++counts_.shepard;
                } else if (gradient_) {
                    // rho_b = rho_g + grad rho_g . (x_b - x_g), x_b - x_g = -2 n (English et al. 2022 eq. 10).
                    if constexpr (N == 4) rho = (*s)(0) - 2 * ((*s)(1) * nx + (*s)(2) * ny + (*s)(3) * nz);
                    else rho = (*s)(0) - 2 * ((*s)(1) * nx + (*s)(2) * nz);
                    ++counts_.corrected;
                } else {
                    rho = (*s)(0);
                    ++counts_.corrected;
                    // The ghost's pressure carried to the particle hydrostatically,
                    // p_b = p_g + rho0 g . (x_b - x_g) (DualSPHysics 5.4's mDBC
                    // "pressure cloning"): robust where the fluid's density
                    // gradient is noise.
                    const double pb = eos_.pressure(rho) - 2 * rho0 * (g_[0] * nx + g_[1] * ny + g_[2] * nz);
                    rho = eos_.density(std::max(pb, -0.999 * eos_.B()));
                }
            }
            if (no_suction_) rho = std::max(rho, rho0);
            p.rho[i] = rho;
            p.p[i] = eos_.pressure(rho);
        }
    };
    if (dim_ == 2) run(std::integral_constant<int, 3>{});
    else run(std::integral_constant<int, 4>{});
}

void WallBoundary::assign_adami(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const {
    const double s2 = kernel.support() * kernel.support();
    for (std::size_t i = 0; i < p.n_local; ++i) {
        if (p.kind[i] == kFluid) continue;
        double sw = 0, spw = 0, sg = 0;
        cells.for_each_candidate(i, [&](std::size_t j) {
            if (p.kind[j] != kFluid) return;
            const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= s2) return;
            const double W = kernel.W(std::sqrt(r2));
            sw += W;
            spw += p.p[j] * W;
            sg += p.rho[j] * (g_[0] * dx + g_[1] * dy + g_[2] * dz) * W;  // g . r_wf rho_f W
        });
        double pw = 0;
        if (sw > 0) {
            pw = (spw + sg) / sw;
            ++counts_.corrected;
        } else {
            ++counts_.dry;
        }
        double rho = eos_.density(std::max(pw, -0.999 * eos_.B()));
        if (no_suction_) rho = std::max(rho, eos_.rho0);
        p.rho[i] = rho;
        p.p[i] = eos_.pressure(rho);
    }
}

}  // namespace cmd::sph
