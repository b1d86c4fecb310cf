#pragma once
// Several sources, one model (issue 18): terrain from one reader, bathymetry
// from another, buildings from a third, combined once, here, never in a
// reader. cmdconvert calls merge_sources() when it is given several
// `--from READER --input ...` groups; the result is a Dataset whose
// `elevation`, `elevation_source`, `building_height` and `building_id` grids
// the particles writer takes as it takes the DM reader's.
//
// Which layer wins where
// ----------------------
// * CRS: every source must be in the same one (give the readers one --crs);
//   a source without a CRS is refused.
// * The model grid: the first source's `elevation` grid (its cells, extent
//   and spacing), unless MergeOptions names a spacing and/or an extent
//   (then: cells of that spacing on multiples of it, over the given extent
//   or the union of every source's elevation grid).
// * Elevation, per cell, from the `elevation_source` code each source gives
//   it (cmd_schema/layers.md; a source without that layer counts as 1 where
//   its elevation has data, 0 elsewhere). Grids of other cells are resampled
//   onto the model's: the code from the source cell that holds the centre,
//   the value bilinear between the source cells around it that have data.
//   A cell takes the source of the highest rank,
//       1 (from data, land or measured) > 4 (bathymetry) > 3 (water level
//       known, depth not) > 2 (extrapolated) > 0 (no data),
//   and among sources of equal rank the one given first. So a terrain
//   source's measured cells win over anything else; a bathymetry source
//   fills the cells whose code is 0, 2 or 3 (the sea and lake surface of a
//   GSI DEM, its no-data cells, anything a gridder extrapolated) and nothing
//   measured on land; water levels (3) fill only no-data and extrapolated
//   cells. The report counts, for each source, the cells it took and what
//   they had before, and warns about the cells left at 0, 2 or 3 and about
//   bathymetry that lies above the water level it replaced.
// * Buildings: the `buildings` layers of every source, one layer; each
//   feature gets a new `building_id` (1, 2, ... in source order; the old one
//   in `source_building_id`) and `source` (the source's label). Where two
//   footprints of different sources overlap (an interior point of one lies
//   inside the other) only one is kept: the one with a `height` from its
//   data, else the one given first (so GSI outlines without heights give way
//   to PLATEAU buildings with measured ones, whatever the order).
// * Building grids: made once, from the merged buildings, on the model's
//   cells (terrain::BuildingGridder: height from `height`, else `floors` x
//   floor height, else the type table); any source's own building grids are
//   dropped.
// * Other layers: shape layers of one name and geometry are concatenated
//   (each feature with `source`); grid layers other than the four above come
//   from the first source that has them; a later one of the same name (or a
//   shape layer of the same name but another geometry) is kept as
//   `<name>_<n>` (n: the source's number, from 1) and reported.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/terrain/building_grid.hpp"

namespace cmd {

// The `elevation_source` grid layer: where each elevation cell comes from
// (cmd_schema/layers.md). Stored as float codes (units "1").
namespace elevation_source {
constexpr const char* kLayer = "elevation_source";
constexpr int NoData = 0;        // no elevation
constexpr int Data = 1;          // measured, or interpolated between samples
constexpr int Extrapolated = 2;  // beyond the data, no sample nearby
constexpr int WaterLevel = 3;    // sea or water whose still level is known, not its depth
constexpr int Bathymetry = 4;    // sea or lake bed from a bathymetry source
// The merge rank of a code (higher wins); unknown codes rank as no data.
int rank(int code);
const char* name(int code);  // "no_data", "data", "extrapolated", "water_level", "bathymetry"
}  // namespace elevation_source

// Resampling of a grid onto other cells of the same CRS. Nearest: the value
// of the source cell that holds the target cell's centre. Bilinear: between
// the centres of the (up to) four source cells around it, weights renormalised
// over those with data; nodata where the holding cell has none or the centre
// lies outside the source grid. A target grid equal to the source's is an
// exact copy.
enum class Resampling { Nearest, Bilinear };
GridLayer resample(const GridLayer& src, const GridSpec& dst, Resampling how);

// Bilinear interpolation at (fx, fy) in cell units of an nx x ny lattice
// whose cell (i, j) spans [i, i + 1) x [j, j + 1) and holds value(i, j) at
// its centre: weights renormalised over the (up to) four cells around for
// which has(i, j) (called only within the lattice); nullopt when none has.
// The one rule resample() and the readers that grid samples share.
template <class Has, class Value>
std::optional<double> bilinear_renormalised(double fx, double fy, long nx, long ny, const Has& has, const Value& value) {
    const double u = fx - 0.5, v = fy - 0.5;
    const long i0 = static_cast<long>(std::floor(u)), j0 = static_cast<long>(std::floor(v));
    const double a = u - static_cast<double>(i0), b = v - static_cast<double>(j0);
    double sw = 0, sv = 0;
    for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
            const long i = i0 + di, j = j0 + dj;
            const double w = (di ? a : 1 - a) * (dj ? b : 1 - b);
            if (w <= 0 || i < 0 || j < 0 || i >= nx || j >= ny || !has(i, j)) continue;
            sw += w;
            sv += w * static_cast<double>(value(i, j));
        }
    if (!(sw > 0)) return std::nullopt;
    return sv / sw;
}

// Cells of `spacing` on multiples of it (so that grids of several sources at
// one spacing line up cell for cell): `inside` the largest such grid within
// [xmin, xmax] x [ymin, ymax], else the smallest covering it. Throws
// OptionError for spacing <= 0 and InputError when nothing fits.
GridSpec aligned_grid_spec(double xmin, double ymin, double xmax, double ymax, double spacing, bool inside);

// The codes of `ds`'s elevation grid: its elevation_source layer if it has
// one on the same cells, else Data where elevation has a value, NoData where not.
GridLayer elevation_codes(const Dataset& ds);

// Replaces `ds`'s building_height and building_id grids with ones made from
// its `buildings` layer (none: all zero) on the cells of its `elevation`
// grid. False (and nothing changed) when there is no elevation grid. The
// same code the merge uses, for readers that bring both terrain and buildings.
bool add_building_grids(Dataset& ds, const terrain::BuildingHeightOptions& o, nlohmann::json* report = nullptr);

// Where an attribute of the layer mixes text and numbers across features,
// the numbers become text (so that the layer has a schema; ShapeLayer::schema
// refuses a mix). Returns the keys changed.
std::vector<std::string> harmonize_attribute_types(ShapeLayer& layer);

// A point inside the polygon (outer ring minus holes): its centroid when that
// is inside, else the middle of the widest span of the scan line through it.
Node interior_point(const std::vector<Ring>& polygon);

struct Source {
    std::string label;  // e.g. "fgd (FG-GML-5238-74-00-DEM5A-20161001.xml)"
    Dataset data;
};

struct MergeOptions {
    terrain::BuildingHeightOptions buildings;
    double grid_spacing = 0;                 // 0: the first elevation grid's cells
    std::optional<std::vector<double>> extent;  // xmin, ymin, xmax, ymax
};

struct MergeResult {
    Dataset data;
    nlohmann::json report = nlohmann::json::object();
    std::vector<std::string> lines;  // human summary, warnings start "merge: warning:"
};

// Throws InputError for sources in different CRSs or without one.
MergeResult merge_sources(std::vector<Source> sources, const MergeOptions& o);

// The merge's options as the tools take them (`--merge.<name> VALUE` on
// cmdconvert's command line): grid-spacing, extent, floor-height,
// type-heights, sheds (the building grid's, as the dmd and fgd readers').
class MergeSettings {
public:
    void declare_options(OptionSet& o);
    MergeOptions options() const;  // throws OptionError "merge: option NAME: ..."

private:
    double grid_spacing_ = 0, floor_height_ = 3;
    std::string extent_, type_heights_, sheds_;
};

}  // namespace cmd
