// Speed and memory of the particles writer on a city the size of the paper's
// (SPEC 9: 800 x 600 m at d0 = 1 m, ~1.7 M boundary and ~1 M fluid
// particles). The grids are generated: a gentle slope rising inland with
// low waves, blocks of box buildings of varied size and height, and a water
// mass over the first 300 m. The writer is loaded through the registry and
// run as cmdconvert runs it; the program prints the counts, the time of the
// write and the peak resident memory of the whole process.
//
//   bench_particles_writer [--width 800] [--depth 600] [--d0 1] [--water 300] [--grid D]
//                          [--output FILE] [--keep]
//
// --water: width of the water mass along x (the city starts 20 m further).
// --grid: cell size of the generated grids (default d0); another value makes
// the writer resample them to d0 (the dmd reader's default is 5 m).
//
// Also makes the city shown in the README's screenshot (tools/pvbatch).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>

#include "cmdhub/dataset.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"

namespace {

// Deterministic pseudo-random in [0, 1) from two integers.
double hash01(long a, long b) {
    unsigned long long h = static_cast<unsigned long long>(a) * 0x9E3779B97F4A7C15ull ^
                           (static_cast<unsigned long long>(b) + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

struct Args {
    double width = 800, depth = 600, d0 = 1, water = 300;
    double grid = 0;  // input grid cell size, m (0: d0, no resampling)
    std::string output;
    bool keep = false;
};

Args parse(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        std::string k = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw cmd::OptionError(k + " needs a value");
            return argv[++i];
        };
        if (k == "--width") a.width = std::stod(value());
        else if (k == "--depth") a.depth = std::stod(value());
        else if (k == "--d0") a.d0 = std::stod(value());
        else if (k == "--water") a.water = std::stod(value());
        else if (k == "--grid") a.grid = std::stod(value());
        else if (k == "--output") a.output = value();
        else if (k == "--keep") a.keep = true;
        else throw cmd::OptionError("unknown argument " + k + " (--width, --depth, --d0, --water, --grid, --output, --keep)");
    }
    return a;
}

}  // namespace

int main(int argc, char** argv) try {
    const Args a = parse(argc, argv);
    cmd::GridSpec s;
    const double cell = a.grid > 0 ? a.grid : a.d0;
    s.dx = s.dy = cell;
    s.nx = static_cast<std::size_t>(std::floor(a.width / cell + 1e-9));
    s.ny = static_cast<std::size_t>(std::floor(a.depth / cell + 1e-9));
    cmd::Dataset data;
    data.meta.crs_epsg = 6676;  // JGD2011 / Japan Plane Rectangular CS IV (Kochi), as for the paper's city
    auto& z = data.grids["elevation"] = cmd::GridLayer("elevation", s);
    auto& h = data.grids["building_height"] = cmd::GridLayer("building_height", s, 0.0f);
    auto& id = data.grids["building_id"] = cmd::GridLayer("building_id", s, 0.0f);
    id.units = "1";
    // Ground: 1 % slope inland (x) with 0.5 m waves along the coast (y).
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i)
            z.at(i, j) = static_cast<float>(0.01 * s.xc(i) + 0.5 * std::sin(2 * M_PI * s.yc(j) / 150.0));
    // Buildings on a 30 m block pitch from x = water + 20 m: footprints 12..24 m,
    // heights 8..32 m; a few blocks left empty as squares.
    const double pitch = 30, x_city = a.water + 20;
    std::size_t n_buildings = 0;
    for (long bj = 0; (bj + 1) * pitch <= a.depth; ++bj)
        for (long bi = 0; x_city + (bi + 1) * pitch <= a.width; ++bi) {
            if (hash01(bi, bj) < 0.08) continue;
            const double w = 12 + 12 * hash01(bi + 101, bj), d = 12 + 12 * hash01(bi, bj + 313);
            const double H = 8 + 24 * hash01(bi + 7, bj + 11);
            const double bx = x_city + bi * pitch + 3, by = bj * pitch + 3;
            ++n_buildings;
            // Cells whose centre is in [bx, bx + w) x [by, by + d).
            auto first = [&](double lo) { return static_cast<std::size_t>(std::max(0.0, std::ceil(lo / cell - 0.5))); };
            for (std::size_t j = first(by); j < s.ny && s.yc(j) < by + d; ++j)
                for (std::size_t i = first(bx); i < s.nx && s.xc(i) < bx + w; ++i) {
                    h.at(i, j) = static_cast<float>(H);
                    id.at(i, j) = static_cast<float>(n_buildings);
                }
        }

    const std::filesystem::path out = a.output.empty()
        ? std::filesystem::temp_directory_path() / ("bench_particles_" + std::to_string(::getpid()) + ".h5")
        : std::filesystem::path(a.output);
    const std::size_t peak_before = cmd::peak_memory_bytes();

    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto writer = reg.writer("particles");
    cmd::OptionSet opts("particles");
    writer->declare_options(opts);
    char box[128];
    std::snprintf(box, sizeof box, "0,0,%g,%g,8", std::min(a.water, a.width), a.depth);
    opts.set("d0", std::to_string(a.d0));
    opts.set("n0", "2");
    opts.set("fluid-box", box);
    cmd::Report report;
    cmd::Context ctx{report};
    cmd::Stopwatch clock;
    writer->write(data, out, ctx);
    const double seconds = clock.seconds();
    const auto& r = report.json["particles"];
    std::cout << "city " << a.width << " x " << a.depth << " m, grids at " << cell << " m, d0 " << a.d0 << " m, "
              << n_buildings
              << " buildings, fluid-box " << box << "\n"
              << "boundary " << r["boundary"].get<std::size_t>() << ", fluid " << r["fluid"].get<std::size_t>()
              << ", total " << r["total"].get<std::size_t>() << "\n"
              << "write " << seconds << " s (model " << r["seconds_model"].get<double>() << " s)\n"
              << "peak memory " << static_cast<double>(cmd::peak_memory_bytes()) / (1024.0 * 1024.0)
              << " MiB (" << static_cast<double>(peak_before) / (1024.0 * 1024.0) << " MiB before the write)\n"
              << "file " << static_cast<double>(std::filesystem::file_size(out)) / (1024.0 * 1024.0) << " MiB"
              << (a.keep || !a.output.empty() ? " kept at " + out.string() : std::string()) << "\n";
    if (!a.keep && a.output.empty()) {
        std::filesystem::remove(out);
        std::filesystem::remove(out.string() + ".xmf");
    }
    return 0;
} catch (const std::exception& e) {
    std::cerr << "bench_particles_writer: error: " << e.what() << "\n";
    return 1;
}
