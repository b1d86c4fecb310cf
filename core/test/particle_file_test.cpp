#include <gtest/gtest.h>

#include <fstream>

#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"
#include "cmdhub/particle_file.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace cmd;

TEST(ParticleFile, RoundTripWithAndWithoutSolverFields) {
    TempDir t;
    ParticleData p;
    for (int i = 0; i < 100; ++i) p.push(i * 0.5, -i * 0.25, 3.0 + i, i % 2 ? kFluid : kBoundary, 1000 + i, i % 7);
    ParticleAttributes a{0.5, 2, 0.6, 6670, 0, 0};
    write_particle_file(t / "m.h5", p, a);
    EXPECT_TRUE(fs::exists(t / "m.h5.xmf"));
    ParticleAttributes b;
    ParticleData q = read_particle_file(t / "m.h5", &b);
    EXPECT_EQ(q.x, p.x);
    EXPECT_EQ(q.y, p.y);
    EXPECT_EQ(q.z, p.z);
    EXPECT_EQ(q.kind, p.kind);
    EXPECT_EQ(q.id, p.id);
    EXPECT_EQ(q.group, p.group);
    EXPECT_FALSE(q.has_solver_fields());
    EXPECT_EQ(b.d0, 0.5);
    EXPECT_EQ(b.n0, 2);
    EXPECT_EQ(b.crs_epsg, 6670);

    p.vx.assign(100, 1.0); p.vy.assign(100, 2.0); p.vz.assign(100, 3.0);
    p.density.assign(100, 1000.0); p.pressure.assign(100, 5.0);
    a.time = 1.5;
    a.step = 42;
    write_particle_file(t / "s.h5", p, a);
    q = read_particle_file(t / "s.h5", &b);
    EXPECT_EQ(q.vz, p.vz);
    EXPECT_EQ(q.pressure, p.pressure);
    EXPECT_EQ(b.step, 42);
    EXPECT_EQ(b.time, 1.5);
    // the sidecar names the HDF5 file and the point count
    std::ifstream x(t / "s.h5.xmf");
    std::string xml((std::istreambuf_iterator<char>(x)), {});
    EXPECT_NE(xml.find("s.h5:/particles/position"), std::string::npos);
    EXPECT_NE(xml.find("NumberOfElements=\"100\""), std::string::npos);
}

// The vertex cells of the sidecar's topology (what ParaView's Xdmf3 readers
// draw) are stored: /particles/connectivity = 0..N-1, compressed.
TEST(ParticleFile, SidecarTopologyIsOneStoredVertexCellPerParticle) {
    TempDir t;
    ParticleData p;
    for (int i = 0; i < 70000; ++i) p.push(i, 0, 0, kFluid, 5 + i, 1);  // more than one 65536-row chunk
    write_particle_file(t / "c.h5", p, {});
    h5::Handle f = h5::open_file(t / "c.h5");
    h5::Handle g = h5::open_group(f, "particles", "c.h5");
    const auto c = h5::read<std::int32_t>(g, "connectivity", "c.h5");
    ASSERT_EQ(c.size(), p.size());
    for (std::size_t i = 0; i < c.size(); ++i) ASSERT_EQ(c[i], static_cast<std::int32_t>(i)) << "row " << i;
    EXPECT_LT(fs::file_size(t / "c.h5"), 70000u * 37u + 20000u) << "the connectivity should cost almost nothing";
    std::ifstream x(t / "c.h5.xmf");
    std::string xml((std::istreambuf_iterator<char>(x)), {});
    EXPECT_NE(xml.find("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"70000\" NodesPerElement=\"1\">"),
              std::string::npos) << xml;
    EXPECT_NE(xml.find("c.h5:/particles/connectivity"), std::string::npos) << xml;
    // An empty file still has a (contiguous, empty) connectivity.
    write_particle_file(t / "e.h5", ParticleData{}, {});
    h5::Handle fe = h5::open_file(t / "e.h5");
    h5::Handle ge = h5::open_group(fe, "particles", "e.h5");
    EXPECT_TRUE(h5::read<std::int32_t>(ge, "connectivity", "e.h5").empty());
}

TEST(ParticleFile, MismatchedFieldsAreRefusedAndNothingWritten) {
    TempDir t;
    ParticleData p;
    p.push(0, 0, 0, kFluid, 1, 1);
    p.kind.push_back(kFluid);
    EXPECT_THROW(write_particle_file(t / "m.h5", p, {}), Error);
    EXPECT_FALSE(fs::exists(t / "m.h5"));
    EXPECT_FALSE(fs::exists(t / "m.h5.xmf"));
}

TEST(ParticleFile, CmdFileIsNotAParticleFile) {
    TempDir t;
    std::ofstream(t / "junk.h5") << "not hdf5";
    EXPECT_THROW(read_particle_file(t / "junk.h5"), InputError);
}

// Schema 2: boundary normals round-trip (float32 on disk, N x 3), the sidecar
// shows them as a vector attribute, the file says version 2.
TEST(ParticleFile, NormalsRoundTripAsFloat32Vectors) {
    TempDir t;
    ParticleData p;
    for (int i = 0; i < 50; ++i) {
        p.push(i, 2 * i, -i, i < 30 ? kBoundary : kFluid, 7 + i, 0);
        p.normal_x.push_back(i < 30 ? 0.1 * i : 0.0);
        p.normal_y.push_back(i < 30 ? -0.25 : 0.0);
        p.normal_z.push_back(i < 30 ? 0.5 + i : 0.0);
    }
    write_particle_file(t / "n.h5", p, {});
    ParticleAttributes b;
    ParticleData q = read_particle_file(t / "n.h5", &b);
    EXPECT_EQ(b.schema_version, 2);
    ASSERT_TRUE(q.has_normals());
    ASSERT_EQ(q.normal_x.size(), 50u);
    for (int i = 0; i < 50; ++i) {
        EXPECT_EQ(q.normal_x[i], static_cast<double>(static_cast<float>(p.normal_x[i])));
        EXPECT_EQ(q.normal_y[i], static_cast<double>(static_cast<float>(p.normal_y[i])));
        EXPECT_EQ(q.normal_z[i], static_cast<double>(static_cast<float>(p.normal_z[i])));
    }
    {
        h5::Handle f = h5::open_file(t / "n.h5");
        h5::Handle g = h5::open_group(f, "particles", "n.h5");
        h5::Handle ds(H5Dopen2(g, "normal", H5P_DEFAULT));
        h5::Handle type(H5Dget_type(ds));
        EXPECT_EQ(H5Tget_class(type), H5T_FLOAT);
        EXPECT_EQ(H5Tget_size(type), 4u);
        EXPECT_EQ(h5::read<float>(g, "normal", "n.h5", 3).size(), 150u);
    }
    std::ifstream x(t / "n.h5.xmf");
    std::string xml((std::istreambuf_iterator<char>(x)), {});
    EXPECT_NE(xml.find("<Attribute Name=\"normal\" AttributeType=\"Vector\" Center=\"Node\">"), std::string::npos) << xml;
    EXPECT_NE(xml.find("Dimensions=\"50 3\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">n.h5:/particles/normal"),
              std::string::npos) << xml;
    // Rows of a share carry their normals.
    ParticleData r = read_particle_file_rows(t / "n.h5", nullptr, 10, 5);
    ASSERT_EQ(r.normal_z.size(), 5u);
    EXPECT_EQ(r.normal_z[0], q.normal_z[10]);
    // Without normals: none in the file, none in the sidecar.
    ParticleData plain = p;
    plain.normal_x.clear(), plain.normal_y.clear(), plain.normal_z.clear();
    write_particle_file(t / "plain.h5", plain, {});
    EXPECT_FALSE(read_particle_file(t / "plain.h5").has_normals());
    std::ifstream x2(t / "plain.h5.xmf");
    std::string xml2((std::istreambuf_iterator<char>(x2)), {});
    EXPECT_EQ(xml2.find("normal"), std::string::npos);
    // The series sidecar lists them where a snapshot has them.
    write_xdmf_series(t / "series.xmf", {{0.0, "n.h5", 50, true}, {0.5, "plain.h5", 50}}, false);
    std::ifstream x3(t / "series.xmf");
    std::string xml3((std::istreambuf_iterator<char>(x3)), {});
    EXPECT_NE(xml3.find("n.h5:/particles/normal"), std::string::npos);
    EXPECT_EQ(xml3.find("plain.h5:/particles/normal"), std::string::npos);
}

// Version-1 files (made before the convention of schema 2) are still read and
// say so; a file is written with the version it is given, and normals need 2.
TEST(ParticleFile, VersionOneFilesAreReadAndKeepTheirVersion) {
    TempDir t;
    ParticleData p;
    for (int i = 0; i < 10; ++i) p.push(i, 0, 0, kBoundary, i, 0);
    ParticleAttributes v1;
    v1.schema_version = 1;
    write_particle_file(t / "v1.h5", p, v1);
    {
        h5::Handle f = h5::open_file(t / "v1.h5");
        EXPECT_EQ(h5::get_attr<std::int32_t>(f, "schema_version", "v1.h5"), 1);
    }
    ParticleAttributes b;
    ParticleData q = read_particle_file(t / "v1.h5", &b);
    EXPECT_EQ(b.schema_version, 1);
    EXPECT_FALSE(q.has_normals());
    EXPECT_EQ(q.size(), 10u);
    // The default is the current version.
    write_particle_file(t / "v2.h5", p, {});
    read_particle_file(t / "v2.h5", &b);
    EXPECT_EQ(b.schema_version, kParticleSchemaVersion);
    EXPECT_EQ(kParticleSchemaVersion, 2);
    // Normals in a version-1 file, or a version this cmdhub does not know: refused, nothing written.
    p.normal_x.assign(10, 0.0), p.normal_y.assign(10, 0.0), p.normal_z.assign(10, 0.5);
    EXPECT_THROW(write_particle_file(t / "bad1.h5", p, v1), Error);
    EXPECT_FALSE(fs::exists(t / "bad1.h5"));
    ParticleAttributes v3;
    v3.schema_version = 3;
    EXPECT_THROW(write_particle_file(t / "bad3.h5", p, v3), Error);
    EXPECT_FALSE(fs::exists(t / "bad3.h5"));
    // Normals of the wrong length.
    p.normal_z.pop_back();
    EXPECT_THROW(write_particle_file(t / "badn.h5", p, {}), Error);
    EXPECT_FALSE(fs::exists(t / "badn.h5"));
}

// A file of a newer schema than this cmdhub knows is refused, naming both.
TEST(ParticleFile, NewerSchemaIsRefused) {
    TempDir t;
    ParticleData p;
    p.push(0, 0, 0, kFluid, 1, 1);
    write_particle_file(t / "new.h5", p, {});
    {
        h5::Handle f = h5::open_file_rw(t / "new.h5");
        H5Adelete(f, "schema_version");
        h5::set_attr(f, "schema_version", std::int32_t(kParticleSchemaVersion + 1));
    }
    try {
        read_particle_file(t / "new.h5");
        FAIL() << "a newer schema was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("particle schema version 3, but this cmdhub reads 1 to 2"),
                  std::string::npos) << e.what();
    }
}

// The write tells its progress: shares after each dataset, increasing, ending at 1.
TEST(ParticleFile, WriteReportsItsProgress) {
    TempDir t;
    ParticleData p;
    for (int i = 0; i < 100; ++i) {
        p.push(i, 0, 0, kBoundary, i, 0);
        p.normal_x.push_back(0), p.normal_y.push_back(0), p.normal_z.push_back(0.5);
    }
    std::vector<double> seen;
    write_particle_file(t / "p.h5", p, {}, [&](double s) { seen.push_back(s); });
    ASSERT_GE(seen.size(), 3u);
    for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_LT(seen[k - 1], seen[k]);
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

// append copies one particle with every field the source has.
TEST(ParticleFile, AppendCopiesEveryFieldPresent) {
    ParticleData p;
    p.push(1, 2, 3, kBoundary, 9, 4);
    p.push(4, 5, 6, kFluid, 10, 1);
    ParticleData q;
    q.append(p, 1);
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(q.id[0], 10u);
    EXPECT_FALSE(q.has_normals());
    EXPECT_FALSE(q.has_solver_fields());
    p.normal_x = {0.1, 0.2}, p.normal_y = {0.3, 0.4}, p.normal_z = {0.5, 0.6};
    p.vx = {1, 2}, p.vy = {3, 4}, p.vz = {5, 6}, p.density = {1000, 1001}, p.pressure = {7, 8};
    ParticleData r;
    r.append(p, 1);
    r.append(p, 0);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r.normal_z, (std::vector<double>{0.6, 0.5}));
    EXPECT_EQ(r.vy, (std::vector<double>{4, 3}));
    EXPECT_EQ(r.density, (std::vector<double>{1001, 1000}));
    EXPECT_EQ(r.pressure, (std::vector<double>{8, 7}));
    EXPECT_EQ(r.group, (std::vector<std::int32_t>{1, 4}));
}
