#pragma once
// MLIT Project PLATEAU 3D city models (CityGML 2.0 with the i-UR extension
// `uro:`): the parts the plateau reader takes, as the file has them
// (geographic coordinates lat lon h, no CRS applied). ../shared/GEODATA.md;
// PLATEAU 3D都市モデル標準製品仕様書 (bldg, dem, tnm, fld).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cmdhub/shape.hpp"

namespace cmd::plateau {

struct Point3 {
    double lat = 0, lon = 0, h = 0;
};
struct Polygon {
    std::vector<Point3> exterior;
    std::vector<std::vector<Point3>> holes;
};

// Flattened attributes in file order: uro_<Class>_<leaf>, gen_<name>, ...
using Attributes = std::vector<std::pair<std::string, AttributeValue>>;

// A bldg:Building or one of its bldg:BuildingPart elements.
struct Building {
    std::string gml_id;
    std::string building_gml_id;  // the bldg:Building it belongs to (itself for a Building)
    bool is_part = false;
    std::size_t parts = 0;  // a Building: how many BuildingPart it has
    std::string name, usage, cls, function, year_of_construction;
    std::optional<double> measured_height;
    std::optional<long long> storeys_above, storeys_below;
    std::vector<Polygon> lod0_footprint, lod0_roof_edge, lod1_surfaces;
    std::size_t unresolved_links = 0;  // xlink:href in a LOD0/LOD1 geometry (not followed)
    Attributes attributes;
    int line = 0;
};

struct Triangle {
    Point3 p[3];
};

// One dem:TINRelief (its triangles).
struct Relief {
    std::string gml_id, name;
    std::vector<Triangle> triangles;
    int line = 0;
};

// A wtr:WaterBody; `risk` is the class of its uro flooding risk attribute
// (e.g. WaterBodyTsunamiRiskAttribute), "" when it has none.
struct WaterBody {
    std::string gml_id, name, cls, function, risk;
    std::vector<Polygon> surfaces;  // LOD1 (else LOD0/LOD2) multi-surface
    Attributes attributes;
    int line = 0;
};

struct File {
    std::string path, encoding;
    std::string srs_name;  // of the CityModel's envelope
    int srs_dimension = 3;
    std::vector<Building> buildings;  // a building's parts follow it
    std::vector<Relief> reliefs;
    std::vector<WaterBody> water_bodies;
    std::map<std::string, std::size_t> skipped;  // other city objects, by element name
};

// Throws InputError "FILE: line N: problem": malformed XML, a root other than
// a CityGML 2.0 (or 1.0) CityModel, coordinate lists of a wrong length or
// with non-numbers, rings with fewer than 3 points, triangles with other than
// 3 corners.
File parse_file(const std::string& path);
// "FILE: no ... element; it has ..." when the file holds nothing the reader
// takes (a folder of downloads holds other themes too), "" when it does.
std::string nothing_to_read(const File& f);
File parse(std::string_view bytes, const std::string& name);

// The EPSG code of a srsName ("http://www.opengis.net/def/crs/EPSG/0/6697",
// "urn:ogc:def:crs:EPSG::6697", "EPSG:6697"), 0 when it names none.
int epsg_of_srs_name(const std::string& srs);

}  // namespace cmd::plateau
