// Grids the samples of a CMD file (labelled contours and points with z, as
// the DM reader hands them to the core) with the reader's default gridder,
// tension at the edges T 0.35, on the cells of the file's `elevation` grid,
// and prints the seconds and the iterations of every level of the
// coarse-to-fine ladder (issue 21). terrain_real_vs_gmt.sh runs it on the
// real excerpt 02JF711 beside GMT's blockmean + surface.
//
//   terrain_real FILE.h5 [--method tension|mincurv] [--samples OUT.xyz] [--grid OUT.xyz]
//   terrain_real FILE.h5 --compare GRID.xyz       RMS / max of our grid minus another (gmt grd2xyz)
//   terrain_real FILE.h5 --holdout K [...]        every K-th contour left out of the samples; the
//                                                 grids scored at its vertices (real relief, hidden)
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/terrain/elevation_grid.hpp"

using namespace cmd;
using namespace cmd::terrain;

namespace {
double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: terrain_real FILE.h5 [--method M] [--samples OUT] [--grid OUT] [--compare GRID]\n");
        return 2;
    }
    std::map<std::string, std::string> opt;
    for (int k = 2; k + 1 < argc; k += 2) opt[argv[k]] = argv[k + 1];
    try {
        const Dataset ds = read_cmd_file(argv[1]);
        const GridLayer* ref = nullptr;
        for (const char* name : {"elevation", "building_height"})
            if (ds.grids.count(name)) { ref = &ds.grids.at(name); break; }
        if (!ref) throw InputError(std::string(argv[1]) + ": no elevation grid to take the cells from");
        const GridSpec spec = ref->spec;
        const ShapeLayer* contours = ds.shapes.count("contours") ? &ds.shapes.at("contours") : nullptr;
        const ShapeLayer* points = ds.shapes.count("elevation_points") ? &ds.shapes.at("elevation_points") : nullptr;
        Samples s = collect_elevation_samples(contours, points, spec.dx);
        // --holdout K: every K-th contour is left out of the samples and the
        // grid is scored at its vertices (a hidden-terrain test on real relief).
        Samples hidden;
        if (opt.count("--holdout") && contours) {
            const int K = std::stoi(opt["--holdout"]);
            ShapeLayer kept = *contours, held = *contours;
            kept.features.clear();
            held.features.clear();
            for (std::size_t k = 0; k < contours->features.size(); ++k)
                (int(k % std::size_t(K)) == K - 1 ? held : kept).features.push_back(contours->features[k]);
            s = collect_elevation_samples(&kept, points, spec.dx);
            hidden = collect_elevation_samples(&held, nullptr, spec.dx);
        }
        if (opt.count("--samples")) {
            std::ofstream f(opt["--samples"]);
            f.precision(10);
            for (std::size_t k = 0; k < s.size(); ++k) f << s.x[k] << ' ' << s.y[k] << ' ' << s.z[k] << '\n';
        }
        GridOptions o;  // the DM reader's default: tension T 0.35 at the edges only
        o.method = grid_method_from_string(opt.count("--method") ? opt["--method"] : "tension");
        o.tension = 0.35;
        o.tension_edges_only = true;
        GridSolveStats st;
        const double c0 = cpu_seconds();
        Stopwatch clock;
        const GridLayer g = grid_elevation(s, spec, o, &st);
        const double wall = clock.seconds(), cpu = cpu_seconds() - c0;
        std::printf("%s: %zu samples, grid %zu x %zu at %g m, %s\n", argv[1], s.size(), spec.nx, spec.ny, spec.dx,
                    to_string(o.method));
        for (const auto& l : st.levels)
            std::printf("  level %4zu x %-4zu %-28s %5zu iterations, residual %.1e, system %.3f s, "
                        "solve %.3f s\n",
                        l.nx, l.ny, l.solver.c_str(), l.iterations, l.residual, l.system_seconds, l.seconds);
        std::printf("ours: %.3f s wall, %.3f s cpu\n", wall, cpu);
        // RMS and max of a grid at the held-out vertices (bilinear between cell centres).
        auto score_hidden = [&](const GridLayer& grid, const char* who) {
            double sum = 0, mx = 0;
            std::size_t n = 0;
            for (std::size_t k = 0; k < hidden.size(); ++k) {
                const double fx = (hidden.x[k] - spec.x0) / spec.dx - 0.5, fy = (hidden.y[k] - spec.y0) / spec.dy - 0.5;
                if (fx < 0 || fy < 0 || fx > double(spec.nx - 1) || fy > double(spec.ny - 1)) continue;
                const auto i = std::min(std::size_t(fx), spec.nx - 2), j = std::min(std::size_t(fy), spec.ny - 2);
                const double tx = fx - double(i), ty = fy - double(j);
                const double v = (1 - tx) * (1 - ty) * grid.at(i, j) + tx * (1 - ty) * grid.at(i + 1, j) +
                                 (1 - tx) * ty * grid.at(i, j + 1) + tx * ty * grid.at(i + 1, j + 1);
                const double d = v - hidden.z[k];
                sum += d * d;
                mx = std::max(mx, std::abs(d));
                ++n;
            }
            std::printf("%s at the %zu held-out contour vertices: RMS %.3f m, max %.3f m\n", who, n,
                        n ? std::sqrt(sum / double(n)) : 0.0, mx);
        };
        if (hidden.size()) score_hidden(g, "ours");
        if (opt.count("--grid")) {
            std::ofstream f(opt["--grid"]);
            f.precision(10);
            for (std::size_t j = 0; j < spec.ny; ++j)
                for (std::size_t i = 0; i < spec.nx; ++i) f << spec.xc(i) << ' ' << spec.yc(j) << ' ' << g.at(i, j) << '\n';
        }
        if (opt.count("--compare")) {
            // Another grid on the same cells, "x y z" per cell centre.
            std::ifstream f(opt["--compare"]);
            GridLayer other("other", spec, std::numeric_limits<float>::quiet_NaN());
            double x, y, z, sum = 0, mx = 0;
            std::size_t n = 0;
            while (f >> x >> y >> z) {
                const long i = std::lround((x - spec.x0) / spec.dx - 0.5), j = std::lround((y - spec.y0) / spec.dy - 0.5);
                if (i < 0 || j < 0 || i >= long(spec.nx) || j >= long(spec.ny) || !std::isfinite(z)) continue;
                other.at(std::size_t(i), std::size_t(j)) = float(z);
                const double d = double(g.at(std::size_t(i), std::size_t(j))) - z;
                sum += d * d;
                mx = std::max(mx, std::abs(d));
                ++n;
            }
            std::printf("ours - %s over %zu cells: RMS %.3f m, max %.3f m\n", opt["--compare"].c_str(), n,
                        n ? std::sqrt(sum / double(n)) : 0.0, mx);
            if (hidden.size()) score_hidden(other, opt["--compare"].c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "terrain_real: %s\n", e.what());
        return 1;
    }
    return 0;
}
