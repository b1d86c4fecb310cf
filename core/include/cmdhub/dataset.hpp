#pragma once
// Dataset: named Shape and Grid layers plus metadata (SPEC 2). What every
// reader returns and every writer takes.
#include <map>
#include <string>
#include <vector>

#include "cmdhub/grid.hpp"
#include "cmdhub/shape.hpp"

namespace cmd {

struct Provenance {
    std::string source;   // input file
    std::string plugin;   // reader that produced it, "name version"
    std::string options;  // options in force, "key=value; ..."
};

struct Metadata {
    int crs_epsg = 0;            // 0 when unknown
    std::string units = "m";
    std::vector<Provenance> provenance;
    std::map<std::string, std::string> extra;  // free key/value, kept by every round trip
};

struct Dataset {
    Metadata meta;
    std::map<std::string, ShapeLayer> shapes;
    std::map<std::string, GridLayer> grids;

    ShapeLayer& shape(const std::string& name, GeometryType g);  // get or create
};

}  // namespace cmd
