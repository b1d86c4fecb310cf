// The domain's sides (periodic wrap, open sides that remove and count what
// leaves), the fault checks, and reordering by cell.
#include <cmath>
#include <sstream>

#include "simulation/simulation.hpp"
#include "simulation/simulation_detail.hpp"

namespace cmd::sph {

using detail::fmt;
using detail::kAxis;
using detail::kSide;

void Simulation::wrap_and_remove() {
    const std::size_t n = parts_.n_local;
    std::vector<std::uint8_t> keep;
    std::vector<double>* c[3] = {&parts_.x, &parts_.y, &parts_.z};
    for (int a = 0; a < 3; ++a) {
        auto& v = *c[a];
        const double L = hi_[a] - lo_[a];
        if (periodic_[a]) {
            for (std::size_t i = 0; i < n; ++i) {
                if (v[i] < lo_[a]) v[i] += L;
                else if (v[i] >= hi_[a]) v[i] -= L;
            }
            continue;
        }
        for (int s = 0; s < 2; ++s) {
            if (!open_[2 * a + s]) continue;
            for (std::size_t i = 0; i < n; ++i) {
                const bool out = s == 0 ? v[i] < lo_[a] : v[i] > hi_[a];
                if (!out) continue;
                if (keep.empty()) keep.assign(n, 1);
                if (keep[i]) {
                    keep[i] = 0;
                    (parts_.kind[i] == kFluid ? removed_fluid_ : removed_boundary_) += 1;
                }
            }
        }
    }
    if (!keep.empty()) parts_.compact_local(keep);
}

std::string Simulation::fault_text(std::size_t i, const std::string& what) const {
    std::ostringstream o;
    o.precision(6);
    o << "sph: step " << step_ << " (t = " << time_ << " s): "
      << (parts_.kind[i] == kFluid ? "fluid" : "boundary") << " particle id " << parts_.id[i]
      << " at (" << parts_.x[i] << ", " << parts_.y[i] << ", " << parts_.z[i] << "): " << what;
    return o.str();
}

void Simulation::check_faults() const {
    const std::string first = comm_.first_error(local_fault());
    if (!first.empty()) throw SolverFault(first);
}

std::string Simulation::local_fault() const {
    const ParticleSet& P = parts_;
    for (std::size_t i = 0; i < P.n_local; ++i) {
        if (!std::isfinite(P.x[i]) || !std::isfinite(P.y[i]) || !std::isfinite(P.z[i]))
            return fault_text(i, "position is not finite");
        if (!std::isfinite(P.vx[i]) || !std::isfinite(P.vy[i]) || !std::isfinite(P.vz[i]))
            return fault_text(i, "velocity is not finite");
        if (!std::isfinite(P.rho[i]) || !(P.rho[i] > 0))
            return fault_text(i, "density " + fmt(P.rho[i]) + " is not positive and finite");
        const double c[3] = {P.x[i], P.y[i], P.z[i]};
        for (int a = 0; a < 3; ++a) {
            if (periodic_[a]) continue;
            if ((c[a] < lo_[a] && !open_[2 * a]) || (c[a] > hi_[a] && !open_[2 * a + 1]))
                return fault_text(i, std::string("left the closed domain through side ") +
                                         kSide[2 * a + (c[a] > hi_[a])] + " (domain " + fmt(lo_[a]) + " .. " +
                                         fmt(hi_[a]) + " m along " + kAxis[a] +
                                         "; make that side open with domain.open, or widen domain.min/max)");
        }
    }
    return {};
}

void Simulation::reorder_by_cell() {
    parts_.clear_ghosts();
    CellList cl;
    cl.build(parts_.x.data(), parts_.y.data(), parts_.z.data(), parts_.n_local, pair_cell_size(), support_);
    std::vector<std::size_t> order(cl.sorted().begin(), cl.sorted().end());
    parts_.permute_local(order);
}

}  // namespace cmd::sph
