// Writes a small particle city model with a count known by hand, for the
// ParaView test (pv_point_count.py), on the simple cubic lattice: flat ground at z = 0, 30 x 20 columns
// at d0 = 1 m, n0 = 2 (1200 boundary particles, normals (0, 0, 0.5) and
// (0, 0, 1.5)), water up to z = 5 over x in [0, 10): levels 4.5, 3.5, 2.5,
// 1.5, 0.5 in 10 x 20 columns (1000 fluid).
#include <iostream>

#include "cmdhub/dataset.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"

int main(int argc, char** argv) try {
    if (argc != 2) {
        std::cerr << "usage: pv_sample_model OUT.h5\n";
        return 2;
    }
    cmd::GridSpec s;
    s.nx = 30;
    s.ny = 20;
    cmd::Dataset data;
    data.grids["elevation"] = cmd::GridLayer("elevation", s, 0.0f);
    data.grids["building_height"] = cmd::GridLayer("building_height", s, 0.0f);
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto writer = reg.writer("particles");
    cmd::OptionSet opts("particles");
    writer->declare_options(opts);
    opts.set("d0", "1");
    opts.set("n0", "2");
    opts.set("lattice", "sc");  // the simple cubic lattice, whose counts are worked out above
    opts.set("fluid-box", "0,0,10,20,5");
    cmd::Report report;
    cmd::Context ctx{report};
    writer->write(data, argv[1], ctx);
    return 0;
} catch (const std::exception& e) {
    std::cerr << "pv_sample_model: error: " << e.what() << "\n";
    return 1;
}
