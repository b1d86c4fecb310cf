#pragma once
// Hydrodynamic force on each building (issue 10): the sum over the building's
// boundary particles (kind boundary, group = building_id > 0; group 0 is the
// ground) of the pressure force from their fluid neighbours, the reaction to
// the symmetric pressure term the fluid feels (Monaghan 1994 eq. 2.5):
//
//   F_i = - sum_j m_i m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij,
//   grad_i W_ij = F(r) r_ij,  r_ij = x_i - x_j  (hydro_iact.hpp).
//
// It points away from the water, i.e. the water pushes the building. Viscous
// stresses are left out (nu = 1e-6 m^2/s makes them negligible against the
// pressure in a tsunami). In a 2D model (sph.dimensions = 2, masses rho0 d0^2)
// it is a force per metre of width, N/m.
//
// Over the ranks: each rank sums over its LOCAL boundary particles, with fluid
// neighbours among locals and ghosts (valid after
// Simulation::refresh_neighbours()), and the per-building sums are added over
// the ranks; every pair is counted once, by the rank that owns the boundary
// particle.
#include <cstdint>
#include <vector>

#include "neighbours/cell_list.hpp"
#include "scheme/cubic_spline_kernel.hpp"
#include "parallel/communicator.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

// The building ids (boundary groups > 0) that have particles on any rank,
// ascending (collective).
std::vector<std::int32_t> building_ids(const ParticleSet& p, const Communicator& comm);

// This rank's share of the force on each building of `ids` (ascending), as
// fx, fy, fz per building (3 ids.size() values), N. `cells` must index the
// particles of `p` (locals and ghosts) with cells of at least `support`.
std::vector<double> local_building_forces(const ParticleSet& p, const CellList& cells,
                                          const CubicSplineKernel& kernel, double support,
                                          const std::vector<std::int32_t>& ids);

// The force time series and each building's largest horizontal force.
class BuildingForces {
public:
    struct Peak {
        double force = 0;  // largest |(fx, fy)| over the samples, N
        double time = 0;   // when
        double fx = 0, fy = 0, fz = 0;  // the force then
        double max_up = 0;  // largest fz (uplift), N
    };

    explicit BuildingForces(std::vector<std::int32_t> ids) : ids_(std::move(ids)), peak_(ids_.size()) {}
    // Continues a series and its peaks as a checkpoint kept them (the
    // accessors below of the recorder that wrote it). Throws Error when the
    // sizes do not fit together.
    BuildingForces(std::vector<std::int32_t> ids, std::vector<double> times, std::vector<std::vector<double>> series,
                   std::vector<Peak> peaks);

    // Adds one sample: `local` from local_building_forces, summed over the ranks here (collective).
    void add(double t, std::vector<double> local, const Communicator& comm);
    const std::vector<std::int32_t>& ids() const { return ids_; }
    const std::vector<double>& times() const { return times_; }
    // Sample s: 3 ids().size() values fx, fy, fz per building.
    const std::vector<std::vector<double>>& series() const { return series_; }
    const std::vector<Peak>& peaks() const { return peak_; }

private:
    std::vector<std::int32_t> ids_;
    std::vector<double> times_;
    std::vector<std::vector<double>> series_;
    std::vector<Peak> peak_;
};

}  // namespace cmd::sph
