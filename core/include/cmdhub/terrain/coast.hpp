#pragma once
// Where the elevation grid comes from (issue 18 item 7, "no invented sea
// floor"): the grid layer `elevation_source` (cmd_schema/layers.md) and the
// sea side of a coastline.
#include <vector>

#include "cmdhub/grid.hpp"
#include "cmdhub/shape.hpp"
#include "cmdhub/terrain/elevation_grid.hpp"

namespace cmd::terrain {

// The codes of the `elevation_source` layer (floats used as codes, units "1").
enum class ElevationSource : int {
    NoData = 0,        // no value
    FromData = 1,      // measured, or interpolated between samples
    Extrapolated = 2,  // beyond the data: no sample nearby (elevation_source_grid's rule)
    Sea = 3,           // sea or water whose level is known but not its depth: elevation = still-water level
    Bathymetry = 4,    // sea or lake bed from a bathymetry source
};

// Samples along a coastline (its vertices densified to `spacing`) at the
// still-water level z: the shore is where the ground meets the water.
Samples coastline_samples(const ShapeLayer& coastline, double spacing, double still_water_level);

// The cells on the sea side of the coastline (1) and the others (0). The
// coastline is drawn into the grid (every cell a segment passes through) and
// splits it into regions connected through cell sides; a region is sea when
// it touches the edge of the grid and holds none of `land` (the samples with
// z other than the coastline's, and any other land marks such as building
// vertices). The direction in which a DM coastline is digitised is not used:
// DM-FORMAT.md has found no convention for it. A region enclosed by coastline
// (an island without contours) is land. The coastline's own cells are land.
// `regions_sea` and `regions` (if given) receive the counts.
std::vector<unsigned char> sea_mask(const ShapeLayer& coastline, const Samples& land, const GridSpec& spec,
                                    std::size_t* regions_sea = nullptr, std::size_t* regions = nullptr);

// The `elevation_source` layer of a grid made from `s`: Sea where `sea` (may
// be null) is 1; FromData where a sample lies within 2 cells (the cells the
// spline fits to them), or where along one of the four directions E-W, N-S,
// NE-SW, NW-SE samples lie on both sides within `reach` metres (interpolated
// between them); Extrapolated elsewhere.
GridLayer elevation_source_grid(const Samples& s, const GridSpec& spec, const std::vector<unsigned char>* sea,
                                double reach = 200.0);

struct SourceCounts {
    std::size_t no_data = 0, from_data = 0, extrapolated = 0, sea = 0, bathymetry = 0;
};
SourceCounts count_sources(const GridLayer& elevation_source);

}  // namespace cmd::terrain
