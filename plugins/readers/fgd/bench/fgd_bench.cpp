// Speed of the fgd reader (issue 18, item 8: a full 5 m DEM tile in under
// 2 s): parse + project + grid a DEM5A tile (225 x 150 points) onto 5 m cells
// of plane-rectangular zone VIII, as the plugin does.
//   fgd_bench [TILE.xml] [REPEATS]
// Prints the seconds of each step and their median over the repeats.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cmdhub/report.hpp"
#include "fgd_dataset.hpp"
#include "fgd_format.hpp"

int main(int argc, char** argv) {
    const std::string tile =
        argc > 1 ? argv[1]
                 : std::string(CMDHUB_SOURCE_DIR) + "/plugins/readers/fgd/test/data/FG-GML-5238-74-00-DEM5A-20161001.xml";
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    std::vector<double> parse, grid, total;
    std::size_t cells = 0, points = 0;
    for (int r = 0; r < repeats; ++r) {
        cmd::Stopwatch t;
        std::vector<cmd::fgd::File> files{cmd::fgd::parse_file(tile)};
        const double p = t.seconds();
        cmd::fgd::Options o;
        o.crs_epsg = 6676;
        auto res = cmd::fgd::to_dataset(files, o);
        const double all = t.seconds();
        parse.push_back(p);
        grid.push_back(all - p);
        total.push_back(all);
        cells = res.data.grids.at("elevation").spec.size();
        points = files[0].dems.empty() ? 0 : files[0].dems[0].z.size();
    }
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    std::printf("fgd_bench: %s\n  %zu DEM points -> %zu grid cells (EPSG:6676, 5 m, bilinear), %d repeats\n",
                tile.c_str(), points, cells, repeats);
    std::printf("  parse %.4f s, project and grid %.4f s, total %.4f s (median)\n", median(parse), median(grid),
                median(total));
    return 0;
}
