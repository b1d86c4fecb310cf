#pragma once
// 2D transects (issue 17 item 4): an x-z particle model along a line of the
// elevation grid, for flume benchmarks and cross-shore studies at a fraction
// of the 3D cost. The model's x is the distance s along the line from its
// first point, its y is 0, and the sph solver runs it with
// sph.dimensions = 2 from the same CMD files and case keys as a 3D model.
//
// The line is sampled every d0 from its first point (column centres at
// s = (i + 1/2) d0): the ground elevation bilinearly, building height, id and
// elevation_source from the nearest cell, as make_model_grid resamples them
// (particle_city_model.hpp), into a ModelGrid of one row, so that the
// boundary and fluid samplers make it as they make a 3D model. Fluid regions
// (fluid-box, fluid-depth) are given in map coordinates as for a 3D model:
// a column is in a box when its point on the line is. The boundary normals
// are those of the 3D convention in the x-z plane (transect_normals).
#include <string>
#include <vector>

#include "cmdhub/dataset.hpp"
#include "particle_city_model.hpp"

namespace cmd::particles {

struct Transect {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // from (x0, y0) to (x1, y1), map coordinates, m
    double length() const;
    // The map point at distance s along the line.
    double x_at(double s) const;
    double y_at(double s) const;
    // "x0,y0,x1,y1" (4 numbers); throws OptionError naming `option`.
    static Transect parse(const std::vector<double>& v, const std::string& option);
};

// The ModelGrid of the transect: spec x0 = 0, y0 = -d0/2, dx = dy = d0, one
// row of floor(length / d0) columns. Throws InputError for a missing grid,
// nodata or NaN on the line, a line the grids do not cover; OptionError for a
// bad d0 or a line shorter than d0.
ModelGrid make_transect_grid(const Dataset& data, double d0, const Transect& t);

// The fluid regions of map coordinates as regions of the transect's: the
// part of the line inside each box, as an interval of s (a region the line
// misses keeps an empty box, which FluidParticleSampler then reports).
std::vector<FluidRegion> transect_regions(const std::vector<FluidRegion>& regions, const Transect& t, double d0);

// The normals of the boundary particles of a transect model (kind 1, y = 0)
// in the x-z plane: the vector to the nearest point of the fluid side of the
// solid, the union of the columns' rectangles |x - x_c| <= d0/2, z <= Z_c
// continued beyond the ends by ModelGrid::beyond, with the ties of
// boundary_normals (largest z component, then smallest x). Overwrites
// p.normal_* of the boundary particles.
void transect_normals(const ModelGrid& g, ParticleData& p);

// The transect's ground as a CMD grid of one row (elevation, building_height
// on the model's columns, crs 0: the model's own x-z plane), for the solver's
// hazard.grid: its maps, gauges and run-up then lie along the transect.
Dataset transect_grid_dataset(const ModelGrid& g, const Transect& t, int crs_epsg);

}  // namespace cmd::particles
