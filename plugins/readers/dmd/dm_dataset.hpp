#pragma once
// Parsed DM sheets -> one CMD Dataset (SPEC 5, cmd_schema/layers.md):
// axes swapped to x = east, y = north, metres; elements routed to the
// contours / elevation_points / buildings / annotations / code_NNNN layers;
// building outlines and contours cut at a sheet edge joined across the sheets
// read together, and outlines clipped at an outer edge closed along it.
#include <cstdint>
#include <string>
#include <vector>

#include "cmdhub/dataset.hpp"
#include "dm_format.hpp"

namespace cmd::dm {

struct MapOptions {
    bool ignore_contour_z = false;  // --dmd.ignore-contour-z
    double join_tolerance = 0.01;   // m: end points this close are one point
    double arc_step_deg = 5.0;      // densification of E3 circles and E4 arcs
    int zone = 0;                   // plane rectangular zone; 0 = from the sheet id
    bool jgd2000 = false;           // EPSG 2443.. instead of JGD2011's 6669..
};

// Figures for the report.
struct MapStats {
    std::int64_t elements = 0;
    std::int64_t contours = 0, contours_with_z = 0, contours_without_z = 0;
    std::int64_t contours_zero_attr = 0;  // 属性数値 0 on a contour: ambiguous, left without z
    std::int64_t contour_fragments_joined = 0;  // fragments merged across sheet edges
    std::int64_t buildings = 0, building_fragments = 0, buildings_joined = 0;
    std::int64_t buildings_closed_on_edge = 0, buildings_closed_straight = 0;
    std::int64_t courtyards = 0, courtyards_unmatched = 0;
    std::int64_t circles = 0, arcs = 0, attribute_elements = 0;
    int zone = 0;
};

// EPSG code of a Japanese plane rectangular zone (1..19): JGD2011 zones
// I..XIX are EPSG 6669..6687, JGD2000 zones are EPSG 2443..2461. 0 if not a zone.
int plane_rectangular_epsg(int zone, bool jgd2000);
// Zone from a sheet id or file name that starts with two digits ("02JF613"), 0 if none.
int zone_of(const std::string& sheet_id_or_name);

// Builds the Dataset from every sheet of every file. Throws InputError when
// the sheets cannot share one Dataset (different zones).
Dataset to_dataset(const std::vector<File>& files, const MapOptions& opt, MapStats& stats);

// Class names of layers.md for a building code, "" when not a building.
const char* building_type(int code);
// Contour kind of layers.md for a 71xx code, "" when not a contour.
const char* contour_kind(int code);

}  // namespace cmd::dm
