#include "hazard/hazard_maps.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
    std::ostringstream o;
    o.precision(8);
    o << v;
    return o.str();
}

// Cell index of (x, y) in `s`, or -1 outside.
long cell_of(const GridSpec& s, double x, double y) {
    const double fi = std::floor((x - s.x0) / s.dx), fj = std::floor((y - s.y0) / s.dy);
    if (!(fi >= 0 && fj >= 0 && fi < static_cast<double>(s.nx) && fj < static_cast<double>(s.ny))) return -1;
    return static_cast<long>(fj) * static_cast<long>(s.nx) + static_cast<long>(fi);
}

}  // namespace

HazardGround hazard_ground(const GridLayer& elevation, const GridLayer* building_height, double d0,
                           const ParticleSet& p, const Communicator& comm, const std::string& what) {
    double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf;
    for (std::size_t i = 0; i < p.n_local; ++i) {
        xlo = std::min(xlo, p.x[i]), xhi = std::max(xhi, p.x[i]);
        ylo = std::min(ylo, p.y[i]), yhi = std::max(yhi, p.y[i]);
    }
    xlo = comm.min(xlo), ylo = comm.min(ylo), xhi = comm.max(xhi), yhi = comm.max(yhi);
    const GridSpec& e = elevation.spec;
    auto bad = [&]() {
        return InputError(what + ": the model (x " + num(xlo) + " .. " + num(xhi) + ", y " + num(ylo) + " .. " +
                          num(yhi) + " m) lies outside grid '" + elevation.name + "' (x " + num(e.x0) + " .. " +
                          num(e.x1()) + ", y " + num(e.y0) + " .. " + num(e.y1()) + " m)");
    };
    if (!(xlo <= xhi) || e.nx == 0 || e.ny == 0) throw bad();
    auto clamp_index = [](double f, std::size_t n) {
        return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(n) - 1));
    };
    const double fi0 = std::floor((xlo - e.x0) / e.dx), fi1 = std::floor((xhi - e.x0) / e.dx);
    const double fj0 = std::floor((ylo - e.y0) / e.dy), fj1 = std::floor((yhi - e.y0) / e.dy);
    if (fi1 < 0 || fj1 < 0 || fi0 >= static_cast<double>(e.nx) || fj0 >= static_cast<double>(e.ny)) throw bad();
    const std::size_t i0 = clamp_index(fi0, e.nx), i1 = clamp_index(fi1, e.nx);
    const std::size_t j0 = clamp_index(fj0, e.ny), j1 = clamp_index(fj1, e.ny);
    GridSpec w = e;
    w.x0 = e.x0 + static_cast<double>(i0) * e.dx;
    w.y0 = e.y0 + static_cast<double>(j0) * e.dy;
    w.nx = i1 - i0 + 1;
    w.ny = j1 - j0 + 1;
    return hazard_ground_window(elevation, building_height, d0, w);
}

HazardGround hazard_ground_window(const GridLayer& elevation, const GridLayer* building_height, double d0,
                                  const GridSpec& w) {
    const GridSpec& e = elevation.spec;
    const auto i0 = static_cast<std::size_t>(std::llround((w.x0 - e.x0) / e.dx));
    const auto j0 = static_cast<std::size_t>(std::llround((w.y0 - e.y0) / e.dy));
    HazardGround g;
    g.spec = w;
    g.surface.assign(g.spec.size(), kNaN);
    for (std::size_t j = 0; j < g.spec.ny; ++j)
        for (std::size_t i = 0; i < g.spec.nx; ++i) {
            const float z = elevation.at(i0 + i, j0 + j);
            if (elevation.is_nodata(z)) continue;
            double top = z;
            if (building_height) {
                const float h = building_height->at(i0 + i, j0 + j);
                if (!building_height->is_nodata(h) && h > 0) top += h;
            }
            g.surface[j * g.spec.nx + i] = top + 0.5 * d0;
        }
    return g;
}

HazardMaps::HazardMaps(HazardGround ground, double d0, double arrival_depth)
    : g_(std::move(ground)), d0_(d0), arrival_depth_(arrival_depth) {
    const std::size_t n = g_.spec.size();
    max_depth_.assign(n, 0.0);
    max_speed_.assign(n, 0.0);
    arrival_.assign(n, kNaN);
    in_model_.assign(n, 0);
}

HazardMaps::Partial HazardMaps::accumulate(const ParticleSet& p) const {
    const std::size_t n = g_.spec.size();
    Partial r;
    r.top.assign(n, -kInf);
    r.sums.assign(3 * n, 0.0);
    r.any.assign(n, 0.0);
    for (std::size_t i = 0; i < p.n_local; ++i) {
        const long c = cell_of(g_.spec, p.x[i], p.y[i]);
        if (c < 0) continue;
        const auto k = static_cast<std::size_t>(c);
        r.any[k] = 1.0;
        if (p.kind[i] != kFluid) continue;
        r.top[k] = std::max(r.top[k], p.z[i] + 0.5 * d0_);
        r.sums[3 * k] += p.vx[i];
        r.sums[3 * k + 1] += p.vy[i];
        r.sums[3 * k + 2] += 1.0;
    }
    return r;
}

void HazardMaps::combine(Partial& into, const Partial& o) {
    for (std::size_t k = 0; k < into.top.size(); ++k) {
        into.top[k] = std::max(into.top[k], o.top[k]);
        into.any[k] = std::max(into.any[k], o.any[k]);
    }
    for (std::size_t k = 0; k < into.sums.size(); ++k) into.sums[k] += o.sums[k];
}

void HazardMaps::sample(const ParticleSet& p, double t, const Communicator& comm) {
    Partial r = accumulate(p);
    comm.max(r.top);
    comm.max(r.any);
    comm.sum(r.sums);
    update(r, t);
}

void HazardMaps::update(const Partial& r, double t) {
    const std::size_t n = g_.spec.size();
    if (samples_ == 0)
        for (std::size_t k = 0; k < n; ++k) in_model_[k] = r.any[k] > 0 && std::isfinite(g_.surface[k]);
    ++samples_;
    for (std::size_t k = 0; k < n; ++k) {
        if (!in_model_[k] || !(r.top[k] > -kInf)) continue;
        const double depth = r.top[k] - g_.surface[k];
        if (!(depth > 0)) continue;
        max_depth_[k] = std::max(max_depth_[k], depth);
        const double cnt = r.sums[3 * k + 2];
        if (cnt > 0) max_speed_[k] = std::max(max_speed_[k], std::hypot(r.sums[3 * k], r.sums[3 * k + 1]) / cnt);
        if (depth > arrival_depth_ && std::isnan(arrival_[k])) arrival_[k] = t;
    }
}

namespace {
GridLayer layer(const std::string& name, const GridSpec& s, const std::string& units, const std::vector<double>& v,
                const std::vector<char>& in_model) {
    GridLayer g(name, s, -9999.0f);
    g.units = units;
    for (std::size_t k = 0; k < v.size(); ++k)
        if (in_model[k] && !std::isnan(v[k])) g.values[k] = static_cast<float>(v[k]);
    return g;
}
}  // namespace

GridLayer HazardMaps::max_depth() const { return layer("max_depth", g_.spec, "m", max_depth_, in_model_); }
GridLayer HazardMaps::max_speed() const { return layer("max_speed", g_.spec, "m/s", max_speed_, in_model_); }
GridLayer HazardMaps::arrival_time() const { return layer("arrival_time", g_.spec, "s", arrival_, in_model_); }

HazardMaps::Saved HazardMaps::saved() const {
    return {samples_, max_depth_, max_speed_, arrival_, std::vector<std::uint8_t>(in_model_.begin(), in_model_.end())};
}

void HazardMaps::restore(const Saved& s) {
    const std::size_t n = g_.spec.size();
    if (s.max_depth.size() != n || s.max_speed.size() != n || s.arrival.size() != n || s.in_model.size() != n)
        throw Error("hazard maps: a saved state of " + std::to_string(s.max_depth.size()) + " cells for a grid of " +
                    std::to_string(n));
    samples_ = s.samples;
    max_depth_ = s.max_depth;
    max_speed_ = s.max_speed;
    arrival_ = s.arrival;
    in_model_.assign(s.in_model.begin(), s.in_model.end());
}

double HazardMaps::peak_depth() const {
    double m = 0;
    for (std::size_t k = 0; k < max_depth_.size(); ++k)
        if (in_model_[k]) m = std::max(m, max_depth_[k]);
    return m;
}

double HazardMaps::peak_speed() const {
    double m = 0;
    for (std::size_t k = 0; k < max_speed_.size(); ++k)
        if (in_model_[k]) m = std::max(m, max_speed_[k]);
    return m;
}

std::size_t HazardMaps::wet_cells() const {
    std::size_t c = 0;
    for (std::size_t k = 0; k < max_depth_.size(); ++k) c += in_model_[k] && max_depth_[k] > 0;
    return c;
}

std::size_t HazardMaps::model_cells() const {
    return static_cast<std::size_t>(std::count(in_model_.begin(), in_model_.end(), 1));
}

}  // namespace cmd::sph
