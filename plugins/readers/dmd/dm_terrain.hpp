#pragma once
// Issue 4 in the DM reader: contour elevation inference (SPEC 6), the
// elevation grid (SPEC 7) and the building grids (SPEC 8) on the finished
// Dataset, with the core's algorithms (cmd::terrain). The reader's --dmd.*
// options fill TerrainOptions; the figures go to the report.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"
#include "cmdhub/terrain/building_grid.hpp"
#include "cmdhub/terrain/coast.hpp"
#include "cmdhub/terrain/contour_inference.hpp"
#include "cmdhub/terrain/elevation_grid.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"

namespace cmd::dm {

struct TerrainOptions {
    std::string inference = "paper";  // paper | extended | none
    std::optional<double> dz;         // not given: estimate from contours with z, else from the map level
    std::string grid_method = "tension";
    double grid_spacing = 5;          // m; 0: no grids
    double tension = 0.35;
    bool tension_edges_only = true;
    std::optional<terrain::Extent> extent;  // default: the sheets'
    // Issue 18 item 7: the coastline (code 5106) as samples at the still-water
    // level, the cells on its sea side at that level and marked sea.
    bool coastline = true;
    double still_water_level = 0;           // m (T.P.)
    double extrapolation_distance = 200;    // m: elevation_source 2 beyond it (coast.hpp)
    terrain::BuildingHeightOptions buildings;
    std::vector<nlohmann::json> truths;     // dmgen ground-truth files, parsed
    std::vector<std::string> truth_paths;
};

// Main contour interval a map level (地図情報レベル) implies, m (公共測量
// 標準図式: level 500 and 1000 1 m, 2500 2 m, 5000 5 m, 10000 10 m); 0 unknown.
double map_level_contour_interval(int map_level);

// The analytic terrain of a dmgen truth file (its "terrain" object).
std::function<double(double, double)> dmgen_terrain(const nlohmann::json& truth);

struct TerrainResult {
    nlohmann::json inference, grid, buildings;
    std::vector<std::string> lines;  // human summary
};

// Runs inference and grids on `ds` (read from `files` with `mo`). With
// mo.ignore_contour_z the stored contour z is the truth the labels are
// compared with (the sheets are mapped once more with z kept); dmgen truth
// files take precedence where they name a contour.
TerrainResult apply_terrain(Dataset& ds, const std::vector<File>& files, const MapOptions& mo,
                            const TerrainOptions& o);

}  // namespace cmd::dm
