// The CMD file round trip is lossless, and bad files are refused clearly.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace cmd;

namespace {

Dataset sample_dataset() {
    Dataset d;
    d.meta.crs_epsg = 6670;
    d.meta.provenance.push_back({"a.dm", "dmd 1.0", "x=1"});
    d.meta.extra["sheet"] = "JF613";
    auto& pts = d.shape("elevation_points", GeometryType::Point);
    for (int i = 0; i < 5; ++i) {
        Feature f;
        f.cls = i % 2 ? "control_point" : "spot_height";
        f.parts = {{Node{1000.0 + i, 2000.5 - i, 10.0 * i}}};
        f.attributes["z"] = 10.0 * i;
        f.attributes["code"] = std::int64_t(7301 + i);
        if (i != 3) f.attributes["name"] = std::string("点") + std::to_string(i);  // UTF-8, one null
        d.shapes.at("elevation_points").features.push_back(f);
    }
    (void)pts;
    auto& b = d.shape("buildings", GeometryType::Polygon);
    Feature f;
    f.cls = "building";
    f.parts = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}, {{2, 2}, {4, 2}, {4, 4}, {2, 2}}};
    f.attributes["building_id"] = std::int64_t(1);
    f.attributes["height"] = AttributeValue{};  // null
    b.features.push_back(f);
    d.shape("empty_layer", GeometryType::Polyline);
    GridLayer g("elevation", GridSpec{100, 200, 2, 3, 4, 3});
    for (std::size_t k = 0; k < g.values.size(); ++k) g.values[k] = 0.5f * k;
    g.values[5] = g.nodata;
    d.grids["elevation"] = g;
    return d;
}

void expect_equal(const Dataset& a, const Dataset& b) {
    EXPECT_EQ(a.meta.crs_epsg, b.meta.crs_epsg);
    EXPECT_EQ(a.meta.extra, b.meta.extra);
    ASSERT_EQ(a.meta.provenance.size(), b.meta.provenance.size());
    for (std::size_t i = 0; i < a.meta.provenance.size(); ++i)
        EXPECT_EQ(a.meta.provenance[i].plugin, b.meta.provenance[i].plugin);
    ASSERT_EQ(a.shapes.size(), b.shapes.size());
    for (const auto& [name, L] : a.shapes) {
        const auto& M = b.shapes.at(name);
        EXPECT_EQ(L.geometry, M.geometry);
        ASSERT_EQ(L.features.size(), M.features.size()) << name;
        for (std::size_t i = 0; i < L.features.size(); ++i) {
            const auto &f = L.features[i], &g = M.features[i];
            EXPECT_EQ(f.cls, g.cls);
            // null and absent are the same thing: compare without nulls
            auto strip = [](std::map<std::string, AttributeValue> m) {
                std::erase_if(m, [](const auto& kv) { return type_of(kv.second) == AttributeType::Null; });
                return m;
            };
            EXPECT_EQ(strip(f.attributes), strip(g.attributes)) << name << " " << i;
            ASSERT_EQ(f.parts.size(), g.parts.size());
            for (std::size_t p = 0; p < f.parts.size(); ++p) {
                ASSERT_EQ(f.parts[p].size(), g.parts[p].size());
                for (std::size_t k = 0; k < f.parts[p].size(); ++k) {
                    EXPECT_EQ(f.parts[p][k].x, g.parts[p][k].x);
                    EXPECT_EQ(f.parts[p][k].y, g.parts[p][k].y);
                    EXPECT_EQ(f.parts[p][k].has_z(), g.parts[p][k].has_z());
                    if (f.parts[p][k].has_z()) EXPECT_EQ(f.parts[p][k].z, g.parts[p][k].z);
                }
            }
        }
    }
    ASSERT_EQ(a.grids.size(), b.grids.size());
    for (const auto& [name, G] : a.grids) {
        const auto& H = b.grids.at(name);
        EXPECT_EQ(G.spec, H.spec);
        EXPECT_EQ(G.values, H.values);
        EXPECT_EQ(G.nodata, H.nodata);
    }
}

}  // namespace

TEST(CmdFile, RoundTripIsLossless) {
    TempDir t;
    Dataset d = sample_dataset();
    write_cmd_file(d, t / "a.cmd.h5");
    Dataset e = read_cmd_file(t / "a.cmd.h5");
    expect_equal(d, e);
    // attribute with integers and a null: the null stays null, not 0
    EXPECT_FALSE(e.shapes.at("buildings").features[0].get_real("height").has_value());
    EXPECT_FALSE(e.shapes.at("elevation_points").features[3].get_text("name").has_value());
}

TEST(CmdFile, RandomDatasetsRoundTrip) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1e5, 1e5);
    for (int trial = 0; trial < 5; ++trial) {
        Dataset d;
        auto& L = d.shape("lines", GeometryType::Polyline);
        int nf = 1 + rng() % 50;
        for (int i = 0; i < nf; ++i) {
            Feature f;
            f.cls = "c" + std::to_string(rng() % 3);
            int np = 1 + rng() % 3;
            for (int p = 0; p < np; ++p) {
                Ring r;
                int nn = rng() % 20;
                for (int k = 0; k < nn; ++k) r.push_back({u(rng), u(rng), (rng() % 2) ? u(rng) : NAN});
                f.parts.push_back(r);
            }
            f.attributes["v"] = u(rng);
            f.attributes["k"] = std::int64_t(rng());
            L.features.push_back(f);
        }
        TempDir t;
        write_cmd_file(d, t / "r.h5");
        expect_equal(d, read_cmd_file(t / "r.h5"));
    }
}

TEST(CmdFile, TruncatedFileIsRefusedWithItsName) {
    TempDir t;
    write_cmd_file(sample_dataset(), t / "a.h5");
    auto size = fs::file_size(t / "a.h5");
    for (double frac : {0.0, 0.1, 0.5, 0.9}) {
        fs::copy_file(t / "a.h5", t / "b.h5", fs::copy_options::overwrite_existing);
        fs::resize_file(t / "b.h5", static_cast<std::uintmax_t>(size * frac));
        try {
            read_cmd_file(t / "b.h5");
            FAIL() << "truncated to " << frac << " was read";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("b.h5"), std::string::npos) << e.what();
        }
    }
}

TEST(CmdFile, NewerSchemaVersionIsRefusedNamingBothVersions) {
    TempDir t;
    write_cmd_file(sample_dataset(), t / "a.h5");
    {
        hid_t f = H5Fopen((t / "a.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        H5Adelete(f, "schema_version");
        h5::set_attr(f, "schema_version", std::int32_t(kCmdSchemaVersion + 1));
        H5Fclose(f);
    }
    try {
        read_cmd_file(t / "a.h5");
        FAIL();
    } catch (const InputError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("version " + std::to_string(kCmdSchemaVersion + 1)), std::string::npos) << m;
        EXPECT_NE(m.find(std::to_string(kCmdSchemaVersion)), std::string::npos) << m;
    }
}

TEST(CmdFile, NotHdf5IsRefused) {
    TempDir t;
    std::ofstream(t / "x.h5") << "hello";
    EXPECT_THROW(read_cmd_file(t / "x.h5"), InputError);
    EXPECT_THROW(read_cmd_file(t / "missing.h5"), InputError);
}

TEST(CmdFile, FailedWriteLeavesNothingBehind) {
    TempDir t;
    Dataset d = sample_dataset();
    d.shapes.at("buildings").features[0].attributes["mixed"] = std::string("text");
    d.shapes.at("buildings").features.push_back(d.shapes.at("buildings").features[0]);
    d.shapes.at("buildings").features[1].attributes["mixed"] = 1.5;  // text and number: refused
    EXPECT_THROW(write_cmd_file(d, t / "out" / "a.h5"), Error);
    EXPECT_FALSE(fs::exists(t / "out"));
}
