#pragma once
// Hazard maps of a run (issue 10): maximum inundation depth, maximum
// depth-averaged speed and arrival time on the cells of the elevation grid the
// particle model was made from, accumulated while the run goes.
//
// Each sample visits the LOCAL particles of a rank only (0 .. n_local) and
// combines the per-cell partial results over the ranks (a max of the water
// surface, a sum of velocities and counts), so the maps are the same on any
// number of ranks (the sums to rounding).
//
// Per cell, at one sample:
//   water surface  = highest fluid particle z + d0/2 in the cell (a particle
//                    stands for a d0 cube; splashes count);
//   ground surface = elevation (+ building_height where given) + d0/2 (the
//                    particles writer puts the top boundary layer at the grid's
//                    z + h, so the solid the water rests on is d0/2 higher);
//   depth          = water surface - ground surface, wet when > 0;
//   speed          = |mean horizontal velocity of the cell's fluid particles|
//                    (equal masses: the depth-averaged velocity), when wet.
// Over the run: max_depth and max_speed are the largest sampled values (0 in
// cells of the model that stayed dry), arrival_time the first sample time with
// depth > arrival_depth (nodata where never). Cells outside the model (no
// particle at the first sample) and cells without elevation are nodata.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cmdhub/grid.hpp"

#include "parallel/communicator.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

// The grid window the maps cover: the elevation grid's cells (same x0 + i dx
// lattice, same size) cropped to the model, and the ground surface per cell.
struct HazardGround {
    GridSpec spec;
    std::vector<double> surface;  // NaN where the elevation is nodata
};

// The window of `elevation` over the cells that the particles' x-y bounding
// box (over every rank, collective) touches; `building_height` (may be null,
// else the same spec) raises the ground to the roofs. Throws InputError when
// the model lies outside the grid.
HazardGround hazard_ground(const GridLayer& elevation, const GridLayer* building_height, double d0,
                           const ParticleSet& p, const Communicator& comm, const std::string& what);
// The ground over a given window of `elevation`'s lattice (a restart checks
// its saved ground with this); `window` must lie on the lattice, inside it.
HazardGround hazard_ground_window(const GridLayer& elevation, const GridLayer* building_height, double d0,
                                  const GridSpec& window);

class HazardMaps {
public:
    // `arrival_depth`: a cell has arrived when its depth exceeds this, m.
    HazardMaps(HazardGround ground, double d0, double arrival_depth);

    // One sample at time t (collective): the local particles, then the reductions.
    void sample(const ParticleSet& p, double t, const Communicator& comm);

    // What one rank's particles give, before the reduction: per cell the
    // highest fluid top (-inf: none), and (sum vx, sum vy, count) of its fluid
    // particles; `any` (boundary or fluid, 1/0) marks the cells of the model.
    struct Partial {
        std::vector<double> top, sums, any;
    };
    Partial accumulate(const ParticleSet& p) const;
    // Combines partials the way the reduction does (for tests: a model split
    // over "ranks" by hand must give the maps of the whole).
    static void combine(Partial& into, const Partial& other);
    // Updates the maps with a reduced partial at time t.
    void update(const Partial& reduced, double t);

    const GridSpec& spec() const { return g_.spec; }
    const HazardGround& ground() const { return g_; }
    std::size_t samples() const { return samples_; }
    // The three maps as CMD grid layers (max_depth m, max_speed m/s, arrival_time s).
    GridLayer max_depth() const;
    GridLayer max_speed() const;
    GridLayer arrival_time() const;
    // Summaries for the report.
    double peak_depth() const;
    double peak_speed() const;
    std::size_t wet_cells() const;    // cells that were wet at some sample
    std::size_t model_cells() const;  // cells of the model (not nodata)

    // What the maps have accumulated, as a checkpoint keeps it
    // (hazard_recorder.cpp), and back: restore() continues as if the samples
    // had been taken here. Throws Error when the sizes are not the grid's.
    struct Saved {
        std::size_t samples = 0;
        std::vector<double> max_depth, max_speed, arrival;  // arrival: NaN where not arrived
        std::vector<std::uint8_t> in_model;
    };
    Saved saved() const;
    void restore(const Saved& s);

private:
    HazardGround g_;
    double d0_, arrival_depth_;
    std::size_t samples_ = 0;
    std::vector<double> max_depth_, max_speed_, arrival_;
    std::vector<char> in_model_;
};

}  // namespace cmd::sph
