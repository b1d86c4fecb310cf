// cmdconvert --to particles as a user runs it: a CMD file with the grids in,
// the particle file, the printed summary and the --report JSON out; bad
// options give one line, a non-zero exit and no output.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "cmdhub/cmd_file.hpp"
#include "particle_test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Shell {
    int code;
    std::string out, err;
};

Shell sh(const std::string& cmdline) {
    const fs::path o = pt::scratch("stdout.txt"), e = pt::scratch("stderr.txt");
    int st = std::system((cmdline + " >" + o.string() + " 2>" + e.string()).c_str());
    auto slurp = [](const fs::path& p) {
        std::ifstream f(p);
        return std::string((std::istreambuf_iterator<char>(f)), {});
    };
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
}

std::string cmdconvert() { return std::string(std::getenv("CMDHUB_BINARY_DIR")) + "/bin/cmdconvert"; }

// 40 x 30 columns at 1 m on flat ground (z = 1), one 10 x 10 building of
// height 6 at columns [20, 30) x [10, 20), EPSG 6676.
fs::path town_cmd() {
    cmd::GridLayer z("elevation", pt::spec(40, 30, 1.0, 5000, 7000), 1.0f);
    cmd::GridLayer h("building_height", z.spec, 0.0f), id("building_id", z.spec, 0.0f);
    id.units = "1";
    for (std::size_t j = 10; j < 20; ++j)
        for (std::size_t i = 20; i < 30; ++i) {
            h.at(i, j) = 6.0f;
            id.at(i, j) = 3.0f;
        }
    auto data = pt::city(z, h, &id);
    data.meta.crs_epsg = 6676;
    const fs::path p = pt::scratch("town.cmd.h5");
    cmd::write_cmd_file(data, p);
    return p;
}

}  // namespace

TEST(ParticlesCli, ConvertsAndReports) {
    const fs::path in = town_cmd(), out = pt::scratch("cli_city.h5"), rep = pt::scratch("cli_report.json");
    fs::remove(out);
    // On the simple cubic lattice (the counts below are its rule's; the bcc
    // default has test_particles_bcc.cpp). Two regions: x in [5000, 5010) up to z = 4 (levels 3.5, 2.5, 1.5: 3 per
    // column, 10 x 30 columns) and x in [5010, 5015) 2 m deep (levels 2.5, 1.5:
    // 2 per column).
    auto r = sh(cmdconvert() + " --from cmd --to particles --input " + in.string() + " --output " + out.string() +
                " --particles.d0 1 --particles.n0 2 --particles.lattice sc --particles.fluid-box 5000,7000,5010,7030,4" +
                " --particles.fluid-depth 5010,7000,5015,7030,2 --report " + rep.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("boundary"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fluid"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bounds x 5000.50 .. 5039.50"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("peak memory"), std::string::npos) << r.out;
    // The water asked and made, per region (3 m and 2 m of water: whole layers).
    EXPECT_NE(r.out.find("particles: fluid 1 (fluid-box 5000,7000,5010,7030,4): water surface 4.0 m over 300 columns "
                         "(300.0 m2); depth asked 3.0 m, made 3.0 m (3 layers); volume asked 900.0 m3, made 900.0 m3 "
                         "(+0.00 %); largest depth difference +0.0 m"),
              std::string::npos) << r.out;
    EXPECT_NE(r.out.find("particles: fluid 2 (fluid-depth 5010,7000,5015,7030,2): water surface 3.0 m over 150 columns "
                         "(150.0 m2); depth asked 2.0 m, made 2.0 m (2 layers)"),
              std::string::npos) << r.out;

    std::ifstream f(rep);
    const auto j = nlohmann::json::parse(f);
    const auto& p = j.at("particles");
    // Ground 1200 - 100 columns x 2, wall ring 100 - 36 = 64 columns x (6 + 2),
    // roof interior 36 x 2.
    const std::size_t boundary = 1100 * 2 + 64 * 8 + 36 * 2;
    EXPECT_EQ(p.at("boundary").get<std::size_t>(), boundary);
    EXPECT_EQ(p.at("fluid").get<std::size_t>(), 10u * 30u * 3u + 5u * 30u * 2u);
    EXPECT_EQ(p.at("fluid_regions").size(), 2u);
    // Roof surface 7, ground surface 1: particles from 6.5 down to -0.5.
    EXPECT_DOUBLE_EQ(p.at("bounds").at("zmax").get<double>(), 6.5);
    EXPECT_DOUBLE_EQ(p.at("bounds").at("zmin").get<double>(), -0.5);
    EXPECT_GT(p.at("peak_memory_bytes").get<std::size_t>(), 0u);

    cmd::ParticleAttributes a;
    const auto data = cmd::read_particle_file(out, &a);
    EXPECT_EQ(data.size(), boundary + 1200);
    EXPECT_EQ(a.crs_epsg, 6676);
    EXPECT_DOUBLE_EQ(a.smoothing_length, 1.2);
}

TEST(ParticlesCli, BadOptionsGiveOneLineAndNoOutput) {
    const fs::path in = town_cmd(), out = pt::scratch("cli_bad.h5");
    const std::string base = cmdconvert() + " --from cmd --to particles --input " + in.string() + " --output " +
                             out.string() + " ";
    const std::pair<const char*, const char*> cases[] = {
        {"--particles.d0 abc", "not a finite number"},
        {"--particles.d0 -2", "d0"},
        {"--particles.n0 0", "n0"},
        {"--particles.extent 1,2,3", "four numbers"},
        {"--particles.fluid-box 0,0,1,1,5", "holds no particle column"},
        {"--particles.fluid-clearance -1 --particles.fluid-box 5000,7000,5010,7030,4", "at least 0"},
        {"--particles.thickness 2", "valid options"},
    };
    for (const auto& [args, message] : cases) {
        fs::remove(out);
        auto r = sh(base + args);
        EXPECT_NE(r.code, 0) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": one line: " << r.err;
        EXPECT_FALSE(fs::exists(out)) << args;
        EXPECT_FALSE(fs::exists(out.string() + ".xmf")) << args;
    }
}
