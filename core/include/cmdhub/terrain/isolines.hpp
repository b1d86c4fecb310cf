#pragma once
// Iso-lines of a function sampled on a lattice (marching squares), joined into
// polylines. Used to make contour maps of analytic terrains with known truth
// (tests, benchmarks, synthetic sheets).
#include <functional>
#include <vector>

#include "cmdhub/shape.hpp"

namespace cmd::terrain {

// Samples f at lattice nodes x0 + i h, y0 + j h (i < nx, j < ny) and traces
// the level f = level. Each polyline is open, or closed (last node == first).
// Saddles are resolved by the cell-centre mean, the same way for every level,
// so lines of different levels never cross.
std::vector<Ring> trace_isolines(const std::function<double(double, double)>& f, double x0, double y0,
                                 double h, std::size_t nx, std::size_t ny, double level);

}  // namespace cmd::terrain
