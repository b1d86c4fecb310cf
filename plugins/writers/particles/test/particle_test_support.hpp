#pragma once
// Helpers for the particles writer tests: in-memory datasets, running the
// plugin loaded through the registry (CMDHUB_PLUGIN_PATH, as cmdconvert
// does), reading the file back, and the brute-force reference.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cmdhub/dataset.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"

namespace pt {

namespace fs = std::filesystem;
using Options = std::vector<std::pair<std::string, std::string>>;

inline cmd::GridSpec spec(std::size_t nx, std::size_t ny, double d, double x0 = 0, double y0 = 0) {
    cmd::GridSpec s;
    s.x0 = x0;
    s.y0 = y0;
    s.dx = s.dy = d;
    s.nx = nx;
    s.ny = ny;
    return s;
}

inline cmd::Dataset city(const cmd::GridLayer& z, const cmd::GridLayer& h, const cmd::GridLayer* id = nullptr) {
    cmd::Dataset d;
    d.grids["elevation"] = z;
    d.grids["elevation"].name = "elevation";
    d.grids["building_height"] = h;
    d.grids["building_height"].name = "building_height";
    if (id) {
        d.grids["building_id"] = *id;
        d.grids["building_id"].name = "building_id";
    }
    return d;
}

// Files of one test process live in a folder of their own, removed at exit.
inline fs::path scratch_dir() {
    return fs::temp_directory_path() / ("cmd_particles_test_" + std::to_string(::getpid()));
}
inline fs::path scratch(const std::string& name) {
    fs::create_directories(scratch_dir());
    return scratch_dir() / name;
}
struct ScratchCleanup {
    ~ScratchCleanup() {
        std::error_code ec;
        fs::remove_all(scratch_dir(), ec);
    }
};
inline ScratchCleanup scratch_cleanup;

struct Run {
    cmd::ParticleData p;
    cmd::ParticleAttributes attr;
    nlohmann::json report;
    fs::path file;
};

// The writer's tests of the paper's rule (SPEC 9) run on its simple cubic
// lattice: `lattice sc` unless the options name a lattice or a transect (sc
// anyway). The bcc lattice, the 3D default, has its own tests
// (test_particles_bcc.cpp), which pass `lattice bcc`.
inline void set_options(cmd::OptionSet& set, const Options& opts) {
    bool named = false;
    for (const auto& [k, v] : opts) named = named || k == "lattice" || k == "transect";
    if (!named) set.set("lattice", "sc");
    for (const auto& [k, v] : opts) set.set(k, v);
}

// Writes `data` with the registry's `particles` writer and reads it back.
inline Run run_writer(const cmd::Dataset& data, const Options& opts, const std::string& name) {
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto writer = reg.writer("particles");
    cmd::OptionSet set("particles");
    writer->declare_options(set);
    set_options(set, opts);
    cmd::Report report;
    report.quiet = true;
    cmd::Context ctx{report};
    Run r;
    r.file = scratch(name);
    writer->write(data, r.file, ctx);
    r.report = report.json;
    r.p = cmd::read_particle_file(r.file, &r.attr);
    return r;
}

// Runs the writer expecting an error; returns its message ("" if none).
inline std::string write_error(const cmd::Dataset& data, const Options& opts, const fs::path& out) {
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto writer = reg.writer("particles");
    cmd::OptionSet set("particles");
    writer->declare_options(set);
    cmd::Report report;
    report.quiet = true;
    cmd::Context ctx{report};
    try {
        set_options(set, opts);
        writer->write(data, out, ctx);
    } catch (const cmd::Error& e) {
        return e.what();
    }
    return {};
}

// Particles of one kind, gathered per column (i, j) of a d0 lattice from
// (x0, y0), heights sorted from the top.
struct Columns {
    std::size_t nx = 0, ny = 0;
    std::vector<std::vector<double>> z;
    std::vector<std::vector<std::int32_t>> group;
    std::size_t misplaced = 0;  // particles not on a column centre
    std::vector<double>& at(std::size_t i, std::size_t j) { return z[j * nx + i]; }
};

inline Columns by_column(const cmd::ParticleData& p, std::uint8_t kind, const cmd::GridSpec& s) {
    Columns c;
    c.nx = s.nx;
    c.ny = s.ny;
    c.z.resize(s.size());
    c.group.resize(s.size());
    std::vector<std::vector<std::pair<double, std::int32_t>>> tmp(s.size());
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (p.kind[q] != kind) continue;
        double u = (p.x[q] - s.x0) / s.dx - 0.5, v = (p.y[q] - s.y0) / s.dy - 0.5;
        double iu = std::round(u), iv = std::round(v);
        if (std::abs(u - iu) > 1e-9 || std::abs(v - iv) > 1e-9 || iu < 0 || iv < 0 ||
            iu >= static_cast<double>(s.nx) || iv >= static_cast<double>(s.ny)) {
            ++c.misplaced;
            continue;
        }
        tmp[static_cast<std::size_t>(iv) * s.nx + static_cast<std::size_t>(iu)].push_back({p.z[q], p.group[q]});
    }
    for (std::size_t k = 0; k < tmp.size(); ++k) {
        std::sort(tmp[k].begin(), tmp[k].end(), [](auto& a, auto& b) { return a.first > b.first; });
        for (auto& [z, g] : tmp[k]) {
            c.z[k].push_back(z);
            c.group[k].push_back(g);
        }
    }
    return c;
}

inline std::size_t count_kind(const cmd::ParticleData& p, std::uint8_t kind) {
    return static_cast<std::size_t>(std::count(p.kind.begin(), p.kind.end(), kind));
}

// The paper's rule evaluated directly, point by point: the heights of every
// boundary particle of column (i, j), from the top. Heights are surfaces
// (particle schema 2): the top particle stands d0/2 below Z = z + h. The
// neighbourhood reaches beyond the grid, where the nearest edge column's
// ground z (without its building) continues outwards, so that buildings cut
// by the model's edge are closed.
inline std::vector<std::vector<double>> brute_force_boundary(const cmd::GridLayer& z, const cmd::GridLayer& h,
                                                             double d0, int n0) {
    const auto nx = static_cast<long>(z.spec.nx), ny = static_cast<long>(z.spec.ny);
    auto Z = [&](long i, long j) {
        return static_cast<double>(z.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j))) +
               static_cast<double>(h.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j)));
    };
    std::vector<std::vector<double>> out(z.spec.size());
    for (long j = 0; j < ny; ++j)
        for (long i = 0; i < nx; ++i) {
            double m = INFINITY;
            for (long jj = j - n0; jj <= j + n0; ++jj)
                for (long ii = i - n0; ii <= i + n0; ++ii) {
                    const bool in = ii >= 0 && jj >= 0 && ii < nx && jj < ny;
                    const auto ci = static_cast<std::size_t>(std::clamp(ii, 0L, nx - 1));
                    const auto cj = static_cast<std::size_t>(std::clamp(jj, 0L, ny - 1));
                    m = std::min(m, in ? Z(ii, jj) : static_cast<double>(z.at(ci, cj)));
                }
            const long A = static_cast<long>(std::floor((Z(i, j) - m) / d0 + 0.5)) + (n0 - 1);
            for (long a = 0; a <= A; ++a)
                out[static_cast<std::size_t>(j * nx + i)].push_back(Z(i, j) - (static_cast<double>(a) + 0.5) * d0);
        }
    return out;
}

// The normal of a boundary particle at p, by brute force over the whole
// solid: every column's box (its d0 x d0 cell, from its top Z upwards) is
// the closure of the fluid side above it, and beyond the model's edge the
// outward strips and corner quadrants of the edge columns, from `beyond(i,
// j)` upwards. The vector to the nearest point of all of them; among points
// equally near (within 1e-6 d0) the one with the largest z component, then
// the smallest x, then the smallest y component.
struct Vec3 {
    double x = 0, y = 0, z = 0;
};
template <class Top, class Beyond>
Vec3 brute_force_normal(const cmd::GridSpec& s, Top top, Beyond beyond, double px, double py, double pz) {
    const double d0 = s.dx, eps = 1e-6 * d0, inf = INFINITY;
    struct Box {
        double x0, x1, y0, y1, z0;
    };
    std::vector<Box> boxes;
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i) {
            const double x0 = s.x0 + static_cast<double>(i) * d0, y0 = s.y0 + static_cast<double>(j) * d0;
            boxes.push_back({x0, x0 + d0, y0, y0 + d0, top(i, j)});
            // Beyond the edge: the cell's extension outwards on each side it touches.
            const bool w = i == 0, e = i + 1 == s.nx, so = j == 0, no = j + 1 == s.ny;
            const double b = beyond(i, j);
            const double xs[3][2] = {{-inf, x0}, {x0, x0 + d0}, {x0 + d0, inf}};
            const double ys[3][2] = {{-inf, y0}, {y0, y0 + d0}, {y0 + d0, inf}};
            for (int a = 0; a < 3; ++a)
                for (int c = 0; c < 3; ++c) {
                    if (a == 1 && c == 1) continue;
                    if ((a == 0 && !w) || (a == 2 && !e) || (c == 0 && !so) || (c == 2 && !no)) continue;
                    boxes.push_back({xs[a][0], xs[a][1], ys[c][0], ys[c][1], b});
                }
        }
    std::vector<std::pair<double, Vec3>> all;
    double best = inf;
    for (const Box& b : boxes) {
        Vec3 v{std::clamp(px, b.x0, b.x1) - px, std::clamp(py, b.y0, b.y1) - py, std::max(pz, b.z0) - pz};
        const double d = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        all.push_back({d, v});
        best = std::min(best, d);
    }
    Vec3 pick;
    bool have = false;
    for (const auto& [d, v] : all) {
        if (d > best + eps) continue;
        bool better = !have;
        if (have) {
            if (std::abs(v.z - pick.z) > eps) better = v.z > pick.z;
            else if (std::abs(v.x - pick.x) > eps) better = v.x < pick.x;
            else better = v.y < pick.y - eps;
        }
        if (better) pick = v, have = true;
    }
    return pick;
}

}  // namespace pt
