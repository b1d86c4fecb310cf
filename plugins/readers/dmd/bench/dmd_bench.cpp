// Reading speed of the DM reader (issue 3, item 8): parse + map a full-size
// 1/2500 sheet (1.5 x 2 km, ~80,000 records). Prints the figures.
//   dmd_bench [SHEET.dm] [--repeat N]
// Without a sheet, generates one with `tools/dmgen/dmgen.py --preset full`.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "cmdhub/report.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    std::string sheet;
    int repeat = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--repeat" && i + 1 < argc) {
            repeat = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--help" || a == "-h") {
            std::printf("usage: dmd_bench [SHEET.dm] [--repeat N]\n");
            return 0;
        } else {
            sheet = a;
        }
    }
    if (sheet.empty()) {
        const fs::path dir = fs::temp_directory_path() / ("dmd_bench_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        sheet = (dir / "full.dm").string();
        const char* src = std::getenv("CMDHUB_SOURCE_DIR");
        const std::string gen = std::string(src ? src : CMDHUB_SOURCE_DIR) + "/tools/dmgen/dmgen.py";
        const std::string cmdline = "python3 " + gen + " --preset full --output " + sheet;
        std::printf("generating: %s\n", cmdline.c_str());
        std::fflush(stdout);
        if (std::system(cmdline.c_str()) != 0) {
            std::fprintf(stderr, "dmd_bench: dmgen failed\n");
            return 1;
        }
    }
    try {
        std::vector<double> parse_t, total_t;
        std::int64_t records = 0, elements = 0, nodes = 0;
        for (int r = 0; r < repeat; ++r) {
            cmd::Stopwatch clock;
            std::vector<cmd::dm::File> files{cmd::dm::parse_file(sheet)};
            parse_t.push_back(clock.seconds());
            cmd::dm::MapStats st;
            cmd::Dataset ds = cmd::dm::to_dataset(files, {}, st);
            total_t.push_back(clock.seconds());
            records = files[0].records;
            elements = st.elements;
            nodes = 0;
            for (const auto& [name, l] : ds.shapes) nodes += static_cast<std::int64_t>(l.node_count());
        }
        std::sort(parse_t.begin(), parse_t.end());
        std::sort(total_t.begin(), total_t.end());
        std::printf("dmd_bench: %s: %lld records, %lld elements, %lld nodes\n", sheet.c_str(),
                    static_cast<long long>(records), static_cast<long long>(elements),
                    static_cast<long long>(nodes));
        std::printf("dmd_bench: parse %.3f s, parse + map to CMD %.3f s (median of %d; best %.3f s); %.0f records/s\n",
                    parse_t[parse_t.size() / 2], total_t[total_t.size() / 2], repeat, total_t.front(),
                    static_cast<double>(records) / total_t[total_t.size() / 2]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "dmd_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
