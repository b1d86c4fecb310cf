// The sea side of a coastline and the `elevation_source` layer (issue 18 item 7).
#include "cmdhub/terrain/coast.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace cmd::terrain {

Samples coastline_samples(const ShapeLayer& coastline, double spacing, double still_water_level) {
    // The coastline as a contour at the still-water level: one densification.
    ShapeLayer level = coastline;
    for (auto& f : level.features) f.attributes["z"] = still_water_level;
    return collect_elevation_samples(&level, nullptr, spacing);
}

namespace {

// Index of the cell holding (x, y), or -1 off the grid.
long cell_of(const GridSpec& g, double x, double y) {
    const double fx = (x - g.x0) / g.dx, fy = (y - g.y0) / g.dy;
    if (!(fx >= 0 && fy >= 0 && fx < double(g.nx) && fy < double(g.ny))) return -1;
    return long(std::size_t(fy) * g.nx + std::size_t(fx));
}

}  // namespace

std::vector<unsigned char> sea_mask(const ShapeLayer& coastline, const Samples& land, const GridSpec& g,
                                    std::size_t* regions_sea, std::size_t* regions) {
    const std::size_t n = g.size();
    std::vector<unsigned char> wall(n, 0);
    // Every cell a segment passes through: steps of a quarter cell mark each
    // cell the segment enters (the marked cells are 8-connected, so a fill
    // through cell sides cannot cross them).
    const double step = 0.25 * std::min(g.dx, g.dy);
    for (const auto& f : coastline.features)
        for (const auto& part : f.parts)
            for (std::size_t k = 0; k < part.size(); ++k) {
                const Node& b = part[k];
                const Node& a = k ? part[k - 1] : b;
                const double len = std::hypot(b.x - a.x, b.y - a.y);
                const auto m = std::max<std::size_t>(1, std::size_t(std::ceil(len / step)));
                for (std::size_t q = 0; q <= m; ++q) {
                    const double t = double(q) / double(m);
                    const long c = cell_of(g, a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
                    if (c >= 0) wall[std::size_t(c)] = 1;
                }
            }
    // Regions: connected through cell sides, not through the coastline's cells.
    constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> region(n, kNone);
    std::vector<unsigned char> edge, has_land;
    std::vector<std::size_t> stack;
    std::uint32_t count = 0;
    for (std::size_t start = 0; start < n; ++start) {
        if (wall[start] || region[start] != kNone) continue;
        edge.push_back(0);
        has_land.push_back(0);
        region[start] = count;
        stack.push_back(start);
        while (!stack.empty()) {
            const std::size_t c = stack.back();
            stack.pop_back();
            const std::size_t i = c % g.nx, j = c / g.nx;
            if (i == 0 || j == 0 || i + 1 == g.nx || j + 1 == g.ny) edge[count] = 1;
            auto visit = [&](std::size_t d) {
                if (!wall[d] && region[d] == kNone) {
                    region[d] = count;
                    stack.push_back(d);
                }
            };
            if (i > 0) visit(c - 1);
            if (i + 1 < g.nx) visit(c + 1);
            if (j > 0) visit(c - g.nx);
            if (j + 1 < g.ny) visit(c + g.nx);
        }
        ++count;
    }
    for (std::size_t k = 0; k < land.size(); ++k) {
        const long c = cell_of(g, land.x[k], land.y[k]);
        if (c >= 0 && region[std::size_t(c)] != kNone) has_land[region[std::size_t(c)]] = 1;
    }
    std::vector<unsigned char> sea(n, 0);
    std::size_t nsea = 0;
    for (std::uint32_t r = 0; r < count; ++r) nsea += edge[r] && !has_land[r];
    for (std::size_t c = 0; c < n; ++c)
        if (region[c] != kNone && edge[region[c]] && !has_land[region[c]]) sea[c] = 1;
    if (regions_sea) *regions_sea = nsea;
    if (regions) *regions = count;
    return sea;
}

GridLayer elevation_source_grid(const Samples& s, const GridSpec& g, const std::vector<unsigned char>* sea,
                                double reach) {
    const std::size_t nx = g.nx, ny = g.ny, n = g.size();
    std::vector<unsigned char> has(n, 0);
    for (std::size_t k = 0; k < s.size(); ++k)
        if (const long c = cell_of(g, s.x[k], s.y[k]); c >= 0) has[std::size_t(c)] = 1;
    // Near: within 2 cells (Chebyshev) of a cell holding a sample.
    std::vector<unsigned char> near(n, 0);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            if (!has[j * nx + i]) continue;
            for (std::size_t jj = j >= 2 ? j - 2 : 0; jj <= std::min(ny - 1, j + 2); ++jj)
                for (std::size_t ii = i >= 2 ? i - 2 : 0; ii <= std::min(nx - 1, i + 2); ++ii) near[jj * nx + ii] = 1;
        }
    // Between: per direction (di, dj), the distance in steps to the nearest
    // cell with a sample, d = has ? 0 : d(previous cell) + 1, computed in an
    // order where the previous cell comes first.
    constexpr std::uint32_t kFar = std::numeric_limits<std::uint32_t>::max() / 2;
    auto steps = [&](int di, int dj) {
        std::vector<std::uint32_t> d(n, kFar);
        for (std::size_t jn = 0; jn < ny; ++jn) {
            const std::size_t j = dj >= 0 ? jn : ny - 1 - jn;
            for (std::size_t in = 0; in < nx; ++in) {
                const std::size_t i = di >= 0 ? in : nx - 1 - in;
                const std::size_t c = j * nx + i;
                if (has[c]) { d[c] = 0; continue; }
                const long pi = long(i) - di, pj = long(j) - dj;
                if (pi < 0 || pj < 0 || pi >= long(nx) || pj >= long(ny)) continue;
                d[c] = std::min(kFar, d[std::size_t(pj) * nx + std::size_t(pi)] + 1);
            }
        }
        return d;
    };
    std::vector<unsigned char> between(n, 0);
    const int axes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
    for (const auto& a : axes) {
        const double len = std::hypot(a[0] * g.dx, a[1] * g.dy);  // metres per step
        const auto limit = std::uint32_t(std::min(double(kFar - 1), std::floor(reach / len)));
        const auto fwd = steps(a[0], a[1]), back = steps(-a[0], -a[1]);
        for (std::size_t c = 0; c < n; ++c)
            if (fwd[c] <= limit && back[c] <= limit) between[c] = 1;
    }
    GridLayer out("elevation_source", g, float(ElevationSource::FromData));
    out.units = "1";
    for (std::size_t c = 0; c < n; ++c) {
        ElevationSource v = near[c] || between[c] ? ElevationSource::FromData : ElevationSource::Extrapolated;
        if (sea && (*sea)[c]) v = ElevationSource::Sea;
        out.values[c] = float(int(v));
    }
    return out;
}

SourceCounts count_sources(const GridLayer& l) {
    SourceCounts c;
    for (float v : l.values) switch (int(std::lround(v))) {
            case 1: ++c.from_data; break;
            case 2: ++c.extrapolated; break;
            case 3: ++c.sea; break;
            case 4: ++c.bathymetry; break;
            default: ++c.no_data;
        }
    return c;
}

}  // namespace cmd::terrain
