#pragma once
// Anything GDAL opens into the Common Modeling Data in a projected CRS:
// rasters into `elevation` / `elevation_source` (GDAL's warper, PROJ), vector
// polygons into `buildings` with a height, other vector layers as they are.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"

namespace cmd::gdal {

struct ReadOptions {
    int crs_epsg = 0;           // target; 0: the first input's own when projected
    int source_epsg = 0;        // for inputs without a CRS
    int band = 1;
    bool bathymetry = false;    // the raster is a sea/lake-bed elevation: elevation_source 4
    bool positive_down = false; // the raster holds depths (positive down): elevation = -value
    std::optional<double> nodata;  // overrides the band's
    double grid_spacing = 0;    // m; 0: the raster's own (rounded when reprojected)
    std::string resampling = "bilinear";  // a gdalwarp -r method
    double warp_error = 0.01;             // gdalwarp -et: pixels of position error its approximation may make
    std::vector<std::string> layers;      // vector layers to read; empty: all (OSM: multipolygons)
    std::string where;                    // OGR attribute filter
    std::string height_attribute, floors_attribute;  // empty: found by name
    double storey_height = 3.0;
    bool polygons_as_buildings = true;
};

struct ReadResult {
    Dataset data;
    nlohmann::json report = nlohmann::json::object();
    std::vector<std::string> lines;
};

ReadResult read(const std::vector<std::filesystem::path>& inputs, const ReadOptions& o);

// The leading number of an attribute text ("12", "12.5 m", " 7"), nullopt when none.
std::optional<double> leading_number(const std::string& s);
// A "key"=>"value" pair of an OSM other_tags (hstore) field, nullopt when absent.
std::optional<std::string> hstore_value(const std::string& tags, const std::string& key);

}  // namespace cmd::gdal
