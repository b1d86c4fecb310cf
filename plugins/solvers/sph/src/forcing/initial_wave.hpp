#pragma once
// Initial waves (issue 17): a fluid region whose free surface at t = 0 is
// L + eta0(x, y) (L its still-water level) instead of flat, with an initial
// velocity: the solitary wave of the NTHMP benchmarks (Synolakis 1987:
// eta0 = H sech^2(k (x - X1)), u = -eta0 sqrt(g / d)), or eta0 from a grid
// layer of a CMD file (bilinear between cell centres).
//
// The particles keep the model's lattice and mass: each water column gets
// n whole particles on top (or loses -n from its top) where n dithers the
// surface along the lattice axis nearest the wave's direction, n = floor(C(x
// + d0/2)) - floor(C(x - d0/2)) with C the running integral of eta0 in
// particles (C = int eta0 dx / d0^2): the volume added is int eta0 within one
// particle per row of columns, however small eta0 is next to d0. The
// hydrostatic start then takes the smooth surface L + eta0 (Simulation).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cmdhub/grid.hpp"
#include "cmdhub/particle_file.hpp"

#include "forcing/forcing_config.hpp"
#include "forcing/inflow.hpp"

namespace cmd::sph {

class InitialWave {
public:
    // Reads the grid file (shape = grid). Throws InputError naming it.
    InitialWave(const InitialWaveConfig& cfg, const ForcingContext& ctx);
    // eta0 at (x, y), m above the still level.
    double eta(double x, double y) const;
    // Adds and removes the region's particles of this rank's share (any share:
    // every particle decides from its own position). Collective. New
    // particles get ids from `next_id` on (rank-independent: id = next_id +
    // parent id * K + k); next_id is advanced past them all.
    void apply(ParticleData& m, std::uint64_t& next_id);
    std::int32_t region() const { return cfg_.region; }
    double still_level() const { return still_level_; }
    // The velocity of the region's water at (x, y).
    void velocity(double x, double y, double& vx, double& vy, double& vz) const;
    std::string describe() const;

private:
    // Running integral of eta0 along the dithering axis up to coordinate `u`,
    // at cross position `w` (m^2).
    double running_integral(double u, double w) const;
    double depth_at(double x, double y) const;
    double sample(const GridLayer& g, double x, double y) const;

    InitialWaveConfig cfg_;
    ForcingContext ctx_;
    std::optional<GridLayer> eta_grid_, ground_grid_;
    int axis_ = 0;  // the dithering axis: 0 x, 1 y
    double still_level_ = 0;
    mutable std::map<long long, std::vector<double>> rows_;  // grid shape: C at lattice edges, per cross row
    mutable double edge0_ = 0;
    // What apply() did (for describe()).
    std::uint64_t added_ = 0, removed_ = 0;
    double volume_made_ = 0, volume_asked_ = 0;
};

}  // namespace cmd::sph
