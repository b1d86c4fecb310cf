// shelf-bathymetry: a synthetic sea bed under a CMD file's sea cells, for
// models whose map has the sea's level but not its depth (DM maps: the sea
// cells are elevation_source 3, their elevation the still-water level).
//   shelf-bathymetry --input IN.cmd.h5 --output OUT.cmd.h5 [--slope 0.2] [--depth 10]
// Each sea cell of row j (along x) gets elevation = level - min(depth, slope
// * (distance along x to the row's nearest land cell)), and elevation_source
// 4 (bathymetry): a plane shelf falling seaward from the coastline, as deep as
// `depth` at most. A stand-in for a chart's bathymetry (say so wherever its
// results are shown); the rest of the file is copied unchanged.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cmdhub/cmd_file.hpp"
#include "cmdhub/dataset.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"

int main(int argc, char** argv) {
    try {
        std::string in, out;
        double slope = 0.2, depth = 10;
        for (int k = 1; k < argc; ++k) {
            const std::string a = argv[k];
            auto value = [&]() -> std::string {
                if (k + 1 >= argc) throw cmd::OptionError(a + " needs a value");
                return argv[++k];
            };
            if (a == "--input") in = value();
            else if (a == "--output") out = value();
            else if (a == "--slope") slope = cmd::parse_real(value(), "--slope");
            else if (a == "--depth") depth = cmd::parse_real(value(), "--depth");
            else throw cmd::OptionError("unknown argument '" + a + "' (--input, --output, --slope, --depth)");
        }
        if (in.empty() || out.empty()) throw cmd::OptionError("--input IN.cmd.h5 and --output OUT.cmd.h5 are required");
        if (!(slope > 0) || !(depth > 0)) throw cmd::OptionError("--slope and --depth must be > 0");
        cmd::Dataset d = cmd::read_cmd_file(in);
        auto e = d.grids.find("elevation"), s = d.grids.find("elevation_source");
        if (e == d.grids.end() || s == d.grids.end())
            throw cmd::InputError(in + ": needs the grid layers elevation and elevation_source");
        cmd::GridLayer& z = e->second;
        cmd::GridLayer& src = s->second;
        if (!(z.spec == src.spec)) throw cmd::InputError(in + ": elevation and elevation_source differ in extent");
        const auto& g = z.spec;
        std::size_t sea = 0;
        for (std::size_t j = 0; j < g.ny; ++j) {
            std::vector<double> land;  // x of the row's land cells
            for (std::size_t i = 0; i < g.nx; ++i)
                if (src.at(i, j) != 3.0f) land.push_back(g.xc(i));
            for (std::size_t i = 0; i < g.nx; ++i) {
                if (src.at(i, j) != 3.0f) continue;
                double dist = 1e300;
                for (double x : land) dist = std::min(dist, std::abs(x - g.xc(i)));
                if (land.empty()) dist = depth / slope;
                z.at(i, j) = static_cast<float>(z.at(i, j) - std::min(depth, slope * dist));
                src.at(i, j) = 4.0f;
                ++sea;
            }
        }
        d.meta.extra["bathymetry"] = "shelf-bathymetry: synthetic plane shelf, slope " + std::to_string(slope) +
                                     ", at most " + std::to_string(depth) + " m deep";
        cmd::write_cmd_file(d, out);
        std::printf("shelf-bathymetry: %zu sea cells of %s given a sea bed (slope %g, at most %g m deep) in %s\n", sea,
                    in.c_str(), slope, depth, out.c_str());
        return 0;
    } catch (const cmd::OptionError& e) {
        std::cerr << "shelf-bathymetry: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "shelf-bathymetry: error: " << e.what() << "\n";
        return 1;
    }
}
