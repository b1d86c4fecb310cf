#include "transect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cmdhub/error.hpp"
#include "cmdhub/text.hpp"

namespace cmd::particles {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) { return to_text(v, 10); }

// The value of `layer` at map point (x, y), resampled as make_model_grid does
// (a target grid of one cell centred on the point).
double at_point(const GridLayer& layer, double x, double y, double d0, Resampling how) {
    GridSpec one;
    one.x0 = x - 0.5 * d0, one.y0 = y - 0.5 * d0, one.dx = one.dy = d0, one.nx = one.ny = 1;
    return resample(layer, one, how)[0];
}

bool inside(const GridSpec& s, double x, double y) { return x >= s.x0 && x <= s.x1() && y >= s.y0 && y <= s.y1(); }

}  // namespace

double Transect::length() const { return std::hypot(x1 - x0, y1 - y0); }
double Transect::x_at(double s) const { return x0 + (x1 - x0) * s / length(); }
double Transect::y_at(double s) const { return y0 + (y1 - y0) * s / length(); }

Transect Transect::parse(const std::vector<double>& v, const std::string& option) {
    if (v.size() != 4)
        throw OptionError(option + ": needs four numbers x0,y0,x1,y1 (the line's ends), got " + std::to_string(v.size()));
    for (double c : v)
        if (!std::isfinite(c)) throw OptionError(option + ": the line's ends must be finite numbers");
    Transect t{v[0], v[1], v[2], v[3]};
    if (!(t.length() > 0)) throw OptionError(option + ": the line's ends are the same point");
    return t;
}

ModelGrid make_transect_grid(const Dataset& data, double d0, const Transect& t) {
    auto need = [&](const char* name) -> const GridLayer& {
        auto it = data.grids.find(name);
        if (it == data.grids.end())
            throw InputError(std::string("the data have no '") + name + "' grid (a 2D transect samples it)");
        return it->second;
    };
    const GridLayer& elev = need("elevation");
    const GridLayer& height = need("building_height");
    if (!(d0 > 0) || !std::isfinite(d0)) throw OptionError("particles.d0: must be a positive number, not " + num(d0));
    auto find = [&](const char* name) -> const GridLayer* {
        auto it = data.grids.find(name);
        return it == data.grids.end() ? nullptr : &it->second;
    };
    const GridLayer* ids = find("building_id");
    const GridLayer* src = find("elevation_source");
    const double L = t.length();
    const auto n = static_cast<std::size_t>(std::floor(L / d0 + 1e-6));
    if (n == 0) throw OptionError("particles.transect: the line (" + num(L) + " m) is shorter than d0 = " + num(d0) + " m");
    if (n > 100000000) throw OptionError("particles.transect: " + std::to_string(n) + " columns; use a larger d0");
    ModelGrid g;
    g.spec.x0 = 0;
    g.spec.y0 = -0.5 * d0;
    g.spec.dx = g.spec.dy = d0;
    g.spec.nx = n;
    g.spec.ny = 1;
    g.i1 = n;
    g.j1 = 1;
    g.resampled = true;
    g.z.resize(n), g.h.resize(n), g.building.assign(n, 0);
    if (src) g.source.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double s = (static_cast<double>(i) + 0.5) * d0, x = t.x_at(s), y = t.y_at(s);
        const std::string where = "particles.transect: at s = " + num(s) + " m (x " + num(x) + ", y " + num(y) + ")";
        for (const GridLayer* L2 : {&elev, &height, ids, src})
            if (L2 && !inside(L2->spec, x, y))
                throw InputError(where + " the line leaves grid '" + L2->name + "'");
        g.z[i] = at_point(elev, x, y, d0, Resampling::Bilinear);
        if (!std::isfinite(g.z[i])) throw InputError(where + ": grid '" + elev.name + "' has nodata or NaN");
        g.h[i] = at_point(height, x, y, d0, Resampling::Nearest);
        if (!(g.h[i] >= 0)) throw InputError(where + ": grid '" + height.name + "' has nodata, NaN or a negative height");
        if (ids) {
            const double b = at_point(*ids, x, y, d0, Resampling::Nearest);
            if (!(b >= 0) || b > 2147483647.0 || b != std::round(b))
                throw InputError(where + ": grid '" + ids->name + "' has nodata, NaN, a negative or non-integer id");
            g.building[i] = static_cast<std::int32_t>(b);
        }
        if (src) {
            const double c = at_point(*src, x, y, d0, Resampling::Nearest);
            if (!(c >= 1 && c <= 4) || c != std::round(c))
                throw InputError(where + ": grid '" + src->name + "' has no elevation data (code 0) or not a code");
            g.source[i] = static_cast<std::uint8_t>(c);
        }
    }
    return g;
}

std::vector<FluidRegion> transect_regions(const std::vector<FluidRegion>& regions, const Transect& t, double d0) {
    std::vector<FluidRegion> out;
    const double L = t.length(), dx = t.x1 - t.x0, dy = t.y1 - t.y0;
    for (const FluidRegion& r : regions) {
        // The line's s in [0, L] inside the box (Liang-Barsky clipping).
        double lo = 0, hi = L;
        auto clip = [&](double p, double q) {  // p s <= q, per unit of s
            if (p == 0) {
                if (q < 0) lo = kInf;
                return;
            }
            const double s = q / p;
            if (p < 0) lo = std::max(lo, s);
            else hi = std::min(hi, s);
        };
        clip(-dx / L, t.x0 - r.box.xmin);
        clip(dx / L, r.box.xmax - t.x0);
        clip(-dy / L, t.y0 - r.box.ymin);
        clip(dy / L, r.box.ymax - t.y0);
        FluidRegion q = r;
        q.box = lo < hi ? Extent{lo, -d0, hi, d0} : Extent{0, -d0, 0, d0};
        out.push_back(std::move(q));
    }
    return out;
}

void transect_normals(const ModelGrid& g, ParticleData& p) {
    const double d0 = g.spec.dx;
    const auto n = static_cast<long>(g.spec.nx);
    // The solid's top per column, and beyond the ends (ModelGrid::beyond).
    auto top = [&](long i) {
        if (i < 0) return g.beyond(0);
        if (i >= n) return g.beyond(static_cast<std::size_t>(n - 1));
        return g.top(static_cast<std::size_t>(i));
    };
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (p.kind[q] != kBoundary) continue;
        const double xp = p.x[q], zp = p.z[q];
        const long c = static_cast<long>(std::floor((xp - g.spec.x0) / d0));
        // The own column's top, then every lower column as far as it could be nearer.
        double bx = 0, bz = std::max(0.0, top(c) - zp), best = bz;
        for (int dir : {-1, 1})
            for (long j = c + dir;; j += dir) {
                const double cx = g.spec.x0 + (static_cast<double>(j) + 0.5) * d0;
                const double ex = std::max(0.0, std::abs(cx - xp) - 0.5 * d0);
                if (ex > best + 1e-6 * d0 || std::abs(j - c) > n + 2) break;
                if (!(top(j) < top(c))) continue;
                const double ez = std::max(0.0, top(j) - zp);
                const double vx = dir * ex, dist = std::hypot(vx, ez);
                // Nearer; or as near (within 1e-6 d0) with a larger z, then a smaller x component.
                if (dist < best - 1e-6 * d0 ||
                    (std::abs(dist - best) <= 1e-6 * d0 && (ez > bz + 1e-12 || (std::abs(ez - bz) <= 1e-12 && vx < bx)))) {
                    best = dist, bx = vx, bz = ez;
                }
            }
        p.normal_x[q] = bx, p.normal_y[q] = 0, p.normal_z[q] = bz;
    }
}

Dataset transect_grid_dataset(const ModelGrid& g, const Transect& t, int crs_epsg) {
    Dataset d;
    d.meta.crs_epsg = 0;  // the model's own x-z plane, not a map
    d.meta.extra["transect.from"] = num(t.x0) + "," + num(t.y0);
    d.meta.extra["transect.to"] = num(t.x1) + "," + num(t.y1);
    d.meta.extra["transect.crs_epsg"] = std::to_string(crs_epsg);
    d.meta.extra["transect.note"] =
        "x is the distance along the line from 'transect.from', y = 0: the 2D model's plane (sph.dimensions = 2)";
    GridLayer e("elevation", g.spec, 0.0f), h("building_height", g.spec, 0.0f);
    for (std::size_t i = 0; i < g.spec.nx; ++i) {
        e.values[i] = static_cast<float>(g.z[i]);
        h.values[i] = static_cast<float>(g.h[i]);
    }
    d.grids[e.name] = std::move(e);
    d.grids[h.name] = std::move(h);
    return d;
}

}  // namespace cmd::particles
