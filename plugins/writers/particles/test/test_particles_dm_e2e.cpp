// End to end from a DM sheet (issue 5 item 5): dmgen makes a sheet, then
//   cmdconvert --from dmd --to cmd        gives the grids the dmd reader makes;
//   cmdconvert --from dmd --to particles  gives the particle city model.
// The model must be the paper's rule (evaluated by brute force on the grids
// of the CMD file) plus the fluid levels counted one by one, and the printed
// summary and --report must say so.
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
    const fs::path o = pt::scratch("e2e_stdout.txt"), e = pt::scratch("e2e_stderr.txt");
    int st = std::system((cmdline + " >" + o.string() + " 2>" + e.string()).c_str());
    auto slurp = [](const fs::path& p) {
        std::ifstream f(p);
        return std::string((std::istreambuf_iterator<char>(f)), {});
    };
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
}

std::string env(const char* name) {
    const char* v = std::getenv(name);
    return v ? v : "";
}

}  // namespace

TEST(ParticlesDmEndToEnd, SheetToParticleModel) {
    const std::string src = env("CMDHUB_SOURCE_DIR"), bin = env("CMDHUB_BINARY_DIR") + "/bin/cmdconvert";
    ASSERT_FALSE(src.empty());
    const fs::path dm = pt::scratch("e2e.dm"), cmdf = pt::scratch("e2e.cmd.h5"), model = pt::scratch("e2e.h5"),
                   rep = pt::scratch("e2e.json");
    // 160 m east-west x 100 m north-south, terrain rising east, a town of 12
    // buildings east of x = 60 m.
    auto g = sh("python3 " + src + "/tools/dmgen/dmgen.py --origin 0 0 --size 100 160 --town 60 10 150 90 " +
                "--buildings 12 --z0 1 --slope-east 0.02 --dz 1 --seed 5 --output " + dm.string());
    ASSERT_EQ(g.code, 0) << g.err;
    const std::string dmd = " --from dmd --input " + dm.string() + " --dmd.grid-spacing 1";
    auto c = sh(bin + dmd + " --to cmd --output " + cmdf.string());
    ASSERT_EQ(c.code, 0) << c.err;
    auto p = sh(bin + dmd + " --to particles --output " + model.string() +
                " --particles.d0 1 --particles.n0 2 --particles.lattice sc --particles.fluid-box 0,0,40,100,4.5 --report " +
                rep.string());  // sc: the paper's rule, checked below
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_NE(p.out.find("particles: "), std::string::npos) << p.out;
    EXPECT_NE(p.out.find(" boundary + "), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("bounds x"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("peak memory"), std::string::npos) << p.out;

    const cmd::Dataset grids = cmd::read_cmd_file(cmdf);
    const cmd::GridLayer& z = grids.grids.at("elevation");
    const cmd::GridLayer& h = grids.grids.at("building_height");
    ASSERT_DOUBLE_EQ(z.spec.dx, 1.0);
    const auto want = pt::brute_force_boundary(z, h, 1.0, 2);
    cmd::ParticleAttributes a;
    const cmd::ParticleData got = cmd::read_particle_file(model, &a);
    auto bc = pt::by_column(got, cmd::kBoundary, z.spec);
    auto fc = pt::by_column(got, cmd::kFluid, z.spec);
    ASSERT_EQ(bc.misplaced + fc.misplaced, 0u);
    std::size_t n_boundary = 0, n_fluid = 0, tall = 0;
    for (std::size_t k = 0; k < want.size(); ++k) {
        n_boundary += want[k].size();
        tall += want[k].size() > 2;
        ASSERT_EQ(bc.z[k].size(), want[k].size()) << "column " << k;
        for (std::size_t q = 0; q < want[k].size(); ++q) EXPECT_NEAR(bc.z[k][q], want[k][q], 1e-9);
        // Fluid: column centres x < 40, levels 4.0, 3.0, ... (the water surface
        // 4.5 less d0/2) whose centres are at least d0/2 over Z.
        const double x = z.spec.xc(k % z.spec.nx);
        const double Z = static_cast<double>(z.values[k]) + static_cast<double>(h.values[k]);
        std::vector<double> levels;
        for (double s = 4.0; x < 40 && s >= Z + 0.5 - 1e-9; s -= 1.0) levels.push_back(s);
        n_fluid += levels.size();
        ASSERT_EQ(fc.z[k].size(), levels.size()) << "column " << k;
        for (std::size_t q = 0; q < levels.size(); ++q) EXPECT_NEAR(fc.z[k][q], levels[q], 1e-9);
    }
    EXPECT_GT(tall, 100u) << "the buildings must make walls";
    EXPECT_GT(n_fluid, 1000u) << "the water must reach the shore";
    std::ifstream f(rep);
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j.at("particles").at("boundary").get<std::size_t>(), n_boundary);
    EXPECT_EQ(j.at("particles").at("fluid").get<std::size_t>(), n_fluid);
    EXPECT_EQ(a.crs_epsg, grids.meta.crs_epsg);
}
