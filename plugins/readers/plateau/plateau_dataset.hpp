#pragma once
// From parsed PLATEAU files to the Common Modeling Data in a projected CRS:
// buildings (footprint, height, attributes), the terrain TIN gridded into
// `elevation` / `elevation_source`, and the water bodies of the inundation
// assumptions as shape layers.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"
#include "plateau_format.hpp"

namespace cmd::plateau {

enum class FootprintSource { Auto, Lod0, Lod1 };

struct Options {
    int crs_epsg = 0;                 // projected target CRS (required)
    int source_epsg = 0;              // 0: from the file's srsName
    FootprintSource footprint = FootprintSource::Auto;
    double storey_height = 3.0;       // m per storey, for buildings with storeys only
    double grid_spacing = 5.0;        // m, the TIN's and the flat ground's grid
    std::optional<double> flat_ground;  // m: an assumed flat ground over the buildings
    double margin = 20.0;             // m around the buildings for the flat ground
    std::optional<std::vector<double>> extent;  // xmin, ymin, xmax, ymax
};

struct Result {
    Dataset data;
    nlohmann::json report = nlohmann::json::object();
    std::vector<std::string> lines;
};

Result to_dataset(const std::vector<File>& files, const Options& o);

// The footprint polygons of a building (or part) as `o.footprint` chooses,
// and which geometry they came from ("lod0FootPrint", "lod0RoofEdge",
// "lod1Solid"; "" when none). The LOD1 footprint is the solid's lowest face(s).
std::vector<const Polygon*> footprint_of(const Building& b, FootprintSource how, std::string* from);
// The z range of the LOD1 solid; false when it has none.
bool lod1_z_range(const Building& b, double& zmin, double& zmax);

// The layer a water body goes to: tsunami_inundation (津波浸水想定, tnm),
// river_flood_inundation (洪水浸水想定, fld), storm_surge_inundation
// (高潮浸水想定, htd), inland_flood_inundation (内水浸水想定, ifld), else water_bodies.
std::string water_layer_of(const WaterBody& w);

}  // namespace cmd::plateau
