#pragma once
// Grid: the raster half of the Common Modeling Data (SPEC 2).
// Cell (i, j), i along x (east), j along y (north), stores the value at its
// centre (x0 + (i + 0.5) dx, y0 + (j + 0.5) dy); (x0, y0) is the south-west
// corner of the grid. Values are stored row by row from the south:
// index = j * nx + i. Nodata is explicit.
#include <cstddef>
#include <string>
#include <vector>

namespace cmd {

struct GridSpec {
    double x0 = 0, y0 = 0;    // south-west corner, metres
    double dx = 1, dy = 1;    // cell size, metres
    std::size_t nx = 0, ny = 0;

    double xc(std::size_t i) const { return x0 + (static_cast<double>(i) + 0.5) * dx; }
    double yc(std::size_t j) const { return y0 + (static_cast<double>(j) + 0.5) * dy; }
    double x1() const { return x0 + static_cast<double>(nx) * dx; }
    double y1() const { return y0 + static_cast<double>(ny) * dy; }
    std::size_t size() const { return nx * ny; }
    bool operator==(const GridSpec&) const = default;
};

struct GridLayer {
    std::string name;
    GridSpec spec;
    std::vector<float> values;      // spec.size() values, index j * nx + i
    float nodata = -9999.0f;
    std::string units = "m";

    GridLayer() = default;
    GridLayer(std::string name_, const GridSpec& s, float fill = 0.0f)
        : name(std::move(name_)), spec(s), values(s.size(), fill) {}

    float& at(std::size_t i, std::size_t j) { return values[j * spec.nx + i]; }
    float at(std::size_t i, std::size_t j) const { return values[j * spec.nx + i]; }
    bool is_nodata(float v) const { return v == nodata || v != v; }
};

}  // namespace cmd
