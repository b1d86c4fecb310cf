#pragma once
// How boundary particles (ground, walls, buildings) get their pressure, and
// so what load the water puts on them (sph.boundary):
// - dynamic (Crespo et al. 2007, the paper's): a boundary particle's density
//   follows the continuity equation like a fluid particle's; simple and
//   robust, but the wall carries the pressure through its own compression,
//   a gap opens between water and wall, and wall pressures under impacts are
//   acoustic spikes (README, "Boundaries").
// - mdbc, the modified dynamic boundary condition (English et al. 2022,
//   Comp. Part. Mech. 9:1-15): a boundary particle takes the density of its
//   ghost node, its mirror image through the wall surface at x + 2 n (n the
//   particle file's normal), interpolated from the fluid alone with the
//   first-order correction (a 4 x 4 moment matrix in 3D, 3 x 3 in 2D), and
//   extrapolated back to the particle along the density gradient:
//   rho_b = rho_g + grad rho_g . (x_b - x_g). When the matrix is near
//   singular (|det| < 1e-3) the ghost's Shepard value is used, and rho0 when
//   no fluid is near.
// - adami (Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057, eq. 27): a
//   boundary particle's pressure is the kernel mean of its fluid neighbours'
//   plus the hydrostatic difference, p_w = [sum p_f W + g . sum rho_f r_wf W]
//   / sum W, its density from the inverse equation of state; needs no normals.
// With no_suction a boundary particle's density is at least rho0: a wall
// pushes water but cannot pull it (it holds no water up as it drains).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "neighbours/cell_list.hpp"
#include "scheme/cubic_spline_kernel.hpp"
#include "scheme/equation_of_state.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

enum class WallTreatment { Dynamic, Modified, Adami };

// "dynamic", "mdbc", "adami"; throws OptionError naming `key` otherwise.
WallTreatment parse_wall_treatment(const std::string& text, const std::string& key);
const char* wall_treatment_name(WallTreatment t);

class WallBoundary {
public:
    WallBoundary() = default;
    // `gradient`: extrapolate from the ghost node to the particle along the
    // fluid's density gradient (English et al. 2022); otherwise
    // hydrostatically along the normal.
    WallBoundary(WallTreatment t, bool no_suction, int dim, const TaitEquationOfState& eos,
                 const std::array<double, 3>& gravity, double d0, bool gradient);

    WallTreatment treatment() const { return t_; }
    // Whether boundary particle i's density is assigned here (not integrated):
    // every boundary particle with adami, those with a normal with mdbc.
    bool assigns(const ParticleSet& p, std::size_t i) const {
        if (t_ == WallTreatment::Dynamic || p.kind[i] == 0) return false;
        if (t_ == WallTreatment::Adami) return true;
        return i < assigned_.size() ? assigned_[i] != 0 : has_normal(p, i);
    }
    static bool has_normal(const ParticleSet& p, std::size_t i) {
        return p.bnx[i] != 0.0f || p.bny[i] != 0.0f || p.bnz[i] != 0.0f;
    }
    // Sets density and pressure of the local boundary particles it assigns,
    // from the fluid particles (local and ghosts) that `cells` holds within
    // the kernel support (of the ghost node with mdbc, of the particle with
    // adami).
    void assign(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const;

    // How often each case occurred in the last assign() (for the tests).
    struct Counts {
        std::size_t corrected = 0, shepard = 0, dry = 0;
    };
    const Counts& counts() const { return counts_; }

private:
    void assign_modified(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const;
    void assign_adami(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const;

    WallTreatment t_ = WallTreatment::Dynamic;
    bool no_suction_ = false, gradient_ = false;
    int dim_ = 3;
    double d0_ = 1;
    mutable std::vector<std::uint8_t> assigned_;  // mdbc: per local particle, this evaluation
    TaitEquationOfState eos_;
    std::array<double, 3> g_{0, 0, 0};
    mutable Counts counts_;
};

}  // namespace cmd::sph
