#pragma once
// From parsed FGD files to the Common Modeling Data in a projected CRS: the
// DEM tiles mosaicked and resampled onto one grid (`elevation`,
// `elevation_source`), the building outlines (`buildings`) and coastlines
// (`coastline`) projected.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/terrain/building_grid.hpp"
#include "fgd_format.hpp"

namespace cmd::fgd {

struct Options {
    int crs_epsg = 0;             // projected target CRS (required)
    double grid_spacing = 0;      // m; 0: the DEM's nominal spacing (1, 5 or 10 m, from its type)
    Resampling resampling = Resampling::Bilinear;
    // The grid: `inside` the whole cells inside the tiles (their latitude/longitude
    // box's projected outline), or the whole `box` around it; or an extent.
    bool extent_box = false;
    std::optional<std::vector<double>> extent;  // xmin, ymin, xmax, ymax
    double sea_level = 0;         // m, the still-water level of 海水面 points without an elevation
    terrain::BuildingHeightOptions buildings;
};

// The elevation_source code and elevation of one DEM point (cmd_schema/layers.md):
// 地表面, 表層面, その他 -> 1 (data); 海水面 -> 3 at its value, or at
// `sea_level` when it has none; 内水面 -> 3 at its value, 0 (no data) when it
// has none (the level of a lake or river is not known); 海水底面, 内水底面 ->
// 4 (a bed elevation); データなし and -9999 -> 0.
std::pair<int, float> classify(PointType t, float z, double sea_level);

struct Result {
    Dataset data;
    nlohmann::json report = nlohmann::json::object();
    std::vector<std::string> lines;
};

Result to_dataset(const std::vector<File>& files, const Options& o);

// The nominal spacing of a DEM type ("5mメッシュ（標高）" -> 5), 0 when unknown.
double nominal_spacing(const std::string& type);

}  // namespace cmd::fgd
