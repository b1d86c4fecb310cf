#include "hazard/building_forces.hpp"

#include "scheme/hydro_iact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

std::vector<std::int32_t> building_ids(const ParticleSet& p, const Communicator& comm) {
    std::int64_t top = 0;
    for (std::size_t i = 0; i < p.n_local; ++i)
        if (p.kind[i] == kBoundary) top = std::max<std::int64_t>(top, p.group[i]);
    top = comm.max(top);
    // A dense presence vector summed over the ranks: building ids are small
    // (1 .. number of buildings of the CMD data).
    constexpr std::int64_t kMaxId = 50'000'000;
    if (top > kMaxId)
        throw Error("sph: hazard.forces: boundary group " + std::to_string(top) + " is above " +
                    std::to_string(kMaxId) + "; building ids are expected to be 1 .. number of buildings");
    std::vector<std::uint64_t> seen(static_cast<std::size_t>(top) + 1, 0);
    for (std::size_t i = 0; i < p.n_local; ++i)
        if (p.kind[i] == kBoundary && p.group[i] > 0) seen[static_cast<std::size_t>(p.group[i])] = 1;
    comm.sum(seen);
    std::vector<std::int32_t> ids;
    for (std::size_t g = 1; g < seen.size(); ++g)
        if (seen[g]) ids.push_back(static_cast<std::int32_t>(g));
    return ids;
}

std::vector<double> local_building_forces(const ParticleSet& P, const CellList& cells,
                                          const CubicSplineKernel& kernel, double support,
                                          const std::vector<std::int32_t>& ids) {
    std::vector<double> f(3 * ids.size(), 0.0);
    if (ids.empty()) return f;
    const double s2 = support * support;
    for (std::size_t i = 0; i < P.n_local; ++i) {
        if (P.kind[i] != kBoundary || P.group[i] <= 0) continue;
        const auto it = std::lower_bound(ids.begin(), ids.end(), P.group[i]);
        if (it == ids.end() || *it != P.group[i]) continue;
        const std::size_t b = static_cast<std::size_t>(it - ids.begin());
        const double xi = P.x[i], yi = P.y[i], zi = P.z[i];
        const PairInvariants inv_i = pair_invariants(P.rho[i], P.p[i]);
        double fx = 0, fy = 0, fz = 0;
        cells.for_each_candidate(i, [&](std::size_t j) {
            if (P.kind[j] != kFluid) return;
            const double dx = xi - P.x[j], dy = yi - P.y[j], dz = zi - P.z[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= s2) return;
            // The reaction of the pressure term on fluid particle j (Monaghan 1994 eq. 2.5):
            // m_i m_j (-(p_i/rho_i^2 + p_j/rho_j^2) F(r)) r_ij.
            const double s = P.mass[i] * P.mass[j] *
                             pressure_pair_factor(inv_i, pair_invariants(P.rho[j], P.p[j]), kernel.F(std::sqrt(r2)));
            fx += s * dx;
            fy += s * dy;
            fz += s * dz;
        });
        f[3 * b] += fx;
        f[3 * b + 1] += fy;
        f[3 * b + 2] += fz;
    }
    return f;
}

BuildingForces::BuildingForces(std::vector<std::int32_t> ids, std::vector<double> times,
                               std::vector<std::vector<double>> series, std::vector<Peak> peaks)
    : ids_(std::move(ids)), times_(std::move(times)), series_(std::move(series)), peak_(std::move(peaks)) {
    bool ok = peak_.size() == ids_.size() && series_.size() == times_.size();
    for (const auto& f : series_) ok = ok && f.size() == 3 * ids_.size();
    if (!ok)
        throw Error("building forces: a saved state of " + std::to_string(peak_.size()) + " peaks and " +
                    std::to_string(series_.size()) + " samples does not fit " + std::to_string(ids_.size()) +
                    " buildings and " + std::to_string(times_.size()) + " times");
}

void BuildingForces::add(double t, std::vector<double> f, const Communicator& comm) {
    comm.sum(f);
    for (std::size_t b = 0; b < ids_.size(); ++b) {
        const double fx = f[3 * b], fy = f[3 * b + 1], fz = f[3 * b + 2];
        const double h = std::hypot(fx, fy);
        Peak& k = peak_[b];
        if (times_.empty() || h > k.force) k = {h, t, fx, fy, fz, times_.empty() ? fz : k.max_up};
        k.max_up = std::max(k.max_up, fz);
    }
    times_.push_back(t);
    series_.push_back(std::move(f));
}

}  // namespace cmd::sph
