// cmdconvert as a user runs it: listing, conversions checked with GDAL, and
// every bad input of SPEC 13 giving one clear line, a non-zero exit and no
// output left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>

#include "../core/test/test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/h5.hpp"
#include "cmdhub/plugin.hpp"

namespace fs = std::filesystem;
using namespace cmd;

namespace {

struct Run {
    int code;
    std::string out;  // stdout
    std::string err;  // stderr
};

Run sh(const std::string& cmdline, const fs::path& dir) {
    std::string o = (dir / "stdout.txt").string(), e = (dir / "stderr.txt").string();
    int st = std::system((cmdline + " >" + o + " 2>" + e).c_str());
    auto slurp = [](const std::string& p) {
        std::ifstream f(p);
        return std::string((std::istreambuf_iterator<char>(f)), {});
    };
    Run r{WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
    fs::remove(o);
    fs::remove(e);
    return r;
}

std::string bin() { return std::string(std::getenv("CMDHUB_BINARY_DIR")) + "/bin/cmdconvert"; }

bool one_line(const std::string& s) {
    return !s.empty() && s.find('\n') == s.size() - 1;
}

// A small town in CMD: contours, points, buildings (one with a courtyard), two grids.
Dataset town() {
    Dataset d;
    d.meta.crs_epsg = 6670;  // JGD2011 / Japan Plane Rectangular CS II
    auto& c = d.shape("contours", GeometryType::Polyline);
    for (int k = 1; k <= 3; ++k) {
        Feature f;
        f.cls = "contour";
        for (int i = 0; i <= 10; ++i) f.parts.resize(1), f.parts[0].push_back({i * 10.0, k * 20.0 + (i % 2)});
        f.attributes["z"] = 2.0 * k;
        f.attributes["kind"] = std::string("main");
        c.features.push_back(f);
    }
    auto& b = d.shape("buildings", GeometryType::Polygon);
    Feature h;
    h.cls = "building";
    h.parts = {{{10, 10}, {30, 10}, {30, 30}, {10, 30}}, {{15, 15}, {25, 15}, {25, 25}, {15, 25}}};
    h.attributes["building_id"] = std::int64_t(1);
    h.attributes["type"] = std::string("solid");
    b.features.push_back(h);
    auto& p = d.shape("elevation_points", GeometryType::Point);
    Feature q;
    q.cls = "spot_height";
    q.parts = {{{50, 50, 3.5}}};
    q.attributes["z"] = 3.5;
    p.features.push_back(q);
    GridLayer e("elevation", GridSpec{0, 0, 5, 5, 20, 12});
    for (std::size_t j = 0; j < 12; ++j)
        for (std::size_t i = 0; i < 20; ++i) e.at(i, j) = 0.1f * static_cast<float>(j);
    e.at(0, 0) = e.nodata;
    d.grids["elevation"] = e;
    d.grids["building_height"] = GridLayer("building_height", GridSpec{0, 0, 5, 5, 20, 12}, 0.0f);
    return d;
}

class Cli : public ::testing::Test {
protected:
    TempDir t;
    fs::path sample;
    void SetUp() override {
        sample = t / "town.cmd.h5";
        write_cmd_file(town(), sample);
    }
    std::vector<fs::path> files_in(const fs::path& d) {
        std::vector<fs::path> v;
        if (fs::exists(d))
            for (auto& e : fs::recursive_directory_iterator(d)) v.push_back(e.path());
        return v;
    }
};

}  // namespace

TEST_F(Cli, ListPluginsShowsKindVersionAndFile) {
    auto r = sh(bin() + " --list-plugins", t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* row : {"reader +cmd +[0-9.]+ +/.*libcmd_reader_cmd\\.so", "writer +cmd +[0-9.]+ +/.*libcmd_writer_cmd\\.so",
                            "writer +geojson +[0-9.]+ +/.*libcmd_writer_geojson\\.so",
                            "writer +raster +[0-9.]+ +/.*libcmd_writer_raster\\.so"})
        EXPECT_TRUE(std::regex_search(r.out, std::regex(row))) << row << "\n" << r.out;
}

TEST_F(Cli, HelpVersionAndHelpPlugin) {
    EXPECT_EQ(sh(bin() + " --help", t.path()).code, 0);
    auto v = sh(bin() + " --version", t.path());
    EXPECT_EQ(v.code, 0);
    EXPECT_NE(v.out.find("cmdconvert "), std::string::npos);
    auto h = sh(bin() + " --help-plugin raster", t.path());
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("--raster.precision"), std::string::npos) << h.out;
}

TEST_F(Cli, CmdRoundTripThroughTheToolIsLossless) {
    auto r = sh(bin() + " --from cmd --to cmd --input " + sample.string() + " --output " + (t / "copy.h5").string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    Dataset a = read_cmd_file(sample), b = read_cmd_file(t / "copy.h5");
    ASSERT_EQ(a.shapes.size(), b.shapes.size());
    for (const auto& [n, L] : a.shapes) {
        ASSERT_EQ(L.features.size(), b.shapes.at(n).features.size());
        for (std::size_t i = 0; i < L.features.size(); ++i) {
            EXPECT_EQ(L.features[i].attributes, b.shapes.at(n).features[i].attributes);
            EXPECT_EQ(L.features[i].parts.size(), b.shapes.at(n).features[i].parts.size());
        }
    }
    EXPECT_EQ(a.grids.at("elevation").values, b.grids.at("elevation").values);
}

TEST_F(Cli, GeojsonIsReadByOgrinfoWithTheCrs) {
    auto out = t / "gj";
    auto r = sh(bin() + " --from cmd --to geojson --input " + sample.string() + " --output " + out.string() +
                    " --report " + (t / "r.json").string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    auto o = sh("ogrinfo -ro -so -al " + (out / "buildings.geojson").string(), t.path());
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_NE(o.out.find("Feature Count: 1"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("Polygon"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("Japan Plane Rectangular CS II"), std::string::npos) << o.out;
    auto c = sh("ogrinfo -ro -so -al " + (out / "contours.geojson").string(), t.path());
    EXPECT_NE(c.out.find("Feature Count: 3"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("z: Real"), std::string::npos) << c.out;
    // the courtyard is a hole: the area is 20*20 - 10*10
    auto a = sh("ogrinfo -ro -q -dialect SQLite -sql \"SELECT ST_Area(geometry) AS a FROM buildings\" " +
                    (out / "buildings.geojson").string(),
                t.path());
    EXPECT_NE(a.out.find("a (Real) = 300"), std::string::npos) << a.out << a.err;
    EXPECT_TRUE(fs::exists(t / "r.json"));
}

TEST_F(Cli, RasterIsReadByGdalinfoWithGeoreference) {
    auto out = t / "ras";
    auto r = sh(bin() + " --from cmd --to raster --input " + sample.string() + " --output " + out.string(), t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    auto g = sh("gdalinfo -stats " + (out / "elevation.asc").string(), t.path());
    ASSERT_EQ(g.code, 0) << g.err;
    EXPECT_NE(g.out.find("Size is 20, 12"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Origin = (0.000000000000000,60.000000000000000)"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Pixel Size = (5.000000000000000,-5.000000000000000)"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("Japan Plane Rectangular CS II"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("NoData Value=-9999"), std::string::npos) << g.out;
    // north row first: the top-left pixel is the northernmost row, z = 0.1 * 11
    auto p = sh("gdallocationinfo -valonly " + (out / "elevation.asc").string() + " 3 0", t.path());
    EXPECT_NEAR(std::stod(p.out), 1.1, 1e-3) << p.out;
    auto q = sh("gdallocationinfo -valonly " + (out / "elevation.asc").string() + " 0 11", t.path());
    EXPECT_NEAR(std::stod(q.out), -9999, 1e-3) << q.out;
}

// ---- bad input: one clear line, non-zero exit, nothing left behind --------

TEST_F(Cli, MissingPluginListsWhatIsAvailable) {
    auto r = sh(bin() + " --from cmd --to shapefile --input " + sample.string() + " --output " + (t / "o").string(),
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("no writer plugin named 'shapefile'"), std::string::npos) << r.err;
    auto avail = r.err.substr(r.err.find("available writers: "));
    for (const char* w : {"cmd", "geojson", "raster"}) EXPECT_NE(avail.find(w), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

TEST_F(Cli, PluginOfAnotherAbiIsRefusedNamingBothVersions) {
    auto r = sh(bin() + " --plugin-path " + CMDHUB_FIXTURE_DIR "/abi --from cmd --to oldabi --input " +
                    sample.string() + " --output " + (t / "o").string(),
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("ABI version 999"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("ABI version " + std::to_string(kPluginAbiVersion)), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

TEST_F(Cli, FileInThePluginPathThatIsNotAPlugin) {
    fs::create_directories(t / "junk");
    std::ofstream(t / "junk" / "libcmd_writer_junk.so") << "this is not a shared library";
    // a real shared library that is not ours
    fs::copy_file(fs::path(std::getenv("CMDHUB_BINARY_DIR")) / "lib" / "libcmdhub.so", t / "junk" / "libcmd_writer_foreign.so");
    for (const char* name : {"junk", "foreign"}) {
        auto r = sh(bin() + " --plugin-path " + (t / "junk").string() + " --from cmd --to " + name + " --input " +
                        sample.string() + " --output " + (t / "o").string(),
                    t.path());
        EXPECT_NE(r.code, 0);
        EXPECT_TRUE(one_line(r.err)) << r.err;
        EXPECT_NE(r.err.find("not a cmdhub plugin"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(t / "o"));
    }
    // listing still works, and says what it skipped
    auto l = sh(bin() + " --plugin-path " + (t / "junk").string() + " --list-plugins", t.path());
    EXPECT_EQ(l.code, 0);
    EXPECT_NE(l.err.find("skipped"), std::string::npos) << l.err;
}

TEST_F(Cli, CorruptTruncatedAndNewerCmdFiles) {
    std::ofstream(t / "corrupt.h5") << "garbage garbage garbage";
    fs::copy_file(sample, t / "trunc.h5");
    fs::resize_file(t / "trunc.h5", fs::file_size(sample) / 2);
    fs::copy_file(sample, t / "newer.h5");
    {
        hid_t f = H5Fopen((t / "newer.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Adelete(f, "schema_version");
        h5::set_attr(f, "schema_version", std::int32_t(kCmdSchemaVersion + 7));
        H5Fclose(f);
    }
    for (const char* name : {"corrupt.h5", "trunc.h5", "newer.h5"}) {
        auto r = sh(bin() + " --from cmd --to geojson --input " + (t / name).string() + " --output " + (t / "o").string(),
                    t.path());
        EXPECT_NE(r.code, 0) << name;
        EXPECT_TRUE(one_line(r.err)) << r.err;
        EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(t / "o")) << name;
    }
    auto r = sh(bin() + " --from cmd --to cmd --input " + (t / "newer.h5").string() + " --output " + (t / "o.h5").string(), t.path());
    EXPECT_NE(r.err.find("version " + std::to_string(kCmdSchemaVersion + 7)), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownOptionListsValidOnes) {
    auto r = sh(bin() + " --from cmd --to raster --input " + sample.string() + " --output " + (t / "o").string() +
                    " --raster.precison 4",
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("raster.precison"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("layers, precision"), std::string::npos) << r.err;
    auto s = sh(bin() + " --from cmd --to raster --input " + sample.string() + " --output " + (t / "o").string() +
                    " --dmd.dz 2",
                t.path());
    EXPECT_NE(s.code, 0);
    EXPECT_NE(s.err.find("'dmd' is not the reader (cmd) or the writer (raster)"), std::string::npos) << s.err;
    auto u = sh(bin() + " --from cmd --to raster --frobnicate", t.path());
    EXPECT_NE(u.code, 0);
    EXPECT_TRUE(one_line(u.err)) << u.err;
    auto v = sh(bin() + " --from cmd --to raster --input " + sample.string() + " --output " + (t / "o").string() +
                    " --raster.precision lots",
                t.path());
    EXPECT_NE(v.code, 0);
    EXPECT_NE(v.err.find("'lots' is not an integer"), std::string::npos) << v.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

TEST_F(Cli, MissingInputFile) {
    auto r = sh(bin() + " --from cmd --to geojson --input " + (t / "nope.h5").string() + " --output " +
                    (t / "o").string(),
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("nope.h5: no such file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

TEST_F(Cli, UnwritableOutput) {
    std::ofstream(t / "plainfile") << "x";  // a file where a folder is needed
    for (std::string to : {"cmd", "geojson", "raster"}) {
        auto r = sh(bin() + " --from cmd --to " + to + " --input " + sample.string() + " --output " +
                        (t / "plainfile" / "out").string(),
                    t.path());
        EXPECT_NE(r.code, 0) << to;
        EXPECT_TRUE(one_line(r.err)) << r.err;
        EXPECT_NE(r.err.find("plainfile"), std::string::npos) << r.err;
    }
    EXPECT_EQ(files_in(t.path()).size(), 2u);  // town.cmd.h5 and plainfile only
}

TEST_F(Cli, PluginExceptionNamesThePluginAndLeavesNothing) {
    auto r = sh(bin() + " --plugin-path " CMDHUB_FIXTURE_DIR "/throwing --from cmd --to throwing --input " +
                    sample.string() + " --output " + (t / "o").string(),
                t.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("throwing writer: disk on fire"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

// ---- issue 15: one convention for options and exit codes ------------------

TEST_F(Cli, UsageErrorsExit2AndFailuresExit1) {
    const std::string base = bin() + " --from cmd --to raster --input " + sample.string() + " --output " +
                             (t / "o").string();
    // Checked by the plugin itself, still a usage error.
    auto p = sh(base + " --raster.precision 20", t.path());
    EXPECT_EQ(p.code, 2) << p.err;
    EXPECT_TRUE(one_line(p.err)) << p.err;
    EXPECT_NE(p.err.find("raster.precision must be 0..12"), std::string::npos) << p.err;
    EXPECT_EQ(sh(base + " --raster.precison 4", t.path()).code, 2);
    EXPECT_EQ(sh(base + " --frobnicate", t.path()).code, 2);
    EXPECT_EQ(sh(bin() + " --from cmd --to raster", t.path()).code, 2);
    auto f = sh(bin() + " --from cmd --to raster --input " + (t / "nope.h5").string() + " --output " +
                    (t / "o").string(),
                t.path());
    EXPECT_EQ(f.code, 1) << f.err;
    EXPECT_FALSE(fs::exists(t / "o"));
}

TEST_F(Cli, AnOptionalOptionIsNotGivenUntilGiven) {
    auto h = sh(bin() + " --help-plugin raster", t.path());
    EXPECT_NE(h.out.find("--raster.layers <text> (optional)"), std::string::npos) << h.out;
    EXPECT_NE(h.out.find("--raster.precision <integer> (default 3)"), std::string::npos) << h.out;
    const std::string base = bin() + " --from cmd --to raster --input " + sample.string() + " --output ";
    auto all = sh(base + (t / "all").string() + " --report " + (t / "all.json").string(), t.path());
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_TRUE(fs::exists(t / "all" / "elevation.asc") && fs::exists(t / "all" / "building_height.asc"));
    std::ifstream rj(t / "all.json");
    const std::string report((std::istreambuf_iterator<char>(rj)), {});
    EXPECT_NE(report.find("\"layers\": \"not given\""), std::string::npos) << report;
    auto one = sh(base + (t / "one").string() + " --raster.layers elevation", t.path());
    ASSERT_EQ(one.code, 0) << one.err;
    EXPECT_TRUE(fs::exists(t / "one" / "elevation.asc"));
    EXPECT_FALSE(fs::exists(t / "one" / "building_height.asc"));
    // Given, but naming nothing: an error, not "all".
    auto none = sh(base + (t / "none").string() + " --raster.layers=", t.path());
    EXPECT_EQ(none.code, 2) << none.err;
    EXPECT_NE(none.err.find("names no grid layer"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(t / "none"));
}

TEST_F(Cli, TheSnakeCaseSpellingOfAnOptionWorksWithAWarning) {
    const fs::path sheets = fs::path(CMDHUB_SOURCE_DIR) / "tools" / "demo-data" / "09LD013.dm";
    auto r = sh(bin() + " --from dmd --to geojson --input " + sheets.string() + " --output " + (t / "gj").string() +
                    " --dmd.grid_spacing none --dmd.grid_spacing none --dmd.join_tolerance 0.02 --report " +
                    (t / "r.json").string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    // One line per old spelling, however often it is given.
    EXPECT_EQ(r.err,
              "cmdconvert: warning: dmd: 'grid_spacing' is the old spelling of 'grid-spacing'; it will stop working\n"
              "cmdconvert: warning: dmd: 'join_tolerance' is the old spelling of 'join-tolerance'; it will stop working\n");
    std::ifstream rj(t / "r.json");
    const auto j = nlohmann::json::parse(rj);
    EXPECT_EQ(j["reader"]["options"]["grid-spacing"], "none");
    EXPECT_EQ(j["warnings"].size(), 2u);
}
