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
    // Splashes (issue 16 item 5): a fluid particle whose density left the band
    // around rho0, or that is beyond a closed side of the domain box without
    // neighbours (it felt none in the last evaluation: its rates are gravity
    // and the body force alone), is removed and counted rather than stopping
    // the run. Water with neighbours beyond a closed side (a set-up that lets
    // it fall out) and a non-finite state stay faults (check_faults).
    const double rho_lo = cfg_.rho0 * (1 - cfg_.splash_density_band), rho_hi = cfg_.rho0 * (1 + cfg_.splash_density_band);
    const bool rates = ax_.size() >= n && drho_.size() >= n;
    for (std::size_t i = 0; i < n; ++i) {
        if (parts_.kind[i] != kFluid || !std::isfinite(parts_.x[i]) || !std::isfinite(parts_.y[i]) ||
            !std::isfinite(parts_.z[i]) || !std::isfinite(parts_.rho[i]))
            continue;
        bool out = !(parts_.rho[i] >= rho_lo && parts_.rho[i] <= rho_hi);
        const double c[3] = {parts_.x[i], parts_.y[i], parts_.z[i]};
        bool beyond = false;
        for (int a = 0; a < 3; ++a)
            beyond |= !periodic_[a] && ((c[a] < lo_[a] && !open_[2 * a]) || (c[a] > hi_[a] && !open_[2 * a + 1]));
        if (!out && beyond && rates)
            out = drho_[i] == 0 && ax_[i] == g_[0] + body_[0] && ay_[i] == g_[1] + body_[1] && az_[i] == g_[2] + body_[2];
        if (!out) continue;
        if (keep.empty()) keep.assign(n, 1);
        keep[i] = 0;
        ++removed_splash_;
    }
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
