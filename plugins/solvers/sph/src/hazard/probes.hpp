#pragma once
// Gauges ([probes], SPEC 14): water depth and depth-mean velocity at points
// of the x-y plane, as a tsunami gauge records them.
#include <filesystem>
#include <string>
#include <vector>

#include "parallel/communicator.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

struct Probe {
    double x, y;
    std::string name;  // from a 'name,x,y' line; else its 0-based number in the file
};

// Reads 'name,x,y' lines, or 'x,y' (also 'x y') lines (the older form, named
// by their number 0, 1, ...); blank lines, # comments and a first line
// 'name,x,y' (a CSV header) are skipped. Names must be unique and free of
// commas and quotes. Throws InputError naming the file and line.
std::vector<Probe> read_probes(const std::filesystem::path& file);

struct ProbeSample {
    double depth = 0;            // m; 0 when no fluid is over the point
    double vx = 0, vy = 0, vz = 0;  // mean over the fluid particles of the column
};

// The column is every particle within `radius` of (x, y) horizontally. Depth:
// from the top of the highest boundary particle under the column's lowest
// fluid particle (or the fluid's bottom when there is none) to the top of its
// highest fluid particle, each particle d0 tall.
ProbeSample sample_probe(const ParticleSet& p, const Probe& at, double radius, double d0);

// The same for every probe over the LOCAL particles of every rank, combined
// with the communicator (collective; every rank gets the result), so it does
// not depend on how the particles are split over the ranks.
std::vector<ProbeSample> sample_probes(const ParticleSet& p, const std::vector<Probe>& at, double radius,
                                       double d0, const Communicator& comm);

}  // namespace cmd::sph
