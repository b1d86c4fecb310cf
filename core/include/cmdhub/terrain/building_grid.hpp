#pragma once
// BuildingGridder (SPEC 8): each cell whose centre lies inside a building
// polygon (holes respected) gets that building's height h, else 0. Where
// footprints overlap, the highest wins (and its id). Layers `building_height`
// (m) and `building_id` (the building_id attribute, 0 where none).
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "cmdhub/grid.hpp"
#include "cmdhub/shape.hpp"

namespace cmd::terrain {

enum class ShedMode { Solid, Skip };
ShedMode shed_mode_from_string(const std::string&);  // "solid"|"skip"; throws OptionError

struct BuildingHeightOptions {
    double floor_height = 3.0;  // m per floor
    // Height by `type` when the data has neither height nor floors, m.
    std::map<std::string, double> type_height = default_type_heights();
    double unknown_type_height = 6.0;  // a type not in the table
    ShedMode sheds = ShedMode::Solid;   // types starting "shed_": wall-less

    static std::map<std::string, double> default_type_heights();
};

// "type = height" lines, '#' comments, blank lines ignored. Replaces the
// table's entries it names. Throws InputError naming file and line.
void read_type_height_table(const std::filesystem::path& file, BuildingHeightOptions& o);
void parse_type_height_table(const std::string& text, const std::string& origin, BuildingHeightOptions& o);

// The options a reader (or the merge) takes for this, from the text of its
// own: `floor_height` m per floor; `type_heights` a file of "type = height"
// lines or inline "ordinary=6,solid=12" (empty: the default table, in floors
// of floor_height: ordinary 2, solid 3, sheds 1; unknown types 2); `sheds`
// "solid" or "skip". A bad value is an OptionError "WHAT: option NAME: ...".
BuildingHeightOptions building_height_options(double floor_height, const std::string& type_heights,
                                              const std::string& sheds, const std::string& what);

// Height of one building, m: attribute `height` (> 0) if present, else
// `floors` x floor_height, else the type table. 0 means "not drawn"
// (a skipped shed).
double building_height(const Feature& f, const BuildingHeightOptions& o);

struct BuildingGrids {
    GridLayer height;  // "building_height", m
    GridLayer id;      // "building_id", "1"
    std::size_t buildings = 0, drawn = 0, skipped_sheds = 0, cells = 0;
    std::size_t from_height = 0, from_floors = 0, from_type = 0;
    nlohmann::json to_json() const;
};

class BuildingGridder {
public:
    explicit BuildingGridder(BuildingHeightOptions o = {}) : o_(std::move(o)) {}
    BuildingGrids grid(const ShapeLayer& buildings, const GridSpec& spec) const;
private:
    BuildingHeightOptions o_;
};

inline BuildingGrids grid_buildings(const ShapeLayer& buildings, const GridSpec& spec,
                                    const BuildingHeightOptions& o = {}) {
    return BuildingGridder(o).grid(buildings, spec);
}

}  // namespace cmd::terrain
