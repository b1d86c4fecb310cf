// physical-case: the physical checks of a tsunami run on a city (issue 9,
// part 4; SPEC 12 "tsunami on a city"), and the CMD files of their cases.
//
//   physical-case make CASE --output CASE.cmd.h5 [--print-particle-options]
//       CASE: city | two-buildings | cut-buildings | paper-city. Writes the Common Modeling
//       Data (grids elevation, building_height, building_id) with the core
//       API; with --print-particle-options prints the `cmdconvert --to
//       particles` options of the case (d0, n0, fluid box) on stdout instead
//       of the summary.
//   physical-case check --cmd CASE.cmd.h5 --model MODEL.h5 --run RUN
//                       [--over ID] [--around ID] [--min-over N] [--min-behind N] [--min-snapshots N]
//       Reads every snapshot of RUN (the run writes one every few steps) and
//       RUN/report.json and checks, printing one line per check and exiting
//       1 when any fails:
//       (a) no fluid particle inside the solid: below the top of the ground
//           or inside a building, where the solid is bounded by the centres
//           of its boundary particles (the grids' column tops on the d0
//           lattice, less d0/2 in a model of particle schema 2), within the
//           model's columns, in any snapshot;
//       (b) mass: fluid ids are unique and a subset of the model's fluid; the
//           fluid count of the last snapshot plus the report's
//           sph.removed_fluid equals the model's, and so does the fluid mass
//           (m = rho0 d0^3 a particle, as the solver sets it); every particle
//           that vanished between two snapshots was last seen within reach of
//           an open side of the domain; boundary particles stay as in the
//           model; the water volume sum(m / rho) (removed particles counted
//           at their last density) stays within 3 % of the initial;
//       (c) with --over ID: fluid is found above that building's roof, and
//           later behind it (downstream, in its shadow); with --around ID:
//           never above that building's roof, found beside it and behind it.
//           Downstream is +x (the cases release the water at the x- end).
//   physical-case strip-group MODEL.h5 OUT.h5 GROUP
//       Copies a model without the boundary particles of GROUP (a building
//       id), to show that check (a) fails when a building is missing.
//   physical-case clip-edges MODEL.h5 OUT.h5
//       Copies a model with each column's boundary particles cut to what the
//       paper's rule with the neighbourhood clipped at the model's edge makes
//       (the writer before issue 15 item 3: buildings cut by the extent open
//       on the cut side), to show that check (a) fails then.
//   physical-case tamper RUN OUT_RUN (drop | drop-and-count)
//       Copies a run with one fluid particle deep inside the water deleted from
//       the middle snapshot on (drop), and also added to the report's
//       sph.removed_fluid (drop-and-count), to show that check (b) fails.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include <fmt/printf.h>

#include "cmdhub/cli.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/dataset.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/particle_file.hpp"

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- arguments

struct Args {
    std::vector<std::string> a;
    std::string take(const std::string& name, const std::string& def = "") {
        auto it = std::find(a.begin(), a.end(), name);
        if (it == a.end()) return def;
        if (it + 1 == a.end()) throw cmd::OptionError(name + " needs a value");
        std::string v = *(it + 1);
        a.erase(it, it + 2);
        return v;
    }
    bool flag(const std::string& name) {
        auto it = std::find(a.begin(), a.end(), name);
        if (it == a.end()) return false;
        a.erase(it);
        return true;
    }
    void done() const {
        if (!a.empty()) throw cmd::OptionError("unknown argument '" + a.front() + "'");
    }
};

// Deterministic pseudo-random in [0, 1) from two integers.
double hash01(long a, long b) {
    unsigned long long h = static_cast<unsigned long long>(a) * 0x9E3779B97F4A7C15ull ^
                           (static_cast<unsigned long long>(b) + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// ---------------------------------------------------------------- cases

struct CaseGrids {
    cmd::Dataset data;
    std::string particle_options;  // for cmdconvert --to particles
    std::string summary;
};

struct Grids {
    cmd::GridLayer *z, *h, *id;
};

Grids new_grids(cmd::Dataset& data, std::size_t nx, std::size_t ny, double d) {
    cmd::GridSpec s;
    s.dx = s.dy = d;
    s.nx = nx;
    s.ny = ny;
    data.meta.crs_epsg = 0;
    auto& z = data.grids["elevation"] = cmd::GridLayer("elevation", s, 0.0f);
    auto& h = data.grids["building_height"] = cmd::GridLayer("building_height", s, 0.0f);
    auto& id = data.grids["building_id"] = cmd::GridLayer("building_id", s, 0.0f);
    id.units = "1";
    return {&z, &h, &id};
}

// A box building over the columns whose centres lie in [x0, x1) x [y0, y1).
void put_building(Grids g, double x0, double y0, double x1, double y1, double height, int id) {
    const auto& s = g.z->spec;
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i)
            if (s.xc(i) >= x0 && s.xc(i) < x1 && s.yc(j) >= y0 && s.yc(j) < y1) {
                g.h->at(i, j) = static_cast<float>(height);
                g.id->at(i, j) = static_cast<float>(id);
            }
}

// A small city on a gentle slope (2 % rising inland, +x): a water mass up to
// z = 6 m (about 5.8 m deep) over x in [2, 14) m, across the whole width,
// against a sea wall (ground at 10 m for x < 2 m); from x = 18 m six box
// buildings 2 .. 9 m high in two columns of three, streets 4 m wide between
// them, open to the model's edges, where the water that leaves is removed
// (at first over the sides y = 0 and 32 m, beside the water mass).
// 40 x 32 m at d0 = 1 m.
CaseGrids make_city() {
    CaseGrids c;
    auto g = new_grids(c.data, 40, 32, 1.0);
    const auto& s = g.z->spec;
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i) {
            const double x = s.xc(i);
            g.z->at(i, j) = static_cast<float>(x < 2 ? 10.0 : 0.02 * x);
        }
    const double xs[2][2] = {{18, 24}, {28, 34}};
    const double ys[3][2] = {{2, 10}, {14, 20}, {24, 30}};
    const double heights[6] = {3, 8, 9, 2, 5, 6};
    int id = 0;
    for (const auto& y : ys)
        for (const auto& x : xs) {
            put_building(g, x[0], y[0], x[1], y[1], heights[id], id + 1);
            ++id;
        }
    c.particle_options = "--particles.d0 1 --particles.n0 2 --particles.fluid-box=0,0,14,32,6";
    c.summary = "city: 40 x 32 m at d0 = 1 m, 2 % slope, sea wall at x < 2 m, water x in [2, 14) m up to z = 6 m, "
                "6 buildings 2 .. 9 m high from x = 18 m";
    return c;
}

// The designed two-building case: flat ground at z = 0; a reservoir walled
// (ground at 10 m) behind (x < 2 m) and on both sides (y < 2 m, y >= 22 m)
// for x < 12 m, water 8 m deep in it; 2 m downstream two buildings side by
// side, 4 m long along the flow, x in [14, 18) m: building 1 low (2 m high,
// y in [3, 10) m) and building 2 tall (20 m, 2.5 times the water depth,
// y in [14, 19) m), a 4 m street between them and 5 m of open ground beside
// the tall one; 4 m behind them a wall across the whole width (ground at
// 10 m for x >= 22 m), so that the water that went around the tall
// building fills in behind it (without the wall the fast flow leaves a dry
// wake there for the whole run). The sides y = 0 and 24 m are open beyond
// the reservoir. 26 x 24 m at d0 = 1 m.
CaseGrids make_two_buildings() {
    CaseGrids c;
    auto g = new_grids(c.data, 26, 24, 1.0);
    const auto& s = g.z->spec;
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i) {
            const double x = s.xc(i), y = s.yc(j);
            const bool wall = x < 2 || x >= 22 || (x < 12 && (y < 2 || y >= 22));
            g.z->at(i, j) = static_cast<float>(wall ? 10.0 : 0.0);
        }
    put_building(g, 14, 3, 18, 10, 2.0, 1);
    put_building(g, 14, 14, 18, 19, 20.0, 2);
    c.particle_options = "--particles.d0 1 --particles.n0 2 --particles.fluid-box=0,0,12,24,8";
    c.summary = "two-buildings: 28 x 24 m at d0 = 1 m, flat, walled reservoir x < 12 m with water 8 m deep; "
                "building 1 low (2 m) and building 2 tall (20 m) at x in [14, 18) m; a wall at x >= 22 m";
    return c;
}

// A model cut out of a town through a building (issue 15 item 3): the grids
// are 40 x 32 m, flat ground at z = 0, building 1 (8 m high) at x in
// [12, 20), y in [0, 8) and building 2 (3 m) at x in [28, 34), y in [12, 18);
// the model is --particles.extent 0,4,40,28, which cuts building 1 along
// y = 4. A water mass 4 m deep over x in [0, 24) (all but building 1, whose
// roof is above it) behind a wall outside the extent's x- side runs down the
// strip, over building 2. The run is periodic across the strip (y), as a
// section of a street grid is: the water at y = 28 stands against y = 4,
// where building 1's cut side is. The writer must close
// that side; an open shell there (the writer before issue 15 item 3, which
// `physical-case clip-edges` reproduces) lets the water into the building.
CaseGrids make_cut_buildings() {
    CaseGrids c;
    auto g = new_grids(c.data, 40, 32, 1.0);
    put_building(g, 12, 0, 20, 8, 8.0, 1);
    put_building(g, 28, 12, 34, 18, 3.0, 2);
    c.particle_options = "--particles.d0 1 --particles.n0 2 --particles.extent=0,4,40,28 "
                         "--particles.fluid-box=0,4,24,28,4 --particles.walls=x-";
    c.summary = "cut-buildings: 40 x 32 m grids at d0 = 1 m, flat, the model y in [4, 28) cutting building 1 (8 m) "
                "along y = 4, building 2 (3 m) whole, water 4 m deep over x in [0, 24) behind a wall";
    return c;
}

// The paper's case (SPEC 9): an 800 x 600 m city at d0 = 1 m. Ground rising
// inland at 2.34 % with 0.3 m swells along the coast; the water mass over the
// first 300 m (the whole 600 m width) up to z = 10 m, 10 m deep at the sea
// end (the slope is chosen so that the fluid count comes near the paper's
// 1,077,670); from x = 320 m a street grid of 40 x 30 m blocks (8 m and 6 m
// streets), each block holding one to four box buildings of several
// heights: houses 6 m, flats 12 m, offices 24 m, a few towers 40 m.
CaseGrids make_paper_city() {
    CaseGrids c;
    auto g = new_grids(c.data, 800, 600, 1.0);
    const auto& s = g.z->spec;
    const double slope = 0.0234;
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i)
            g.z->at(i, j) = static_cast<float>(slope * s.xc(i) + 0.3 * std::sin(2 * M_PI * s.yc(j) / 200.0));
    const double bx = 40, by = 30, street_x = 8, street_y = 6, x_city = 320;
    int id = 0;
    for (long bj = 0; (bj + 1) * by <= 600; ++bj)
        for (long bi = 0; x_city + (bi + 1) * bx <= 800; ++bi) {
            const double x0 = x_city + bi * bx + street_x / 2, x1 = x0 + bx - street_x;
            const double y0 = bj * by + street_y / 2, y1 = y0 + by - street_y;
            const double r = hash01(bi, bj);
            if (r < 0.06) continue;  // an open square
            // Split the block in 1, 2 or 4 lots with 2 m gaps.
            const int nsplit = r < 0.4 ? 1 : (r < 0.75 ? 2 : 4);
            const int nxl = nsplit == 4 ? 2 : nsplit, nyl = nsplit == 4 ? 2 : 1;
            for (int ly = 0; ly < nyl; ++ly)
                for (int lx = 0; lx < nxl; ++lx) {
                    const double w = (x1 - x0 - 2 * (nxl - 1)) / nxl, d = (y1 - y0 - 2 * (nyl - 1)) / nyl;
                    const double lx0 = x0 + lx * (w + 2), ly0 = y0 + ly * (d + 2);
                    const double q = hash01(bi * 7 + lx + 1000, bj * 5 + ly + 2000);
                    const double height = q < 0.45 ? 6 : (q < 0.8 ? 12 : (q < 0.96 ? 24 : 40));
                    put_building(g, lx0, ly0, lx0 + w, ly0 + d, height, ++id);
                }
        }
    c.particle_options = "--particles.d0 1 --particles.n0 2 --particles.fluid-box=0,0,300,600,10";
    c.summary = "paper-city: 800 x 600 m at d0 = 1 m, slope 2.34 %, " + std::to_string(id) +
                " buildings 6 .. 40 m high from x = 320 m, water x in [0, 300) m up to z = 10 m";
    return c;
}

int make(Args args) {
    if (args.a.empty()) throw cmd::OptionError("make: which case? (city, two-buildings, cut-buildings, paper-city)");
    const std::string which = args.a.front();
    args.a.erase(args.a.begin());
    const std::string out = args.take("--output");
    const bool print_opts = args.flag("--print-particle-options");
    args.done();
    if (out.empty()) throw cmd::OptionError("make: --output CASE.cmd.h5 is required");
    CaseGrids c = which == "city"            ? make_city()
                  : which == "two-buildings" ? make_two_buildings()
                  : which == "cut-buildings" ? make_cut_buildings()
                  : which == "paper-city"    ? make_paper_city()
                                             : throw cmd::OptionError("make: unknown case '" + which +
                                                                      "' (city, two-buildings, cut-buildings, paper-city)");
    c.data.meta.provenance.push_back({"generated", "physical-case make " + which, ""});
    cmd::write_cmd_file(c.data, out);
    if (print_opts) std::cout << c.particle_options << "\n";
    else std::cout << "physical-case: " << c.summary << " -> " << out << "\n";
    return 0;
}

// ---------------------------------------------------------------- the solid

// The solid (ground and buildings) as the boundary particles' centres bound
// it: the top particles' heights on the lattice of column centres, Z = z + h
// less `below` (d0/2 in a model of particle schema 2, where the grids' Z is
// the solid surface; 0 in a version-1 model, whose top particles stand at Z).
// A point is inside when the four column centres around it all have a top
// above it; it is inside building B when those four columns all belong to B.
struct Solid {
    cmd::GridSpec s;
    std::vector<double> top;
    std::vector<int> building;  // 0 ground
    std::map<int, double> roof;
    struct Box {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;  // column centres
    };
    std::map<int, Box> box;

    Solid(const cmd::Dataset& d, double below, const cmd::ParticleData& model) {
        auto need = [&](const char* n) -> const cmd::GridLayer& {
            auto it = d.grids.find(n);
            if (it == d.grids.end()) throw cmd::InputError(std::string("CMD file has no '") + n + "' grid");
            return it->second;
        };
        const auto& z = need("elevation");
        const auto& h = need("building_height");
        const auto& id = need("building_id");
        s = z.spec;
        if (!(h.spec == s) || !(id.spec == s)) throw cmd::InputError("CMD grids are not on one lattice");
        top.resize(s.size());
        building.resize(s.size());
        for (std::size_t j = 0; j < s.ny; ++j)
            for (std::size_t i = 0; i < s.nx; ++i) {
                const std::size_t k = j * s.nx + i;
                top[k] = z.values[k] + (h.values[k] > 0 ? h.values[k] : 0.0f) - below;
                building[k] = h.values[k] > 0 ? static_cast<int>(std::lround(id.values[k])) : 0;
                if (building[k]) {
                    auto& b = box[building[k]];
                    b.xmin = std::min(b.xmin, s.xc(i));
                    b.xmax = std::max(b.xmax, s.xc(i));
                    b.ymin = std::min(b.ymin, s.yc(j));
                    b.ymax = std::max(b.ymax, s.yc(j));
                    roof[building[k]] = std::max(roof[building[k]], top[k]);
                }
            }
        crop_to(model);
    }
    // The grid's columns that are columns of the model: [ci0, ci1) x [cj0, cj1)
    // (a model cut out of the grid by --particles.extent has nothing beyond
    // its extent, so the grid there says nothing about it).
    long ci0 = 0, ci1 = 0, cj0 = 0, cj1 = 0;
    void crop_to(const cmd::ParticleData& model) {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (std::size_t i = 0; i < model.size(); ++i)
            if (model.kind[i] == cmd::kBoundary) {
                xmin = std::min(xmin, model.x[i]), xmax = std::max(xmax, model.x[i]);
                ymin = std::min(ymin, model.y[i]), ymax = std::max(ymax, model.y[i]);
            }
        auto col = [](double v, double o, double d) { return static_cast<long>(std::floor((v - o) / d)); };
        ci0 = std::max(0L, col(xmin, s.x0, s.dx)), ci1 = std::min(static_cast<long>(s.nx), col(xmax, s.x0, s.dx) + 1);
        cj0 = std::max(0L, col(ymin, s.y0, s.dy)), cj1 = std::min(static_cast<long>(s.ny), col(ymax, s.y0, s.dy) + 1);
    }
    // The four columns around (x, y) are all columns of the model: their lower-left index, or false.
    bool around(double x, double y, long& i0, long& j0) const {
        i0 = static_cast<long>(std::floor((x - s.x0) / s.dx - 0.5));
        j0 = static_cast<long>(std::floor((y - s.y0) / s.dy - 0.5));
        return i0 >= ci0 && j0 >= cj0 && i0 + 1 < ci1 && j0 + 1 < cj1;
    }
    // -1: not inside; 0: inside the ground (or a wall, or several buildings); B: inside building B.
    int inside(double x, double y, double z) const {
        long i0 = 0, j0 = 0;
        if (!around(x, y, i0, j0)) return -1;
        double tmin = 1e300;
        int b = -2;
        for (long j = j0; j <= j0 + 1; ++j)
            for (long i = i0; i <= i0 + 1; ++i) {
                const std::size_t k = static_cast<std::size_t>(j) * s.nx + static_cast<std::size_t>(i);
                tmin = std::min(tmin, top[k]);
                b = b == -2 ? building[k] : (b == building[k] ? b : 0);
            }
        return z < tmin ? b : -1;
    }
};

// ---------------------------------------------------------------- runs

std::vector<fs::path> snapshots(const fs::path& run) { return cmd::snapshot_files(run); }

nlohmann::json read_json(const fs::path& p) {
    std::ifstream f(p);
    if (!f) throw cmd::InputError(p.string() + ": cannot open");
    try {
        return nlohmann::json::parse(f);
    } catch (const nlohmann::json::exception& e) {
        throw cmd::InputError(p.string() + ": " + e.what());
    }
}

// The solver option `key` as cmdsolve's report lists it (text), or "".
std::string solver_option(const nlohmann::json& rep, const std::string& key) {
    const auto& o = rep.at("solver").at("options");
    if (!o.contains(key)) return "";
    const auto& v = o.at(key);
    return v.is_string() ? v.get<std::string>() : v.dump();
}

struct Checks {
    int failed = 0;
    void result(bool ok, const std::string& what) {
        std::cout << (ok ? "PASS " : "FAIL ") << what << "\n";
        if (!ok) ++failed;
    }
};

int check(Args args) {
    const fs::path cmd_path = args.take("--cmd"), model_path = args.take("--model"), run = args.take("--run");
    const int over = static_cast<int>(cmd::parse_integer(args.take("--over", "0"), "--over"));
    const int around = static_cast<int>(cmd::parse_integer(args.take("--around", "0"), "--around"));
    const long min_over = cmd::parse_integer(args.take("--min-over", "10"), "--min-over");
    const long min_behind = cmd::parse_integer(args.take("--min-behind", "3"), "--min-behind");
    const long min_snaps = cmd::parse_integer(args.take("--min-snapshots", "20"), "--min-snapshots");
    args.done();
    if (cmd_path.empty() || model_path.empty() || run.empty())
        throw cmd::OptionError("check: --cmd, --model and --run are required");

    cmd::ParticleAttributes mattr;
    const cmd::ParticleData model = cmd::read_particle_file(model_path, &mattr);
    const Solid solid(cmd::read_cmd_file(cmd_path), mattr.schema_version >= 2 ? 0.5 * mattr.d0 : 0.0, model);
    const nlohmann::json rep = read_json(run / "report.json");
    const auto& sph = rep.at("sph");
    const double d0 = mattr.d0;
    if (std::abs(solid.s.dx - d0) > 1e-9 * d0 || std::abs(solid.s.dy - d0) > 1e-9 * d0)
        throw cmd::InputError(cmd_path.string() + ": grids are not at the model's d0 (give grids on the d0 lattice)");
    const double rho0 = cmd::parse_real(solver_option(rep, "fluid.rho0"), "fluid.rho0");
    const double m = rho0 * d0 * d0 * d0;  // the solver's particle mass (3D)
    const std::string open_text = solver_option(rep, "domain.open");
    const auto dmin = cmd::parse_real_list(solver_option(rep, "domain.min"), "domain.min");
    const auto dmax = cmd::parse_real_list(solver_option(rep, "domain.max"), "domain.max");
    if (dmin.size() != 3 || dmax.size() != 3)
        throw cmd::InputError("check: the case must give [domain] min and max (the open sides' positions)");
    bool open[6] = {};
    {
        std::istringstream in(open_text);
        const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
        for (std::string w; in >> w;)
            for (int k = 0; k < 6; ++k)
                if (w == names[k]) open[k] = true;
    }
    // Distance from a point to the nearest open side of the domain (inf: none open).
    auto to_open = [&](double x, double y, double z) {
        const double p[3] = {x, y, z};
        double d = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            if (open[2 * a]) d = std::min(d, p[a] - dmin[a]);
            if (open[2 * a + 1]) d = std::min(d, dmax[a] - p[a]);
        }
        return d;
    };

    auto nearest_open = [&](double x, double y, double z) {
        const double p[3] = {x, y, z};
        const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
        double d = std::numeric_limits<double>::infinity();
        std::string n = "none";
        for (int a = 0; a < 6; ++a) {
            if (!open[a]) continue;
            const double e = a % 2 ? dmax[a / 2] - p[a / 2] : p[a / 2] - dmin[a / 2];
            if (e < d) {
                d = e;
                n = names[a];
            }
        }
        return n;
    };

    // The model.
    std::unordered_map<std::uint64_t, std::size_t> model_boundary;  // id -> index
    std::set<std::uint64_t> model_fluid;
    for (std::size_t i = 0; i < model.size(); ++i) {
        if (model.kind[i] == cmd::kFluid) model_fluid.insert(model.id[i]);
        else model_boundary[model.id[i]] = i;
    }
    const std::size_t n0f = model_fluid.size();

    const auto snaps = snapshots(run);
    Checks C;
    std::cout << "physical-case check: " << run.string() << ": " << snaps.size() << " snapshots, model " << n0f
              << " fluid and " << model_boundary.size() << " boundary particles, open sides '" << open_text << "'\n";

    // (a)
    std::size_t inside_count = 0, inside_snaps = 0;
    std::string first_inside;
    double closest = std::numeric_limits<double>::infinity();  // closest fluid approach below a column top, m
    // (b)
    bool ids_ok = true, boundary_ok = true, vanish_ok = true;
    std::string ids_msg, boundary_msg, vanish_msg;
    std::size_t vanished_total = 0;
    double worst_reach_used = 0;  // largest (distance to open side / allowed reach) of a vanished particle
    double vol0 = 0, vol_removed = 0, worst_vol = 0;
    std::size_t last_fluid = 0;
    double dt_snap_max = 0;
    std::map<std::string, std::size_t> removed_at;  // nearest open side of each vanished particle
    double next_summary = 0;
    // (c)
    struct Flow {
        std::size_t above_max = 0, behind_max = 0, beside_max = 0;
        double t_above = -1, t_behind = -1, t_beside = -1, t_behind_after_above = -1;
    } fo, fa;
    std::string flow_line;  // this snapshot's counts, for the summary
    auto flow_counts = [&](int b, const cmd::ParticleData& p, double t, Flow& f) {
        if (!b) return;
        if (!solid.box.count(b)) throw cmd::InputError("check: no building " + std::to_string(b) + " in the CMD grids");
        const auto& B = solid.box.at(b);
        const double roof = solid.roof.at(b), hd = 0.5 * d0;
        std::size_t above = 0, behind = 0, beside = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] != cmd::kFluid) continue;
            const double x = p.x[i], y = p.y[i], z = p.z[i];
            const bool in_x = x >= B.xmin - hd && x <= B.xmax + hd, in_y = y >= B.ymin - hd && y <= B.ymax + hd;
            if (in_x && in_y && z > roof) ++above;
            // Behind: up to 4 m downstream of the back wall, in the inner part of the shadow.
            if (x > B.xmax + hd && x <= B.xmax + hd + 4 && y >= B.ymin + d0 && y <= B.ymax - d0) ++behind;
            // Beside: along the building, within 2.5 m of a side wall, below the roof.
            if (x >= B.xmin && x <= B.xmax && z < roof &&
                ((y > B.ymax + hd && y <= B.ymax + hd + 2.5) || (y < B.ymin - hd && y >= B.ymin - hd - 2.5)))
                ++beside;
        }
        flow_line += "; building " + std::to_string(b) + ": " + std::to_string(above) + " above, " +
                     std::to_string(beside) + " beside, " + std::to_string(behind) + " behind";
        f.above_max = std::max(f.above_max, above);
        f.behind_max = std::max(f.behind_max, behind);
        f.beside_max = std::max(f.beside_max, beside);
        if (above && f.t_above < 0) f.t_above = t;
        if (behind && f.t_behind < 0) f.t_behind = t;
        if (beside && f.t_beside < 0) f.t_beside = t;
        if (behind && f.t_above >= 0 && t > f.t_above && f.t_behind_after_above < 0) f.t_behind_after_above = t;
    };

    std::unordered_map<std::uint64_t, std::array<double, 5>> prev;  // fluid id -> x, y, z, |v|, volume
    double prev_t = 0, prev_vmax = 0;
    double t_last = 0;
    for (std::size_t k = 0; k < snaps.size(); ++k) {
        cmd::ParticleAttributes at;
        const auto p = cmd::read_particle_file(snaps[k], &at);
        if (!p.has_solver_fields()) throw cmd::InputError(snaps[k].string() + ": no solver fields");
        t_last = at.time;
        std::unordered_map<std::uint64_t, std::array<double, 5>> cur;
        std::size_t nb = 0, inside_here = 0;
        double vmax = 0, vol = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] == cmd::kFluid) {
                const double v = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
                vmax = std::max(vmax, v);
                const double vi = m / p.density[i];
                vol += vi;
                if (!model_fluid.count(p.id[i]) || !cur.emplace(p.id[i], std::array<double, 5>{p.x[i], p.y[i], p.z[i], v, vi}).second) {
                    if (ids_ok)
                        ids_msg = snaps[k].filename().string() + ": fluid id " + std::to_string(p.id[i]) +
                                  (model_fluid.count(p.id[i]) ? " twice" : " not a fluid particle of the model");
                    ids_ok = false;
                }
                const int b = solid.inside(p.x[i], p.y[i], p.z[i]);
                if (b >= 0) {
                    ++inside_here;
                    if (first_inside.empty())
                        first_inside = snaps[k].filename().string() + " (t = " + fmt::sprintf("%.4g", at.time) +
                                       " s): fluid id " + std::to_string(p.id[i]) + " at " +
                                       fmt::sprintf("(%.2f, %.2f, %.2f)", p.x[i], p.y[i], p.z[i]) +
                                       (b > 0 ? " inside building " + std::to_string(b) : " inside the ground");
                }
                // Closest approach from above to the column tops around it (info).
                long i0 = 0, j0 = 0;
                if (solid.around(p.x[i], p.y[i], i0, j0)) {
                    double tmin = 1e300;
                    for (long j = j0; j <= j0 + 1; ++j)
                        for (long ii = i0; ii <= i0 + 1; ++ii)
                            tmin = std::min(tmin, solid.top[static_cast<std::size_t>(j) * solid.s.nx + static_cast<std::size_t>(ii)]);
                    if (p.z[i] >= tmin) closest = std::min(closest, p.z[i] - tmin);
                }
            } else {
                ++nb;
                auto it = model_boundary.find(p.id[i]);
                if (it == model_boundary.end()) {
                    if (boundary_ok) boundary_msg = snaps[k].filename().string() + ": boundary id " + std::to_string(p.id[i]) + " not in the model";
                    boundary_ok = false;
                } else {
                    const std::size_t j = it->second;
                    const double dx = p.x[i] - model.x[j], dy = p.y[i] - model.y[j], dz = p.z[i] - model.z[j];
                    if (dx * dx + dy * dy + dz * dz > 1e-12 * d0 * d0) {
                        if (boundary_ok) boundary_msg = snaps[k].filename().string() + ": boundary id " + std::to_string(p.id[i]) + " moved";
                        boundary_ok = false;
                    }
                }
            }
        }
        if (nb != model_boundary.size()) {
            if (boundary_ok)
                boundary_msg = snaps[k].filename().string() + ": " + std::to_string(nb) + " boundary particles, model " +
                               std::to_string(model_boundary.size());
            boundary_ok = false;
        }
        inside_count += inside_here;
        if (inside_here) ++inside_snaps;
        if (k == 0) {
            if (cur.size() != n0f) {
                ids_ok = false;
                ids_msg = "first snapshot has " + std::to_string(cur.size()) + " fluid particles, the model " + std::to_string(n0f);
            }
            vol0 = vol;
        } else {
            // Particles that vanished since the previous snapshot: each must have
            // been within reach of an open side (its speed, the fastest
            // particle's, gravity, and two smoothing lengths of XSPH and
            // removal slack).
            const double dt = at.time - prev_t;
            dt_snap_max = std::max(dt_snap_max, dt);
            for (const auto& [id, s] : prev) {
                if (cur.count(id)) continue;
                ++vanished_total;
                vol_removed += s[4];
                const double reach = 2 * std::max(s[3], std::max(prev_vmax, vmax)) * dt + 9.81 * dt * dt + 2.4 * d0;
                const double dist = to_open(s[0], s[1], s[2]);
                removed_at[nearest_open(s[0], s[1], s[2])]++;
                worst_reach_used = std::max(worst_reach_used, dist / reach);
                if (dist > reach) {
                    if (vanish_ok)
                        vanish_msg = "fluid id " + std::to_string(id) + " vanished between t = " + fmt::sprintf("%.4g", prev_t) +
                                     " and " + fmt::sprintf("%.4g s", at.time) + ", last seen " +
                                     fmt::sprintf("(%.2f, %.2f, %.2f)", s[0], s[1], s[2]) + fmt::sprintf(", %.2f m from an open side (reach %.2f m)", dist, reach);
                    vanish_ok = false;
                }
            }
            for (const auto& [id, s] : cur)
                if (!prev.count(id) && ids_ok) {
                    ids_ok = false;
                    ids_msg = snaps[k].filename().string() + ": fluid id " + std::to_string(id) + " reappeared";
                }
        }
        worst_vol = std::max(worst_vol, std::abs(vol + vol_removed - vol0) / vol0);
        flow_line.clear();
        flow_counts(over, p, at.time, fo);
        flow_counts(around, p, at.time, fa);
        if (at.time >= next_summary - 1e-9 || k + 1 == snaps.size()) {
            double xf = -1e300, zt = -1e300;
            for (const auto& [id, s] : cur) {
                xf = std::max(xf, s[0]);
                zt = std::max(zt, s[2]);
            }
            std::cout << fmt::sprintf("  t = %5.2f s: %5.0f fluid, front x = %6.1f m, highest z = %5.1f m", at.time,
                             static_cast<double>(cur.size()), xf, zt)
                      << fmt::sprintf(", max|v| = %.1f m/s, volume %+.2f %%", vmax, 100 * (vol + vol_removed - vol0) / vol0)
                      << flow_line << "\n";
            next_summary += 0.25;
        }
        last_fluid = cur.size();
        prev = std::move(cur);
        prev_t = at.time;
        prev_vmax = vmax;
    }

    // (a)
    C.result(inside_count == 0,
             "(a) no fluid particle inside a building or the ground in " + std::to_string(snaps.size()) +
                 " snapshots (every " + fmt::sprintf("%.4g s", dt_snap_max) + " at most, to t = " + fmt::sprintf("%.4g s", t_last) + ")" +
                 (inside_count ? ": " + std::to_string(inside_count) + " particle-snapshots in " +
                                     std::to_string(inside_snaps) + " snapshots, first " + first_inside
                               : fmt::sprintf("; closest fluid above a column top %.3f d0", closest / d0)));
    C.result(static_cast<long>(snaps.size()) >= min_snaps,
             "(a) snapshots often enough: " + std::to_string(snaps.size()) + " >= " + std::to_string(min_snaps));
    // (b)
    const std::uint64_t removed = sph.at("removed_fluid").get<std::uint64_t>();
    const std::uint64_t removed_b = sph.value("removed_boundary", std::uint64_t{0});
    C.result(ids_ok, "(b) fluid ids unique, all from the model, none reappearing" + (ids_ok ? "" : ": " + ids_msg));
    C.result(last_fluid + removed == n0f,
             "(b) fluid particles: " + std::to_string(last_fluid) + " in the last snapshot + " + std::to_string(removed) +
                 " removed at open sides (report sph.removed_fluid) = " + std::to_string(last_fluid + removed) +
                 ", model " + std::to_string(n0f));
    C.result(sph.at("fluid_particles").get<std::size_t>() == last_fluid,
             "(b) report sph.fluid_particles " + std::to_string(sph.at("fluid_particles").get<std::size_t>()) +
                 " = last snapshot's " + std::to_string(last_fluid));
    C.result(vanished_total == removed,
             "(b) particles that vanished between snapshots " + std::to_string(vanished_total) + " = removed " +
                 std::to_string(removed));
    const double M0 = static_cast<double>(n0f) * m, M = static_cast<double>(last_fluid) * m,
                 Mout = static_cast<double>(removed) * m;
    C.result(std::abs(M + Mout - M0) <= 1e-9 * M0,
             fmt::sprintf("(b) fluid mass: %.6g kg in the domain + %.6g kg removed = %.6g kg, initial %.6g kg", M, Mout, M + Mout, M0) +
                 fmt::sprintf(" (m = rho0 d0^3 = %.4g kg)", m));
    std::string sides;
    for (const auto& [n, c] : removed_at) sides += (sides.empty() ? "" : ", ") + n + " " + std::to_string(c);
    C.result(vanish_ok, "(b) every vanished particle was within reach of an open side" +
                            (vanish_ok ? fmt::sprintf(" (worst %.0f %% of the reach)", 100 * worst_reach_used) : ": " + vanish_msg) +
                            (sides.empty() ? "" : "; nearest side: " + sides));
    C.result(boundary_ok && removed_b == 0,
             "(b) boundary particles as in the model (count, ids, positions), none removed" +
                 (boundary_ok ? std::string() : ": " + boundary_msg));
    C.result(worst_vol <= 0.03, fmt::sprintf("(b) water volume sum(m/rho) incl. removed within %.2f %% of the initial (bar 3 %%)",
                                    100 * worst_vol));
    // (c)
    if (over) {
        C.result(fo.above_max >= static_cast<std::size_t>(min_over),
                 "(c) over building " + std::to_string(over) + fmt::sprintf(" (roof %.1f m): up to %.0f fluid particles above its roof", solid.roof.at(over), static_cast<double>(fo.above_max)) +
                     fmt::sprintf(", first at t = %.3g s (need >= %.0f)", fo.t_above, static_cast<double>(min_over)));
        C.result(fo.t_behind_after_above > 0 && fo.behind_max >= static_cast<std::size_t>(min_behind),
                 "(c) over building " + std::to_string(over) + fmt::sprintf(": fluid behind it after it was above the roof, first at t = %.3g s", fo.t_behind_after_above) +
                     fmt::sprintf(" (up to %.0f particles, need >= %.0f)", static_cast<double>(fo.behind_max), static_cast<double>(min_behind)));
    }
    if (around) {
        C.result(fa.above_max == 0, "(c) around building " + std::to_string(around) +
                                        fmt::sprintf(" (roof %.1f m): never a fluid particle above its roof (max %.0f)", solid.roof.at(around), static_cast<double>(fa.above_max)));
        C.result(fa.beside_max > 0, "(c) around building " + std::to_string(around) +
                                        fmt::sprintf(": fluid beside it, first at t = %.3g s (up to %.0f particles)", fa.t_beside, static_cast<double>(fa.beside_max)));
        C.result(fa.behind_max >= static_cast<std::size_t>(min_behind),
                 "(c) around building " + std::to_string(around) +
                     fmt::sprintf(": fluid behind it, first at t = %.3g s (up to %.0f particles, need >= %.0f)", fa.t_behind,
                         static_cast<double>(fa.behind_max), static_cast<double>(min_behind)));
    }
    std::cout << (C.failed ? "FAILED: " + std::to_string(C.failed) + " check(s)" : std::string("all checks passed")) << "\n";
    return C.failed ? 1 : 0;
}

// ---------------------------------------------------------------- controls

int strip_group(Args args) {
    if (args.a.size() != 3) throw cmd::OptionError("strip-group MODEL.h5 OUT.h5 GROUP");
    cmd::ParticleAttributes at;
    const auto p = cmd::read_particle_file(args.a[0], &at);
    const auto g = static_cast<std::int32_t>(cmd::parse_integer(args.a[2], "GROUP"));
    cmd::ParticleData q;
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] == cmd::kBoundary && p.group[i] == g) {
            ++n;
            continue;
        }
        q.append(p, i);
    }
    if (!n) throw cmd::InputError(args.a[0] + ": no boundary particle of group " + args.a[2]);
    cmd::write_particle_file(args.a[1], q, at);
    std::cout << "physical-case: removed " << n << " boundary particles of group " << g << " -> " << args.a[1] << "\n";
    return 0;
}

// The model as the particles writer made it before issue 15 item 3: each
// column keeps, from the top, the boundary particles of the paper's rule with
// the neighbourhood clipped at the model's edge (nothing beyond it), so that a
// building cut by the extent is an open shell on the cut side. The columns'
// tops come from the model's own top particles (schema 2: + d0/2), the edge
// from its boundary particles' extent; every other particle is kept.
int clip_edges(Args args) {
    if (args.a.size() != 2) throw cmd::OptionError("clip-edges MODEL.h5 OUT.h5");
    cmd::ParticleAttributes at;
    const auto p = cmd::read_particle_file(args.a[0], &at);
    if (at.schema_version < 2) throw cmd::InputError(args.a[0] + ": clip-edges needs a model of particle schema 2");
    const double d0 = at.d0;
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == cmd::kBoundary) {
            xmin = std::min(xmin, p.x[i]), xmax = std::max(xmax, p.x[i]);
            ymin = std::min(ymin, p.y[i]), ymax = std::max(ymax, p.y[i]);
        }
    const long nx = std::lround((xmax - xmin) / d0) + 1, ny = std::lround((ymax - ymin) / d0) + 1;
    auto col = [&](std::size_t i) {
        return std::lround((p.y[i] - ymin) / d0) * nx + std::lround((p.x[i] - xmin) / d0);
    };
    std::vector<double> top(static_cast<std::size_t>(nx * ny), -1e300);
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == cmd::kBoundary) {
            auto& t = top[static_cast<std::size_t>(col(i))];
            t = std::max(t, p.z[i] + 0.5 * d0);
        }
    const long r = at.n0;
    std::vector<double> keep_from(top.size());  // the lowest particle centre a column keeps
    for (long j = 0; j < ny; ++j)
        for (long i = 0; i < nx; ++i) {
            double m = 1e300;
            for (long jj = std::max(0L, j - r); jj <= std::min(ny - 1, j + r); ++jj)
                for (long ii = std::max(0L, i - r); ii <= std::min(nx - 1, i + r); ++ii)
                    m = std::min(m, top[static_cast<std::size_t>(jj * nx + ii)]);
            const double Z = top[static_cast<std::size_t>(j * nx + i)];
            const double A = std::floor((Z - m) / d0 + 0.5) + (r - 1);
            keep_from[static_cast<std::size_t>(j * nx + i)] = Z - (A + 0.5) * d0;
        }
    cmd::ParticleData q;
    std::size_t removed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] == cmd::kBoundary && p.z[i] < keep_from[static_cast<std::size_t>(col(i))] - 1e-6 * d0) {
            ++removed;
            continue;
        }
        q.append(p, i);
    }
    cmd::write_particle_file(args.a[1], q, at);
    std::cout << "physical-case: removed " << removed
              << " boundary particles that the neighbourhood clipped at the model's edge would not make -> " << args.a[1]
              << "\n";
    return 0;
}

int tamper(Args args) {
    if (args.a.size() != 3 || (args.a[2] != "drop" && args.a[2] != "drop-and-count"))
        throw cmd::OptionError("tamper RUN OUT_RUN drop|drop-and-count");
    const fs::path run = args.a[0], out = args.a[1];
    fs::remove_all(out);
    fs::create_directories(out / "snapshots");
    fs::copy_file(run / "report.json", out / "report.json");
    const auto snaps = snapshots(run);
    const std::size_t from = snaps.size() / 2;
    // The victim: the fluid particle farthest from the model's x-y edges in the middle snapshot.
    cmd::ParticleAttributes at;
    auto mid = cmd::read_particle_file(snaps[from], &at);
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (std::size_t i = 0; i < mid.size(); ++i) {
        xmin = std::min(xmin, mid.x[i]);
        xmax = std::max(xmax, mid.x[i]);
        ymin = std::min(ymin, mid.y[i]);
        ymax = std::max(ymax, mid.y[i]);
    }
    std::uint64_t victim = 0;
    double best = -1;
    for (std::size_t i = 0; i < mid.size(); ++i) {
        if (mid.kind[i] != cmd::kFluid) continue;
        const double d = std::min({mid.x[i] - xmin, xmax - mid.x[i], mid.y[i] - ymin, ymax - mid.y[i]});
        if (d > best) {
            best = d;
            victim = mid.id[i];
        }
    }
    for (std::size_t k = 0; k < snaps.size(); ++k) {
        const fs::path dst = out / "snapshots" / snaps[k].filename();
        if (k < from) {
            fs::copy_file(snaps[k], dst);
            continue;
        }
        cmd::ParticleAttributes a;
        auto p = cmd::read_particle_file(snaps[k], &a);
        cmd::ParticleData q;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] == cmd::kFluid && p.id[i] == victim) continue;
            q.append(p, i);
        }
        cmd::write_particle_file(dst, q, a);
    }
    if (args.a[2] == "drop-and-count") {
        auto rep = read_json(run / "report.json");
        rep["sph"]["removed_fluid"] = rep["sph"]["removed_fluid"].get<std::uint64_t>() + 1;
        rep["sph"]["fluid_particles"] = rep["sph"]["fluid_particles"].get<std::uint64_t>() - 1;
        std::ofstream(out / "report.json") << rep.dump(1) << "\n";
    }
    std::cout << "physical-case: fluid id " << victim << " (" << fmt::sprintf("%.1f", best) << " m from the edges) deleted from "
              << snaps[from].filename().string() << " on" << (args.a[2] == "drop-and-count" ? ", and counted as removed" : "")
              << " -> " << out.string() << "\n";
    return 0;
}

int run(int argc, char** argv) {
    Args a{std::vector<std::string>(argv + 1, argv + argc)};
    if (a.a.empty() || a.a[0] == "--help" || a.a[0] == "-h") {
        std::cout << "physical-case make city|two-buildings|cut-buildings|paper-city --output CASE.cmd.h5 "
                     "[--print-particle-options]\n"
                     "physical-case check --cmd CASE.cmd.h5 --model MODEL.h5 --run RUN [--over ID] [--around ID]"
                     " [--min-over N] [--min-behind N] [--min-snapshots N]\n"
                     "physical-case strip-group MODEL.h5 OUT.h5 GROUP\n"
                     "physical-case clip-edges MODEL.h5 OUT.h5\n"
                     "physical-case tamper RUN OUT_RUN drop|drop-and-count\n";
        return a.a.empty() ? 2 : 0;
    }
    const std::string what = a.a[0];
    a.a.erase(a.a.begin());
    if (what == "make") return make(a);
    if (what == "check") return check(a);
    if (what == "strip-group") return strip_group(a);
    if (what == "clip-edges") return clip_edges(a);
    if (what == "tamper") return tamper(a);
    throw cmd::OptionError("unknown command '" + what + "' (make, check, strip-group, clip-edges, tamper)");
}

}  // namespace

int main(int argc, char** argv) {
    return cmd::run_tool("physical-case", [&] { return run(argc, argv); });
}
