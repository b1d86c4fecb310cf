// Speed of the plateau reader (issue 18, item 8: a 1,000-building PLATEAU
// file in under 2 s): parse + project + footprints and heights, as the
// plugin does.
//   plateau_bench [FILE.gml] [REPEATS]
// Without a file it writes one with bench/make_city.py --buildings 1000 (77
// copies of the Yokosuka sample, 44 MB). Prints the seconds of each step and
// their median over the repeats.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cmdhub/report.hpp"
#include "plateau_dataset.hpp"
#include "plateau_format.hpp"

int main(int argc, char** argv) {
    std::string file = argc > 1 ? argv[1] : "";
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
    std::filesystem::path tmp;
    if (file.empty()) {
        tmp = std::filesystem::temp_directory_path() / ("plateau_bench_" + std::to_string(::getpid()) + ".gml");
        const std::string cmd = "/usr/bin/python3 " + std::string(CMDHUB_SOURCE_DIR) +
                                "/plugins/readers/plateau/bench/make_city.py --buildings 1000 --output " + tmp.string();
        if (std::system(cmd.c_str()) != 0) {
            std::fprintf(stderr, "plateau_bench: %s failed\n", cmd.c_str());
            return 1;
        }
        file = tmp.string();
    }
    std::vector<double> parse, map, total;
    std::size_t buildings = 0, features = 0;
    for (int r = 0; r < repeats; ++r) {
        cmd::Stopwatch t;
        std::vector<cmd::plateau::File> files{cmd::plateau::parse_file(file)};
        const double p = t.seconds();
        cmd::plateau::Options o;
        o.crs_epsg = 6677;
        auto res = cmd::plateau::to_dataset(files, o);
        const double all = t.seconds();
        parse.push_back(p);
        map.push_back(all - p);
        total.push_back(all);
        buildings = res.report["buildings"]["buildings"].get<std::size_t>();
        features = res.report["buildings"]["features"].get<std::size_t>();
    }
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    std::printf("plateau_bench: %s (%.1f MB)\n  %zu buildings -> %zu footprints (EPSG:6677), %d repeats\n",
                file.c_str(), double(std::filesystem::file_size(file)) / 1e6, buildings, features, repeats);
    std::printf("  parse %.3f s, project and map %.3f s, total %.3f s (median)\n", median(parse), median(map),
                median(total));
    if (!tmp.empty()) std::filesystem::remove(tmp);
    return 0;
}
