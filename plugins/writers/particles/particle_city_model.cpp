#include "particle_city_model.hpp"

#include "cmdhub/text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"

namespace cmd::particles {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A column needing more layers than this is a height error in the data
// (a 10 km wall at d0 = 1 cm), not a city.
constexpr double kMaxLayers = 1e6;

std::string num(double v) { return to_text(v, 10); }

std::string bounds_text(const GridSpec& s) { return Extent{s.x0, s.y0, s.x1(), s.y1()}.text(); }

// Snap an interpolation weight that is zero or one up to rounding, so that
// grids already on the lattice are copied exactly.
double snap(double t) {
    constexpr double eps = 1e-9;
    if (std::abs(t) < eps) return 0.0;
    if (std::abs(t - 1.0) < eps) return 1.0;
    return t;
}

bool on_lattice(const GridSpec& s, const GridSpec& t) {
    auto integral = [](double v) { return std::abs(v - std::round(v)) < 1e-9; };
    return std::abs(s.dx - t.dx) <= 1e-9 * t.dx && std::abs(s.dy - t.dy) <= 1e-9 * t.dy &&
           integral((t.x0 - s.x0) / s.dx) && integral((t.y0 - s.y0) / s.dy);
}

const GridLayer& need_grid(const Dataset& data, const std::string& name) {
    auto it = data.grids.find(name);
    if (it != data.grids.end()) return it->second;
    std::string have;
    for (const auto& [n, g] : data.grids) have += (have.empty() ? "" : ", ") + n;
    throw InputError("the particle city model needs a grid layer '" + name + "' (SPEC 9); the dataset has " +
                     (have.empty() ? std::string("no grid layers") : "grid layers: " + have));
}

void check_layer(const GridLayer& g) {
    if (g.spec.nx == 0 || g.spec.ny == 0 || !(g.spec.dx > 0) || !(g.spec.dy > 0))
        throw InputError("grid layer '" + g.name + "' is empty or has a non-positive cell size");
    if (g.values.size() != g.spec.size())
        throw InputError("grid layer '" + g.name + "' has " + std::to_string(g.values.size()) +
                         " values for " + std::to_string(g.spec.nx) + " x " + std::to_string(g.spec.ny) +
                         " cells");
}

void check_covers(const GridLayer& g, const Extent& e) {
    const GridSpec& s = g.spec;
    double tol = 1e-6 * std::max(s.dx, s.dy);
    if (e.xmin < s.x0 - tol || e.ymin < s.y0 - tol || e.xmax > s.x1() + tol || e.ymax > s.y1() + tol)
        throw InputError("the model extent " + e.text() + " reaches outside grid layer '" + g.name + "' " +
                         bounds_text(s) + "; give --particles.extent inside it");
}

// Throws naming the first bad column; `what` says what is wrong with a value.
template <class Bad>
void check_values(const std::vector<double>& v, const GridSpec& s, const std::string& layer,
                  const std::string& what, Bad bad) {
    std::size_t n_bad = 0, first = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
        if (bad(v[k]) && n_bad++ == 0) first = k;
    if (n_bad == 0) return;
    std::size_t i = first % s.nx, j = first / s.nx;
    throw InputError("grid layer '" + layer + "' " + what + " at " + std::to_string(n_bad) +
                     " particle columns inside the model extent, first at (" + num(s.xc(i)) + ", " +
                     num(s.yc(j)) + ") (value " + num(v[first]) +
                     "); fill the grid or give --particles.extent around the valid part");
}

// Grows every field of `p` by `n` and returns the first new index; the
// samplers then fill by index (no per-particle push_back bookkeeping).
std::size_t grow(ParticleData& p, std::size_t n) {
    const std::size_t at = p.x.size();
    p.x.resize(at + n);
    p.y.resize(at + n);
    p.z.resize(at + n);
    p.kind.resize(at + n);
    p.id.resize(at + n);
    p.group.resize(at + n);
    p.normal_x.resize(at + n);
    p.normal_y.resize(at + n);
    p.normal_z.resize(at + n);
    return at;
}

// Tells `progress` the particles made so far about every 2^16 particles.
struct ProgressTick {
    const std::function<void(std::size_t)>& f;
    std::size_t next = 0;
    void operator()(std::size_t done) {
        if (f && done >= next) {
            f(done);
            next = done + 65536;
        }
    }
};

}  // namespace

Lattice parse_lattice(const std::string& text, const std::string& option) {
    if (text == "sc") return Lattice::SC;
    if (text == "bcc") return Lattice::BCC;
    throw OptionError(option + ": '" + text + "' is not a lattice (sc: simple cubic, the paper's; bcc: body-centred cubic)");
}

const char* lattice_name(Lattice l) { return l == Lattice::SC ? "sc" : "bcc"; }

double bcc_cube_side(double d0) { return std::cbrt(2.0) * d0; }

double lattice_cell(Lattice l, double d0) { return l == Lattice::SC ? d0 : 0.5 * bcc_cube_side(d0); }

std::string Extent::text() const {
    std::ostringstream o;
    o.precision(10);
    o << "(" << xmin << "," << ymin << "," << xmax << "," << ymax << ")";
    return o.str();
}

std::vector<double> resample(const GridLayer& layer, const GridSpec& target, Resampling how) {
    const GridSpec& s = layer.spec;
    std::vector<double> out(target.size());
    auto value = [&](std::size_t i, std::size_t j) {
        float v = layer.at(i, j);
        return layer.is_nodata(v) ? kNaN : static_cast<double>(v);
    };
    // Fractional source index of each target column and row, computed once.
    auto axis = [](double c0, double d, double x) { return (x - c0) / d - 0.5; };
    if (how == Resampling::Nearest) {
        std::vector<std::size_t> si(target.nx), sj(target.ny);
        auto nearest = [](double u, std::size_t n) {
            double r = std::floor(u + 0.5);
            return static_cast<std::size_t>(std::clamp(r, 0.0, static_cast<double>(n - 1)));
        };
        for (std::size_t i = 0; i < target.nx; ++i) si[i] = nearest(axis(s.x0, s.dx, target.xc(i)), s.nx);
        for (std::size_t j = 0; j < target.ny; ++j) sj[j] = nearest(axis(s.y0, s.dy, target.yc(j)), s.ny);
        for (std::size_t j = 0; j < target.ny; ++j)
            for (std::size_t i = 0; i < target.nx; ++i) out[j * target.nx + i] = value(si[i], sj[j]);
        return out;
    }
    // Bilinear between cell centres; beyond the outermost centres (the last
    // half cell) the edge value is held.
    struct Tap { std::size_t i0; double t; };
    auto tap = [](double u, std::size_t n) {
        u = std::clamp(u, 0.0, static_cast<double>(n - 1));
        auto i0 = static_cast<std::size_t>(std::floor(u));
        double t = snap(u - static_cast<double>(i0));
        if (t == 1.0) { ++i0; t = 0.0; }
        if (i0 >= n - 1) { i0 = n - 1; t = 0.0; }
        return Tap{i0, t};
    };
    std::vector<Tap> ti(target.nx), tj(target.ny);
    for (std::size_t i = 0; i < target.nx; ++i) ti[i] = tap(axis(s.x0, s.dx, target.xc(i)), s.nx);
    for (std::size_t j = 0; j < target.ny; ++j) tj[j] = tap(axis(s.y0, s.dy, target.yc(j)), s.ny);
    for (std::size_t j = 0; j < target.ny; ++j) {
        const Tap b = tj[j];
        for (std::size_t i = 0; i < target.nx; ++i) {
            const Tap a = ti[i];
            // Cells with weight 0 are not read, so nodata next to an exact
            // copy does not spread.
            double v = (1 - a.t) * (1 - b.t) * value(a.i0, b.i0);
            if (a.t > 0) v += a.t * (1 - b.t) * value(a.i0 + 1, b.i0);
            if (b.t > 0) v += (1 - a.t) * b.t * value(a.i0, b.i0 + 1);
            if (a.t > 0 && b.t > 0) v += a.t * b.t * value(a.i0 + 1, b.i0 + 1);
            out[j * target.nx + i] = v;
        }
    }
    return out;
}

ModelGrid make_model_grid(const Dataset& data, double d0, const std::optional<Extent>& extent, Lattice lattice) {
    // d0 here is the cell size (lattice_cell): the particle spacing for SC.
    const GridLayer& elev = need_grid(data, "elevation");
    const GridLayer& height = need_grid(data, "building_height");
    if (!(d0 > 0) || !std::isfinite(d0)) throw OptionError("particles.d0: must be a positive number, not " + num(d0));
    auto id_it = data.grids.find("building_id");
    const GridLayer* ids = id_it == data.grids.end() ? nullptr : &id_it->second;
    auto src_it = data.grids.find("elevation_source");
    const GridLayer* src = src_it == data.grids.end() ? nullptr : &src_it->second;
    check_layer(elev);
    check_layer(height);
    if (ids) check_layer(*ids);
    if (src) check_layer(*src);

    Extent e = extent.value_or(Extent{elev.spec.x0, elev.spec.y0, elev.spec.x1(), elev.spec.y1()});
    if (!std::isfinite(e.xmin) || !std::isfinite(e.ymin) || !std::isfinite(e.xmax) || !std::isfinite(e.ymax) ||
        !(e.xmax > e.xmin) || !(e.ymax > e.ymin))
        throw OptionError("particles.extent: " + e.text() + " is not a box xmin,ymin,xmax,ymax with xmin < xmax, ymin < ymax");
    check_covers(elev, e);
    check_covers(height, e);
    if (ids) check_covers(*ids, e);
    if (src) check_covers(*src, e);

    // Whole d0 cells inside the extent, from its south-west corner.
    double fx = (e.xmax - e.xmin) / d0, fy = (e.ymax - e.ymin) / d0;
    if (fx * fy > 2e9)
        throw OptionError("particles.d0: " + num(d0) + " m gives " + num(std::floor(fx) * std::floor(fy)) +
                          " particle columns over " + e.text() + "; use a larger d0 or a smaller extent");
    ModelGrid g;
    g.lattice = lattice;
    g.spec.x0 = e.xmin;
    g.spec.y0 = e.ymin;
    g.spec.dx = g.spec.dy = d0;
    g.spec.nx = static_cast<std::size_t>(std::floor(fx + 1e-6));
    g.spec.ny = static_cast<std::size_t>(std::floor(fy + 1e-6));
    if (g.spec.nx == 0 || g.spec.ny == 0)
        throw OptionError("particles.extent: " + e.text() + " is narrower than d0 = " + num(d0) + " m");
    g.i1 = g.spec.nx;
    g.j1 = g.spec.ny;
    g.resampled = !on_lattice(elev.spec, g.spec) || !on_lattice(height.spec, g.spec) ||
                  (ids && !on_lattice(ids->spec, g.spec));

    g.z = resample(elev, g.spec, Resampling::Bilinear);
    check_values(g.z, g.spec, elev.name, "has nodata or NaN", [](double v) { return !std::isfinite(v); });
    g.h = resample(height, g.spec, Resampling::Nearest);
    check_values(g.h, g.spec, height.name, "has nodata, NaN or a negative height",
                 [](double v) { return !(v >= 0) || !std::isfinite(v); });
    g.building.assign(g.size(), 0);
    if (ids) {
        std::vector<double> b = resample(*ids, g.spec, Resampling::Nearest);
        check_values(b, g.spec, ids->name, "has nodata, NaN, a negative or non-integer id",
                     [](double v) { return !(v >= 0) || v > 2147483647.0 || v != std::round(v); });
        for (std::size_t k = 0; k < b.size(); ++k) g.building[k] = static_cast<std::int32_t>(b[k]);
    }
    if (src) {
        // Where the elevation comes from (issue 18 item 7): code 0, no data,
        // is an error like nodata; the others are kept for the report.
        std::vector<double> c = resample(*src, g.spec, Resampling::Nearest);
        check_values(c, g.spec, src->name, "has nodata, NaN or a code other than 0 .. 4",
                     [](double v) { return !(v >= 0 && v <= 4) || v != std::round(v); });
        check_values(c, g.spec, src->name, "says there is no elevation data (code 0)",
                     [](double v) { return v == kSourceNoData; });
        g.source.resize(c.size());
        for (std::size_t k = 0; k < c.size(); ++k) g.source[k] = static_cast<std::uint8_t>(c[k]);
    }
    return g;
}

// ---------------------------------------------------------------------------

BoundaryParticleSampler::BoundaryParticleSampler(double d0, int n0, Lattice lattice)
    : d0_(d0), n0_(n0), lattice_(lattice), layer_(lattice == Lattice::SC ? d0 : bcc_cube_side(d0)),
      radius_(lattice == Lattice::SC ? n0 : 2 * n0) {
    if (!(d0 > 0) || !std::isfinite(d0)) throw OptionError("particles.d0: must be a positive number, not " + num(d0));
    if (n0 < 1) throw OptionError("particles.n0: the boundary thickness must be at least 1 layer, not " + std::to_string(n0));
}

std::vector<double> BoundaryParticleSampler::neighbourhood_min(const std::vector<double>& Z, std::size_t nx,
                                                               std::size_t ny, int r) {
    // The min over a rectangle is the min over its columns of the min over
    // its rows; clipping the rectangle to the grid keeps that true.
    const auto R = static_cast<std::size_t>(r);
    std::vector<double> rows(Z.size()), out(Z.size());
    for (std::size_t j = 0; j < ny; ++j) {
        const double* z = Z.data() + j * nx;
        double* o = rows.data() + j * nx;
        for (std::size_t i = 0; i < nx; ++i) {
            std::size_t a = i >= R ? i - R : 0, b = std::min(nx - 1, i + R);
            double m = z[a];
            for (std::size_t q = a + 1; q <= b; ++q) m = std::min(m, z[q]);
            o[i] = m;
        }
    }
    for (std::size_t j = 0; j < ny; ++j) {
        std::size_t a = j >= R ? j - R : 0, b = std::min(ny - 1, j + R);
        double* o = out.data() + j * nx;
        std::copy(rows.data() + a * nx, rows.data() + (a + 1) * nx, o);
        for (std::size_t q = a + 1; q <= b; ++q) {
            const double* s = rows.data() + q * nx;
            for (std::size_t i = 0; i < nx; ++i) o[i] = std::min(o[i], s[i]);
        }
    }
    return out;
}

std::vector<std::uint32_t> BoundaryParticleSampler::column_counts(const ModelGrid& g) const {
    if (g.lattice != lattice_) throw Error("particles: the model grid's lattice is not the sampler's");
    const std::size_t n = g.size(), nx = g.spec.nx, ny = g.spec.ny, r = static_cast<std::size_t>(radius_);
    std::vector<double> Z(n);
    for (std::size_t k = 0; k < n; ++k) Z[k] = g.top(k);
    // The neighbourhood reaches n0 columns beyond the model's edge, where the
    // solid continues as ModelGrid::beyond says: pad the grid with it.
    const std::size_t px = nx + 2 * r, py = ny + 2 * r;
    std::vector<double> padded(px * py);
    for (std::size_t jp = 0; jp < py; ++jp)
        for (std::size_t ip = 0; ip < px; ++ip) {
            const bool in = ip >= r && ip < nx + r && jp >= r && jp < ny + r;
            const std::size_t i = std::clamp(ip, r, nx + r - 1) - r, j = std::clamp(jp, r, ny + r - 1) - r;
            const std::size_t k = j * nx + i;
            padded[jp * px + ip] = in ? Z[k] : g.beyond(k);
        }
    const std::vector<double> mp = neighbourhood_min(padded, px, py, radius_);
    std::vector<double> m(n);
    for (std::size_t j = 0; j < ny; ++j)
        std::copy(mp.begin() + static_cast<std::ptrdiff_t>((j + r) * px + r),
                  mp.begin() + static_cast<std::ptrdiff_t>((j + r) * px + r + nx), m.begin() + static_cast<std::ptrdiff_t>(j * nx));
    std::vector<std::uint32_t> counts(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (!g.is_column(k % nx, k / nx)) {
            counts[k] = 0;  // bcc: a cell between columns
            continue;
        }
        // Paper 2.(1)b: a = 0 .. floor((Z - min_N Z) / d0 + 1/2) + (n0 - 1)
        // (bcc: the layer spacing a for d0).
        double layers = std::floor((Z[k] - m[k]) / layer_ + 0.5);
        if (layers > kMaxLayers) {
            std::size_t i = k % g.spec.nx, j = k / g.spec.nx;
            throw InputError("the boundary column at (" + num(g.spec.xc(i)) + ", " + num(g.spec.yc(j)) +
                             ") would need " + num(layers) + " particle layers (Z = " + num(Z[k]) +
                             " m, neighbourhood minimum " + num(m[k]) +
                             " m): check the elevation and building_height grids");
        }
        counts[k] = static_cast<std::uint32_t>(layers) + static_cast<std::uint32_t>(n0_);
    }
    return counts;
}

std::size_t BoundaryParticleSampler::sample(const ModelGrid& g, const std::vector<std::uint32_t>& counts,
                                            ParticleData& out, std::uint64_t& next_id,
                                            const std::function<void(std::size_t)>& progress) const {
    std::size_t n = 0;
    for (auto c : counts) n += c;
    const std::size_t q0 = grow(out, n);
    std::size_t q = q0;
    ProgressTick tick{progress};
    for (std::size_t j = 0; j < g.spec.ny; ++j) {
        const double y = g.spec.yc(j);
        for (std::size_t i = 0; i < g.spec.nx; ++i) {
            const std::size_t k = j * g.spec.nx + i;
            const double x = g.spec.xc(i), Z = g.top(k);
            // Particles of a building column above its ground surface belong
            // to the building; those below (closing the wall into the ground)
            // to the ground.
            const double ground = g.z[k];
            const std::int32_t b = g.h[k] > 0 ? g.building[k] : kGroundGroup;
            // The top particle's depth below Z: d0/2 (SC); a/4 (A), 3a/4 (B).
            const double top = lattice_ == Lattice::SC ? 0.5 * d0_ : (g.is_b(i) ? 0.75 : 0.25) * layer_;
            for (std::uint32_t a = 0; a < counts[k]; ++a) {
                const double z = Z - top - a * layer_;
                out.x[q + a] = x;
                out.y[q + a] = y;
                out.z[q + a] = z;
                out.kind[q + a] = kBoundary;
                out.id[q + a] = next_id++;
                out.group[q + a] = z > ground ? b : kGroundGroup;
            }
            boundary_normals(g, i, j, out.z.data() + q, counts[k], out.normal_x.data() + q, out.normal_y.data() + q,
                             out.normal_z.data() + q);
            q += counts[k];
        }
        tick(q - q0);
    }
    if (progress) progress(n);
    return n;
}

void boundary_normals(const ModelGrid& g, std::size_t i, std::size_t j, const double* zp, std::size_t n,
                      double* vx, double* vy, double* vz) {
    if (n == 0) return;
    const GridSpec& s = g.spec;
    const double d0 = s.dx, eps = 1e-6 * d0;
    const long nx = static_cast<long>(s.nx), ny = static_cast<long>(s.ny);
    const long ci = static_cast<long>(i), cj = static_cast<long>(j);
    const double Zc = g.top(j * s.nx + i);
    // The top of column (a, b), beyond the edge as ModelGrid::beyond says.
    auto top_at = [&](long a, long b) {
        const bool in = a >= 0 && b >= 0 && a < nx && b < ny;
        const auto k = static_cast<std::size_t>(std::clamp(b, 0L, ny - 1) * nx + std::clamp(a, 0L, nx - 1));
        return in ? g.top(k) : g.beyond(k);
    };
    // Horizontal offset from the column centre to the nearest point of a
    // column `d` columns away: (|d| - 1/2) d0 towards it.
    auto offset = [&](long d) { return d == 0 ? 0.0 : (d > 0 ? (d - 0.5) * d0 : (d + 0.5) * d0); };
    struct Candidate { double dx, dy, top; };
    // Lower columns only: a column whose top is not below Z_c is farther than
    // the column's own top for every particle of it.
    thread_local std::vector<Candidate> cand;
    thread_local std::vector<double> best;
    cand.clear();
    best.assign(n, 0.0);
    double farthest = 0;
    for (std::size_t a = 0; a < n; ++a) {
        best[a] = Zc - zp[a];
        farthest = std::max(farthest, best[a]);
    }
    auto dist = [](const Candidate& c, double z) {
        const double dz = std::max(0.0, c.top - z);
        return std::sqrt(c.dx * c.dx + c.dy * c.dy + dz * dz);
    };
    // Rings of columns at Chebyshev distance k are at least (k - 1/2) d0 away.
    for (long k = 1; (static_cast<double>(k) - 0.5) * d0 <= farthest + eps; ++k) {
        auto visit = [&](long a, long b) {
            const double t = top_at(a, b);
            if (!(t < Zc)) return;
            const Candidate c{offset(a - ci), offset(b - cj), t};
            cand.push_back(c);
        };
        const std::size_t before = cand.size();
        for (long a = ci - k; a <= ci + k; ++a) visit(a, cj - k), visit(a, cj + k);
        for (long b = cj - k + 1; b <= cj + k - 1; ++b) visit(ci - k, b), visit(ci + k, b);
        if (cand.size() == before) continue;
        farthest = 0;
        for (std::size_t a = 0; a < n; ++a) {
            for (std::size_t c = before; c < cand.size(); ++c) best[a] = std::min(best[a], dist(cand[c], zp[a]));
            farthest = std::max(farthest, best[a]);
        }
    }
    // Among the nearest (within eps): largest z component, then smallest x, then smallest y.
    auto better = [eps](double ax, double ay, double az, double bx, double by, double bz) {
        if (std::abs(az - bz) > eps) return az > bz;
        if (std::abs(ax - bx) > eps) return ax < bx;
        return ay < by - eps;
    };
    for (std::size_t a = 0; a < n; ++a) {
        double bx = 0, by = 0, bz = Zc - zp[a];  // the column's own top
        bool own_near = bz <= best[a] + eps;
        bool have = own_near;
        for (const Candidate& c : cand) {
            if (dist(c, zp[a]) > best[a] + eps) continue;
            const double cz = std::max(0.0, c.top - zp[a]);
            if (!have || better(c.dx, c.dy, cz, bx, by, bz)) {
                bx = c.dx, by = c.dy, bz = cz;
                have = true;
            }
        }
        vx[a] = bx;
        vy[a] = by;
        vz[a] = bz;
    }
}

// ---------------------------------------------------------------------------

FluidRegion FluidRegion::parse(const std::string& text, Form form, const std::string& option) {
    const char* last = form == Form::Surface ? "surface_z" : "depth";
    std::vector<double> v = parse_real_list(text, option);
    if (v.size() != 5)
        throw OptionError(option + ": '" + text + "' must be five numbers xmin,ymin,xmax,ymax," + last);
    FluidRegion r;
    r.form = form;
    r.box = {v[0], v[1], v[2], v[3]};
    r.value = v[4];
    r.text = text;
    if (!(r.box.xmax > r.box.xmin) || !(r.box.ymax > r.box.ymin))
        throw OptionError(option + ": '" + text + "' needs xmin < xmax and ymin < ymax");
    if (form == Form::Depth && !(r.value > 0))
        throw OptionError(option + ": '" + text + "': the depth must be positive");
    return r;
}

std::string add_side_walls(ModelGrid& g, const std::string& sides, double top, int thickness,
                           const std::string& option) {
    bool on[4] = {false, false, false, false};  // x- x+ y- y+
    const char* names[4] = {"x-", "x+", "y-", "y+"};
    std::string w;
    std::istringstream in(sides);
    while (std::getline(in, w, ',')) {
        std::istringstream words(w);
        std::string side;
        while (words >> side) {
            int k = -1;
            for (int a = 0; a < 4; ++a)
                if (side == names[a]) k = a;
            if (k < 0) throw OptionError(option + ": unknown side '" + side + "' (any of x- x+ y- y+)");
            on[k] = true;
        }
    }
    if (!std::isfinite(top)) throw OptionError(option + ": the walls' top must be a finite elevation");
    std::string out;
    for (int a = 0; a < 4; ++a)
        if (on[a]) {
            if (!out.empty()) out += ' ';
            out += names[a];
        }
    // The walls stand outside the extent: the grid grows by `thickness`
    // columns on each walled side, so that the walls' inner faces are the
    // extent's edges and every column of the extent stays as it was.
    const std::size_t t = static_cast<std::size_t>(thickness);
    const std::size_t wx0 = on[0] ? t : 0, wx1 = on[1] ? t : 0, wy0 = on[2] ? t : 0, wy1 = on[3] ? t : 0;
    const std::size_t nx = g.spec.nx, ny = g.spec.ny, NX = nx + wx0 + wx1, NY = ny + wy0 + wy1;
    ModelGrid w2;
    w2.spec = g.spec;
    w2.spec.nx = NX;
    w2.spec.ny = NY;
    w2.spec.x0 = g.spec.x0 - static_cast<double>(wx0) * g.spec.dx;
    w2.spec.y0 = g.spec.y0 - static_cast<double>(wy0) * g.spec.dy;
    w2.resampled = g.resampled;
    w2.lattice = g.lattice;
    // A wall is ground at the wall top, not a building.
    w2.z.assign(NX * NY, top);
    w2.h.assign(NX * NY, 0.0);
    w2.building.assign(NX * NY, 0);
    if (!g.source.empty()) w2.source.assign(NX * NY, kSourceData);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t k = j * nx + i, K = (j + wy0) * NX + i + wx0;
            w2.z[K] = g.z[k];
            w2.h[K] = g.h[k];
            w2.building[K] = g.building[k];
            if (!g.source.empty()) w2.source[K] = g.source[k];
        }
    w2.i0 = g.i0 + wx0;
    w2.i1 = g.i1 + wx0;
    w2.j0 = g.j0 + wy0;
    w2.j1 = g.j1 + wy0;
    g = std::move(w2);
    return out;
}

FluidParticleSampler::FluidParticleSampler(double d0, double clearance_d0, Lattice lattice)
    : d0_(d0), lattice_(lattice), layer_(lattice == Lattice::SC ? d0 : 0.5 * bcc_cube_side(d0)) {
    clearance_ = clearance_d0 * layer_;
    // Columns are d0 apart, so a fluid particle can only come within d0/2 of
    // a boundary particle of its own column, whose top particle is d0/2 below Z.
    if (!(clearance_d0 >= 0) || !std::isfinite(clearance_d0))
        throw OptionError("particles.fluid-clearance: must be at least 0 (in units of d0: the lowest fluid particle's "
                          "centre at or above the ground or roof, so that none is within d0/2 of the boundary), not " +
                          num(clearance_d0));
}

FluidParticleSampler::Columns FluidParticleSampler::columns(const ModelGrid& g,
                                                            const std::vector<FluidRegion>& regions) const {
    if (regions.size() > 65535) throw OptionError("particles: more than 65535 fluid regions");
    const GridSpec& s = g.spec;
    Columns c;
    c.region.assign(g.size(), 0);
    c.count.assign(g.size(), 0);
    c.per_region.assign(regions.size(), 0);
    c.figures.assign(regions.size(), {});
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const FluidRegion& fr = regions[r];
        RegionFigures& f = c.figures[r];
        std::size_t inside = 0;
        std::size_t i_lo = s.nx, i_hi = 0, j_lo = s.ny, j_hi = 0;
        // Column centres xc(i) in [xmin, xmax): from about (xmin - x0)/d0 - 1/2,
        // one early so that rounding cannot skip a centre on the edge.
        // Clamped to [0, n] before the cast (a box far outside the model).
        auto first = [](double lo, double c0, double d, std::size_t n) {
            double f = std::clamp(std::ceil((lo - c0) / d - 0.5) - 1.0, 0.0, static_cast<double>(n));
            return static_cast<std::size_t>(f);
        };
        for (auto j = first(fr.box.ymin, s.y0, s.dy, s.ny); j < s.ny && s.yc(j) < fr.box.ymax; ++j) {
            if (s.yc(j) < fr.box.ymin) continue;
            for (auto i = first(fr.box.xmin, s.x0, s.dx, s.nx); i < s.nx && s.xc(i) < fr.box.xmax; ++i) {
                if (s.xc(i) < fr.box.xmin || !g.in_extent(i, j)) continue;  // no water in the walls
                const std::size_t k = j * s.nx + i;
                ++inside;
                i_lo = std::min(i_lo, i), i_hi = std::max(i_hi, i), j_lo = std::min(j_lo, j), j_hi = std::max(j_hi, j);
                if (c.region[k] != 0) continue;  // an earlier region has it
                const double S = fr.surface(g, k), depth = S - g.top(k);
                if (!(depth > 0)) continue;  // dry: a roof above the water
                // Levels S - (m + 1/2) d0 >= Z + clearance (1e-9 d0 for rounding);
                // bcc: half-layers Z + (n + 1/2) a/2 <= S - clearance, the same count.
                double levels = std::floor((depth - clearance_) / layer_ - 0.5 + 1e-9);
                if (levels > kMaxLayers)
                    throw OptionError("fluid region '" + fr.text + "' would stack " + num(levels) +
                                      " particles in a column at (" + num(s.xc(i)) + ", " + num(s.yc(j)) + ")");
                const auto n = levels < 0 ? 0u : static_cast<std::uint32_t>(levels) + 1;
                // bcc: half-layers n = 0, 2, .. in B columns, 1, 3, .. in A columns, none between columns.
                const std::uint32_t particles = lattice_ == Lattice::SC ? n
                                                : !g.is_column(i, j)    ? 0u
                                                : g.is_b(i)             ? (n + 1) / 2
                                                                        : n / 2;
                c.region[k] = static_cast<std::uint16_t>(r + 1);
                c.count[k] = particles;
                c.per_region[r] += particles;
                // What was asked here and what is made.
                if (f.open_columns++ == 0) f.layers_min = f.layers_max = n;
                f.layers_min = std::min(f.layers_min, n), f.layers_max = std::max(f.layers_max, n);
                f.surface_min = std::min(f.surface_min, S), f.surface_max = std::max(f.surface_max, S);
                f.depth_asked_min = std::min(f.depth_asked_min, depth);
                f.depth_asked_max = std::max(f.depth_asked_max, depth);
                f.volume_asked += depth * s.dx * s.dy;
                const double diff = n * layer_ - depth;
                if (std::abs(diff) > std::abs(f.largest_difference)) f.largest_difference = diff;
            }
        }
        f.columns = inside;
        if (inside > 0)
            f.made_box = {s.x0 + static_cast<double>(i_lo) * s.dx, s.y0 + static_cast<double>(j_lo) * s.dy,
                          s.x0 + static_cast<double>(i_hi + 1) * s.dx, s.y0 + static_cast<double>(j_hi + 1) * s.dy};
        const std::string what = fr.form == FluidRegion::Form::Surface ? "fluid-box" : "fluid-depth";
        if (inside == 0)
            throw OptionError("particles." + what + ": '" + fr.text + "' holds no particle column of the model " +
                              Extent{s.x0 + static_cast<double>(g.i0) * s.dx, s.y0 + static_cast<double>(g.j0) * s.dy,
                                     s.x0 + static_cast<double>(g.i1) * s.dx, s.y0 + static_cast<double>(g.j1) * s.dy}
                                  .text());
        if (c.per_region[r] == 0)
            throw OptionError("particles." + what + ": '" + fr.text + "' makes no fluid particle: its water surface is "
                              "less than the clearance (" + num(clearance_) + " m) above the ground or roofs "
                              "everywhere in the box (or an earlier region took every column)");
        c.total += c.per_region[r];
    }
    return c;
}

std::size_t FluidParticleSampler::sample(const ModelGrid& g, const std::vector<FluidRegion>& regions,
                                         const Columns& c, ParticleData& out, std::uint64_t& next_id,
                                         const std::function<void(std::size_t)>& progress) const {
    const std::size_t q0 = grow(out, c.total);
    std::size_t q = q0;
    ProgressTick tick{progress};
    for (std::size_t j = 0; j < g.spec.ny; ++j) {
        tick(q - q0);
        const double y = g.spec.yc(j);
        for (std::size_t i = 0; i < g.spec.nx; ++i) {
            const std::size_t k = j * g.spec.nx + i;
            if (c.region[k] == 0) continue;
            const double x = g.spec.xc(i), S = regions[c.region[k] - 1].surface(g, k);
            const auto group = static_cast<std::int32_t>(c.region[k]);
            // bcc: from the solid surface up, Z + a/4 + m a (B), Z + 3a/4 + m a (A).
            const double a = 2 * layer_, bottom = g.top(k) + (g.is_b(i) ? 0.25 : 0.75) * a;
            for (std::uint32_t m = 0; m < c.count[k]; ++m, ++q) {
                out.x[q] = x;
                out.y[q] = y;
                out.z[q] = lattice_ == Lattice::SC ? S - (m + 0.5) * d0_ : bottom + m * a;
                out.kind[q] = kFluid;
                out.id[q] = next_id++;
                out.group[q] = group;
                out.normal_x[q] = out.normal_y[q] = out.normal_z[q] = 0;
            }
        }
    }
    if (progress) progress(c.total);
    return c.total;
}

}  // namespace cmd::particles
