// Whole runs through run_case (what the plugin does): exact restart,
// snapshots and their XDMF series, solver faults, open sides.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"
#include "run/run.hpp"
#include "sph_test_util.hpp"

namespace fs = std::filesystem;
using KV = std::vector<std::pair<std::string, std::string>>;

namespace {

fs::path scratch(const std::string& name) { return sphtest::scratch("cmd_sph_test", name); }

// A small 2D dam break: a 10 x 20 column in a 40 wide tank; with
// `left_wall_building`, the left wall (x < 0) is building 7.
fs::path dam_model(const fs::path& dir, bool left_wall_building = false) {
    cmd::sph::TankSpec s;
    s.d0 = 0.05;
    s.nx = 40;
    s.fx = 10;
    s.fz = 20;
    s.nz_wall = 24;
    s.ny = 0;
    cmd::ParticleAttributes a;
    a.d0 = s.d0;
    a.n0 = s.layers;
    a.smoothing_length = 1.2 * s.d0;
    const fs::path m = dir / "model.h5";
    cmd::ParticleData p = cmd::sph::tank_model(s);
    if (left_wall_building)
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p.kind[i] == cmd::kBoundary && p.x[i] < 0) p.group[i] = 7;
    cmd::write_particle_file(m, p, a);
    return m;
}

// Fluid without walls, falling from z = 1 m.
fs::path falling_model(const fs::path& dir) {
    cmd::ParticleData p;
    std::uint64_t id = 1;
    for (int i = 0; i < 10; ++i)
        for (int k = 0; k < 5; ++k) p.push((i + 0.5) * 0.1, 0, 1 + (k + 0.5) * 0.1, cmd::kFluid, id++, 1);
    cmd::ParticleAttributes a;
    a.d0 = 0.1;
    cmd::write_particle_file(dir / "model.h5", p, a);
    return dir / "model.h5";
}

KV dam_keys() {
    return {{"sph.dimensions", "2"}, {"fluid.max-speed", "4.5"}, {"sph.reorder-every", "7"},
            {"time.progress-every", "1e9"}};
}

// The dam break with every hazard output: maps on the tank's grid (cells of
// d0; arrival of 0.05 m), the force on the left wall (building 7, with its
// footprint in the grid file), three gauges. Maps and forces every 0.004 s,
// gauges every 0.015 s: neither is a divisor of the checkpoint times below,
// so a restart has to keep the schedule of the next samples.
KV hazard_keys(const fs::path& dir) {
    const cmd::ShapeLayer b = sphtest::left_wall_footprint(7);
    const fs::path grid = sphtest::write_tank_grid(dir, 0.05, 40, 6676, &b);
    std::ofstream(dir / "gauges.csv") << "name,x,y\nreservoir,0.25,0\nfront,0.8,0\nfar,1.6,0\n";
    std::ofstream(dir / "sensors.csv") << "name,x,y,z\nback wall,0,0,0.1\nfloor,0.6,0,0\n";
    KV k = dam_keys();
    k.insert(k.end(), {{"time.output-every", "0.05"}, {"hazard.grid", grid.string()}, {"hazard.every", "0.004"},
                       {"hazard.arrival-depth", "0.05"}, {"hazard.forces", "true"},
                       {"probes.file", (dir / "gauges.csv").string()}, {"probes.every", "0.015"},
                       {"sensors.file", (dir / "sensors.csv").string()}, {"sensors.every", "0.006"}});
    return k;
}

// Runs `keys` plus `more` from the model into `out`; returns the report.
cmd::Report run(const KV& keys, const KV& more, const fs::path& model, const fs::path& out, bool quiet = true) {
    KV kv = keys;
    kv.insert(kv.end(), more.begin(), more.end());
    cmd::Report r;
    r.quiet = quiet;
    cmd::sph::run_case(sphtest::make_config(kv), {model, out, ""}, r, {});
    return r;
}

std::vector<std::string> files_like(const fs::path& dir, const std::string& prefix) {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind(prefix, 0) == 0) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
}

cmd::ParticleData last_snapshot(const cmd::Report& r) {
    return cmd::read_particle_file(r.json.at("sph").at("last_snapshot").get<std::string>());
}

}  // namespace

TEST(SphRun, RestartContinuesBitForBit) {
    const fs::path dir = scratch("restart");
    const fs::path model = dam_model(dir);
    KV keys = dam_keys();
    // Uninterrupted run to 0.1 s.
    KV full = keys;
    full.push_back({"time.end", "0.1"});
    full.push_back({"time.output-every", "0.05"});
    cmd::Report r_full;
    r_full.quiet = true;
    cmd::sph::run_case(sphtest::make_config(full), {model, dir / "full", ""}, r_full, {});
    // Run to 0.05 s with a checkpoint there, then restart it to 0.1 s.
    KV first = keys;
    first.push_back({"time.end", "0.05"});
    first.push_back({"time.checkpoint-every", "0.05"});
    cmd::Report r1;
    r1.quiet = true;
    cmd::sph::run_case(sphtest::make_config(first), {model, dir / "part", ""}, r1, {});
    ASSERT_TRUE(fs::exists(dir / "part" / "checkpoint.json"));
    KV second = keys;
    second.push_back({"time.end", "0.1"});
    second.push_back({"restart.from", (dir / "part" / "checkpoint.json").string()});
    cmd::Report r2;
    r2.quiet = true;
    cmd::sph::run_case(sphtest::make_config(second), {model, dir / "part", ""}, r2, {});

    EXPECT_EQ(r_full.json["sph"]["last_step"], r2.json["sph"]["last_step"]);
    EXPECT_TRUE(r2.json["sph"]["restarted"].get<bool>());
    const auto a = last_snapshot(r_full), b = last_snapshot(r2);
    ASSERT_EQ(a.size(), b.size());
    const double moved = *std::max_element(a.vx.begin(), a.vx.end());
    EXPECT_GT(moved, 0.1) << "the column should be collapsing";
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], b.id[i]) << "particle order differs at " << i;
        ASSERT_EQ(a.x[i], b.x[i]) << "id " << a.id[i];
        ASSERT_EQ(a.z[i], b.z[i]) << "id " << a.id[i];
        ASSERT_EQ(a.vx[i], b.vx[i]) << "id " << a.id[i];
        ASSERT_EQ(a.vz[i], b.vz[i]) << "id " << a.id[i];
        ASSERT_EQ(a.density[i], b.density[i]) << "id " << a.id[i];
    }
    // The series lists every snapshot, the restarted ones after the first.
    std::ifstream xs(dir / "part" / "snapshots.xmf");
    std::stringstream ss;
    ss << xs.rdbuf();
    EXPECT_NE(ss.str().find("snapshots/snap_000000.h5"), std::string::npos);
    EXPECT_NE(ss.str().find("snapshots/snap_000002.h5"), std::string::npos);
}

TEST(SphRun, ParticleLeavingClosedDomainIsAFaultNamingStepAndParticle) {
    const fs::path dir = scratch("fault");
    const fs::path model = falling_model(dir);
    KV keys = {{"sph.dimensions", "2"}, {"fluid.max-speed", "5"}, {"time.end", "0.6"},
               {"time.output-every", "0.1"}, {"domain.min", "-1 -1 0.5"}, {"domain.max", "2 1 3"},
               {"time.progress-every", "1e9"}};
    cmd::Report r;
    r.quiet = true;
    try {
        cmd::sph::run_case(sphtest::make_config(keys), {model, dir / "run", ""}, r, {});
        FAIL() << "no fault";
    } catch (const cmd::Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("sph: step "), std::string::npos) << m;
        EXPECT_EQ(m.find("step 0 "), std::string::npos) << m;
        EXPECT_NE(m.find("fluid particle id"), std::string::npos) << m;
        EXPECT_NE(m.find("closed domain through side z-"), std::string::npos) << m;
        EXPECT_NE(m.find("last good snapshot: "), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
    }
}

TEST(SphRun, NonFiniteStateIsAFaultAndLastGoodSnapshotIsKept) {
    const fs::path dir = scratch("nan");
    const fs::path model = dam_model(dir);
    KV keys = dam_keys();
    keys.push_back({"time.end", "1"});
    keys.push_back({"time.output-every", "0.002"});
    // Far too long a step: the scheme blows up within a few steps.
    keys.push_back({"time.dt", "0.02"});
    cmd::Report r;
    r.quiet = true;
    try {
        cmd::sph::run_case(sphtest::make_config(keys), {model, dir / "run", ""}, r, {});
        FAIL() << "no fault";
    } catch (const cmd::Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("particle id"), std::string::npos) << m;
        const auto k = m.find("last good snapshot: ");
        ASSERT_NE(k, std::string::npos) << m;
        const std::string snap = m.substr(k + 20);
        ASSERT_TRUE(fs::exists(snap)) << snap;
        const auto d = cmd::read_particle_file(snap);
        for (std::size_t i = 0; i < d.size(); ++i) ASSERT_TRUE(std::isfinite(d.vx[i]) && std::isfinite(d.density[i]));
    }
}

TEST(SphRun, OpenSideRemovesAndCountsFluid) {
    const fs::path dir = scratch("open");
    falling_model(dir);
    KV keys = {{"sph.dimensions", "2"}, {"fluid.max-speed", "5"}, {"time.end", "0.6"},
               {"domain.min", "-1 -1 0.5"}, {"domain.max", "2 1 3"}, {"domain.open", "z-"},
               {"time.progress-every", "1e9"}};
    cmd::Report r;
    r.quiet = true;
    cmd::sph::run_case(sphtest::make_config(keys), {dir / "model.h5", dir / "run", ""}, r, {});
    // Free fall from z >= 1 to 0.5 takes sqrt(2 0.5 / g) = 0.32 s < 0.6 s.
    EXPECT_EQ(r.json["sph"]["removed_fluid"].get<std::uint64_t>(), 50u);
    EXPECT_EQ(r.json["sph"]["fluid_particles"].get<std::uint64_t>(), 0u);
}

TEST(SphRun, BadCaseValuesNameTheKey) {
    auto expect_msg = [](const KV& kv, const std::string& part) {
        try {
            sphtest::make_config(kv);
            FAIL() << "accepted";
        } catch (const cmd::OptionError& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    expect_msg({{"fluid.max-speed", "1"}, {"sph.cell-factor", "1.5"}}, "sph.cell-factor");
    expect_msg({{"fluid.c0", "0"}}, "fluid.c0");
    expect_msg({{"fluid.max-speed", "1"}, {"domain.periodic", "x w"}}, "domain.periodic");
    expect_msg({{"fluid.max-speed", "1"}, {"boundary.*.velocity", "2:1 0"}}, "boundary.2.velocity");
    expect_msg({{"fluid.max-speed", "1"}, {"boundary.*.velocity", "top:1 0 0"}}, "boundary.*.velocity");
    expect_msg({{"fluid.max-speed", "1"}, {"restart.hazard", "maybe"}}, "restart.hazard: must be 'continue' or 'afresh'");
}

TEST(SphRun, ProbesRecordDepthAndVelocityOfTankAtRest) {
    const fs::path dir = scratch("probes");
    cmd::sph::TankSpec s;
    s.d0 = 0.05;
    s.nx = s.fx = s.fz = 20;  // 1 m of water in a 1 m wide 2D tank
    s.nz_wall = 22;
    s.ny = 0;
    cmd::ParticleAttributes a;
    a.d0 = s.d0;
    cmd::write_particle_file(dir / "model.h5", cmd::sph::tank_model(s), a);
    {
        std::ofstream f(dir / "gauges.csv");
        f << "# x, y\n0.5, 0\n\n5.0, 0  # outside the tank: no water\n";
    }
    KV keys = {{"sph.dimensions", "2"}, {"fluid.max-speed", "4.43"}, {"time.end", "0.2"},
               {"time.output-every", "0.1"}, {"probes.file", (dir / "gauges.csv").string()},
               {"time.progress-every", "1e9"}};
    cmd::Report r;
    r.quiet = true;
    cmd::sph::run_case(sphtest::make_config(keys), {dir / "model.h5", dir / "run", ""}, r, {});
    // The gauges of the older unnamed "x,y" form are named 0, 1, ... (all columns numbers).
    std::ifstream in(dir / "run" / "gauges.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "t,gauge,name,x,y,depth,u,v,w");
    int rows = 0;
    while (std::getline(in, line)) {
        std::vector<double> v = cmd::parse_real_list(line, "gauges.csv");
        ASSERT_EQ(v.size(), 9u) << line;
        ++rows;
        if (v[1] == 0) {
            EXPECT_NEAR(v[5], 1.0, 0.5 * s.d0) << "depth at t = " << v[0];  // analytic: the water is 1 m deep
            EXPECT_LT(std::abs(v[6]) + std::abs(v[8]), 0.01) << "at rest";
        } else {
            EXPECT_EQ(v[5], 0.0) << "no water at x = 5";
        }
    }
    EXPECT_EQ(rows, 6) << "t = 0, 0.1, 0.2 for two probes";
    // A bad probe file names file and line.
    {
        std::ofstream f(dir / "bad.csv");
        f << "0.5, 0\n0.5\n";
    }
    keys.back() = {"probes.file", (dir / "bad.csv").string()};
    keys.push_back({"time.progress-every", "1e9"});
    try {
        cmd::sph::run_case(sphtest::make_config(keys), {dir / "model.h5", dir / "run2", ""}, r, {});
        FAIL() << "accepted";
    } catch (const cmd::Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.csv line 2"), std::string::npos) << e.what();
    }
}

// Hazard outputs over a restart (maps, force maxima, gauge and force series
// and their schedule are kept in the checkpoint): a run to 0.1 s, and a run
// to 0.05 s with checkpoints every 0.025 s continued to 0.1 s, write the same
// hazard.cmd.h5, gauges.csv, building_forces.csv and building_forces_max.csv,
// bit for bit. The same restart with restart.hazard = afresh (what restarts
// did before the state was kept) does not.
TEST(SphRun, RestartContinuesHazardOutputsBitForBit) {
    const fs::path dir = scratch("hazard_restart");
    const fs::path model = dam_model(dir, true);
    const KV keys = hazard_keys(dir);
    run(keys, {{"time.end", "0.1"}}, model, dir / "full");
    run(keys, {{"time.end", "0.05"}, {"time.checkpoint-every", "0.025"}}, model, dir / "part");
    // One checkpoint is left (the one at 0.025 s is removed), its hazard
    // state beside it and named by it.
    nlohmann::json cp;
    std::ifstream(dir / "part" / "checkpoint.json") >> cp;
    const std::string particles = cp.at("particles").get<std::string>();
    EXPECT_EQ(files_like(dir / "part", "hazard_checkpoint_"), std::vector<std::string>{"hazard_" + particles});
    EXPECT_EQ(cp.at("hazard").get<std::string>(), "hazard_" + particles);
    for (const auto& f : files_like(dir / "part", "checkpoint_")) EXPECT_EQ(f.rfind(particles, 0), 0u) << f;
    const std::string from = (dir / "part" / "checkpoint.json").string();
    const cmd::Report r2 = run(keys, {{"time.end", "0.1"}, {"restart.from", from}}, model, dir / "part");
    EXPECT_EQ(r2.json["sph"]["hazard"]["restart"], "continued");
    const cmd::Report r3 =
        run(keys, {{"time.end", "0.1"}, {"restart.from", from}, {"restart.hazard", "afresh"}}, model, dir / "afresh");
    EXPECT_EQ(r3.json["sph"]["hazard"]["restart"], "afresh (restart.hazard = afresh)");

    const auto d = sphtest::compare_hazard_outputs(dir / "full", dir / "part");
    std::printf("restarted at 0.05 s against uninterrupted to 0.1 s: %s, layout '%s', largest differences: maps "
                "%.2e, gauges %.2e, forces %.2e, force maxima %.2e\n",
                d.identical ? "identical" : "NOT identical", d.layout.c_str(), d.maps, d.gauges, d.forces,
                d.forces_max);
    EXPECT_TRUE(d.identical);
    EXPECT_EQ(d.layout, "");
    const auto old = sphtest::compare_hazard_outputs(dir / "full", dir / "afresh");
    std::printf("restart.hazard = afresh against uninterrupted: layout '%s', maps %.2e, force maxima %.2e\n",
                old.layout.c_str(), old.maps, old.forces_max);
    EXPECT_FALSE(old.identical);
    EXPECT_NE(old.layout, "") << "the series of an afresh restart start at the restart";

    // The case does exercise what is kept: wet cells that arrived before the
    // restart and after it, a force on the wall, the gauges' series.
    const cmd::Dataset h = cmd::read_cmd_file(dir / "part" / "hazard.cmd.h5");
    const auto& arr = h.grids.at("arrival_time");
    int before = 0, after = 0;
    for (float v : arr.values)
        if (!arr.is_nodata(v)) (v < 0.05f ? before : after) += 1;
    EXPECT_GT(before, 0);
    EXPECT_GT(after, 0);
    EXPECT_EQ(h.meta.extra.at("hazard.time_first"), "0");
    const auto mf = h.shapes.at("buildings").features.at(0).get_real("max_force");
    ASSERT_TRUE(mf.has_value());
    EXPECT_GT(*mf, 1000.0) << "the column presses on the left wall";
    std::ifstream g(dir / "part" / "gauges.csv");
    std::string line;
    int rows = -1;
    while (std::getline(g, line)) ++rows;
    EXPECT_EQ(rows, 3 * 8) << "t = 0, 0.015, ..., 0.09 and the end, for three gauges";
}

// A restart whose case changed the hazard settings stops with one line
// naming the checkpoint and what changed; restart.hazard = afresh lets it go on.
TEST(SphRun, RestartWithChangedHazardSettingsIsAnErrorNamingCheckpointAndSetting) {
    const fs::path dir = scratch("hazard_mismatch");
    const fs::path model = dam_model(dir, true);
    const KV keys = hazard_keys(dir);
    run(keys, {{"time.end", "0.01"}, {"time.checkpoint-every", "0.01"}}, model, dir / "cp");
    const std::string from = (dir / "cp" / "checkpoint.json").string();
    auto with = [&](KV more) {
        KV k = keys;
        for (auto& [key, value] : more) {
            auto it = std::find_if(k.begin(), k.end(), [&](const auto& e) { return e.first == key; });
            if (value == "<not given>") {
                if (it != k.end()) k.erase(it);
            } else if (it != k.end()) {
                it->second = value;
            } else {
                k.push_back({key, value});
            }
        }
        k.push_back({"time.end", "0.02"});
        k.push_back({"restart.from", from});
        return k;
    };
    auto fails = [&](const KV& changes, const std::string& expect) {
        try {
            run(with(changes), {}, model, dir / "again");
            ADD_FAILURE() << "accepted: " << expect;
        } catch (const cmd::InputError& e) {
            const std::string m = e.what();
            std::printf("%s\n", m.c_str());
            EXPECT_EQ(m.rfind(from + ": the case's hazard settings differ from the checkpoint's: ", 0), 0u) << m;
            EXPECT_NE(m.find(expect), std::string::npos) << m;
            EXPECT_NE(m.find("restart.hazard = afresh"), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
        }
    };
    fails({{"hazard.every", "0.008"}}, "hazard.every is 0.008, was 0.004");
    fails({{"hazard.arrival-depth", "0.1"}}, "hazard.arrival-depth is 0.1, was 0.05");
    fails({{"hazard.forces", "false"}}, "hazard.forces is false, was true");
    fails({{"probes.file", "<not given>"}}, "probes.file is not given, the checkpoint has the gauges of '" +
                                                (dir / "gauges.csv").string() + "'");
    fails({{"hazard.grid", "<not given>"}}, "hazard.grid is not given, the checkpoint has maps of '");
    // Another gauges file: a gauge moved.
    std::ofstream(dir / "moved.csv") << "name,x,y\nreservoir,0.25,0\nfront,0.9,0\nfar,1.6,0\n";
    fails({{"probes.file", (dir / "moved.csv").string()}}, "gauge 1 is 'front' at (0.9, 0), was 'front' at (0.8, 0)");
    // Another grid: other cells; the same cells with one raised.
    const fs::path other = dir / "other";
    fs::create_directories(other);
    const fs::path wide = sphtest::write_tank_grid(other, 0.05, 60, 6676);
    fails({{"hazard.grid", wide.string()}}, "grid 'elevation' is 60 x 1 cells of 0.05 x 0.05 m from (0, -0.025), "
                                            "was 40 x 1 cells of 0.05 x 0.05 m from (0, -0.025)");
    cmd::Dataset raised = cmd::read_cmd_file(dir / "grid.cmd.h5");
    raised.grids.at("elevation").values[30] = 0.2f;
    cmd::write_cmd_file(raised, other / "raised.cmd.h5");
    fails({{"hazard.grid", (other / "raised.cmd.h5").string()}}, "the ground differs from the checkpoint's in 1 of");
    // The same settings from another copy of the files continue (the paths are not compared).
    fs::copy_file(dir / "gauges.csv", other / "gauges.csv");
    const cmd::Report same = run(with({{"probes.file", (other / "gauges.csv").string()}}), {}, model, dir / "again");
    EXPECT_EQ(same.json["sph"]["hazard"]["restart"], "continued");
    // restart.hazard = afresh: changed settings start afresh.
    const cmd::Report r = run(with({{"hazard.every", "0.008"}, {"restart.hazard", "afresh"}}), {}, model, dir / "afresh");
    EXPECT_EQ(r.json["sph"]["hazard"]["restart"], "afresh (restart.hazard = afresh)");
    // A state file with a time out of order, or cut short, is one line naming it.
    nlohmann::json cp;
    std::ifstream(from) >> cp;
    const std::string state = (dir / "cp" / cp.at("hazard").get<std::string>()).string();
    fs::copy_file(state, dir / "state.bak");
    {
        const hid_t f = H5Fopen(state.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t d = H5Dopen2(f, "gauges/times", H5P_DEFAULT);
        std::vector<double> t(static_cast<std::size_t>(H5Sget_simple_extent_npoints(H5Dget_space(d))));
        ASSERT_GE(t.size(), 1u);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
        t[0] = std::nan("");
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
        H5Dclose(d);
        H5Fclose(f);
    }
    auto bad_state = [&](const std::string& expect) {
        try {
            run(with({}), {}, model, dir / "again");
            ADD_FAILURE() << "accepted: " << expect;
        } catch (const cmd::Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(state), std::string::npos) << m;
            EXPECT_NE(m.find(expect), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
        }
    };
    bad_state("/gauges/times sample 0 has time nan");
    fs::copy_file(dir / "state.bak", state, fs::copy_options::overwrite_existing);
    fs::resize_file(state, fs::file_size(state) / 2);
    bad_state("corrupt or truncated");
    // A checkpoint whose hazard state is gone names both.
    fs::remove(state);
    try {
        run(with({}), {}, model, dir / "again");
        ADD_FAILURE() << "accepted without its hazard state";
    } catch (const cmd::InputError& e) {
        EXPECT_EQ(std::string(e.what()), from + ": its hazard state " + state + ": no such file");
    }
}

// A checkpoint written before hazard states were kept (no "hazard" in
// checkpoint.json) still restarts: the hazard outputs start afresh, with a
// one-line warning.
TEST(SphRun, RestartFromCheckpointWithoutHazardStateStartsHazardAfreshWithWarning) {
    const fs::path dir = scratch("hazard_old");
    const fs::path model = dam_model(dir, true);
    const KV keys = hazard_keys(dir);
    run(keys, {{"time.end", "0.01"}, {"time.checkpoint-every", "0.01"}}, model, dir / "cp");
    const fs::path cpj = dir / "cp" / "checkpoint.json";
    nlohmann::json cp;
    std::ifstream(cpj) >> cp;
    fs::remove(dir / "cp" / cp.at("hazard").get<std::string>());
    cp.erase("hazard");
    std::ofstream(cpj) << cp.dump(1) << "\n";
    testing::internal::CaptureStdout();
    const cmd::Report r = run(keys, {{"time.end", "0.02"}, {"restart.from", cpj.string()}}, model, dir / "cp", false);
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_EQ(r.json["sph"]["hazard"]["restart"], "afresh (the checkpoint has no hazard state)");
    const std::string warning = "sph: warning: " + cpj.string() + " has no hazard state (an older checkpoint, or "
                                "one of a run without hazard outputs): the hazard maps, gauges and forces start "
                                "afresh at t = ";
    const auto at = out.find(warning);
    ASSERT_NE(at, std::string::npos) << out;
    EXPECT_NE(out.find(" s and cover the continued run only\n", at), std::string::npos) << out;
    EXPECT_EQ(out.find("sph: warning", at + 1), std::string::npos) << "once";
    // The gauges' series starts at the restart.
    std::ifstream g(dir / "cp" / "gauges.csv");
    std::string line;
    std::getline(g, line);
    std::getline(g, line);
    EXPECT_GT(std::stod(line.substr(0, line.find(','))), 0.009) << line;
}

namespace {

// The snapshot times of a run folder's series (snapshots.xmf's entries, as
// the checkpoint-free report gives them): read from the particle files.
std::vector<double> snapshot_times(const fs::path& run) {
    std::vector<double> t;
    for (const auto& f : cmd::snapshot_files(run)) {
        cmd::ParticleAttributes a;
        cmd::read_particle_file(f, &a);
        t.push_back(a.time);
    }
    return t;
}

std::vector<double> csv_times(const fs::path& file, std::size_t per_sample) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> t;
    std::size_t k = 0;
    while (std::getline(in, line))
        if (k++ % per_sample == 0) t.push_back(std::stod(line.substr(0, line.find(','))));
    return t;
}

}  // namespace

// Issue 20 item 4: a restart with a new output interval schedules snapshots
// (and gauges) by simulated time. A run to 0.05 s with snapshots every
// 0.02 s and gauges every 0.02 s, continued to 0.1 s with both every 0.01 s,
// writes them at 0.06, 0.07, ..., 0.1 s: not one at every step until an
// index counted in the old interval catches up (the checkpoint stored the
// next snapshot as index 3, due at 0.03 s with the new interval).
TEST(SphRun, RestartWithHalvedOutputIntervalSchedulesBySimulatedTime) {
    const fs::path dir = scratch("halved_interval");
    const fs::path model = dam_model(dir);
    std::ofstream(dir / "gauges.csv") << "name,x,y\nreservoir,0.25,0\nfront,0.8,0\n";
    KV keys = dam_keys();
    keys.push_back({"probes.file", (dir / "gauges.csv").string()});
    run(keys, {{"time.end", "0.05"}, {"time.output-every", "0.02"}, {"probes.every", "0.02"},
               {"time.checkpoint-every", "0.05"}},
        model, dir / "run");
    const std::string from = (dir / "run" / "checkpoint.json").string();
    const cmd::Report r = run(keys, {{"time.end", "0.1"}, {"time.output-every", "0.01"}, {"probes.every", "0.01"},
                                     {"restart.from", from}},
                              model, dir / "run");
    EXPECT_EQ(r.json["sph"]["hazard"]["restart"], "continued") << "a new gauge interval continues the series";
    const double dt = r.json["sph"]["dt"].get<double>();
    const auto t = snapshot_times(dir / "run");
    std::string list;
    for (double v : t) list += cmd::to_text(v, 4) + " ";
    std::printf("snapshots at %s(dt = %.3g s)\n", list.c_str(), dt);
    const std::vector<double> want = {0, 0.02, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1};
    ASSERT_EQ(t.size(), want.size()) << list;
    for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], want[k], 0.51 * dt) << k;
    // Gauges: t = 0, 0.02, 0.04, the end of the first part (0.05), then every 0.01 s from 0.06.
    const auto g = csv_times(dir / "run" / "gauges.csv", 2);
    std::string glist;
    for (double v : g) glist += cmd::to_text(v, 4) + " ";
    ASSERT_EQ(g.size(), want.size()) << glist;
    for (std::size_t k = 0; k < g.size(); ++k) EXPECT_NEAR(g[k], want[k], 0.51 * dt) << k;
}

// Issue 20 item 3: the time series are written as they are sampled. During a
// run (seen from the step observer) gauges.csv and building_forces.csv hold a
// line for every sample so far; at the end they equal what the recorder
// kept, and a restart continues them (RestartContinuesHazardOutputsBitForBit).
TEST(SphRun, TimeSeriesAreWrittenAsSampled) {
    const fs::path dir = scratch("series_as_sampled");
    const fs::path model = dam_model(dir, true);
    KV keys = hazard_keys(dir);
    keys.push_back({"time.end", "0.065"});
    const fs::path out = dir / "run";
    std::size_t checks = 0;
    auto lines = [](const fs::path& f) {
        std::ifstream in(f);
        std::string l;
        std::size_t n = 0;
        while (std::getline(in, l)) ++n;
        return n;
    };
    cmd::Report r;
    r.quiet = true;
    cmd::sph::run_case(sphtest::make_config(keys), {model, out, ""}, r, {}, [&](const cmd::sph::Simulation& sim) {
        if (sim.step_count() % 25 != 0) return;
        // Gauges every 0.015 s from 0, three a sample; forces every 0.004 s, one building.
        // (The observer runs before this step's samples.)
        const auto gauges = static_cast<std::size_t>(std::floor((sim.time() - 0.5 * sim.dt()) / 0.015 + 1e-9)) + 1;
        EXPECT_EQ(lines(out / "gauges.csv"), 1 + 3 * gauges) << "t = " << sim.time();
        const double f = (sim.time() - 0.5 * sim.dt()) / 0.004;
        const auto forces = static_cast<std::size_t>(std::floor(f + 1e-9)) + 1;
        EXPECT_NEAR(static_cast<double>(lines(out / "building_forces.csv")), 1.0 + static_cast<double>(forces), 1.0)
            << "t = " << sim.time();
        ++checks;
    });
    EXPECT_GT(checks, 2u);
    EXPECT_EQ(lines(out / "gauges.csv"), 1 + 3 * (5 + 1)) << "t = 0, 0.015, 0.03, 0.045, 0.06 and the end (0.065)";
}

// Schema 2 (the particles writer's): snapshots and checkpoints keep the
// model's schema_version and the boundary particles' normals, and a restart
// keeps them; the series says normals = true. A version-1 model (no normals)
// stays version 1, and its hazard ground is the grid's z + d0/2.
TEST(SphRun, SnapshotsAndCheckpointsKeepSchemaVersionAndNormals) {
    const fs::path dir = scratch("schema");
    const fs::path model = dam_model(dir);
    const cmd::ParticleData m = cmd::read_particle_file(model);
    ASSERT_TRUE(m.has_normals());
    KV keys = dam_keys();
    run(keys, {{"time.end", "0.02"}, {"time.checkpoint-every", "0.02"}}, model, dir / "v2");
    const cmd::Report r = run(keys, {{"time.end", "0.04"}, {"restart.from", (dir / "v2" / "checkpoint.json").string()}},
                              model, dir / "v2");
    for (const auto& f : cmd::snapshot_files(dir / "v2")) {
        cmd::ParticleAttributes a;
        const cmd::ParticleData s = cmd::read_particle_file(f, &a);
        EXPECT_EQ(a.schema_version, 2) << f;
        ASSERT_TRUE(s.has_normals()) << f;
        std::map<std::uint64_t, std::size_t> at;
        for (std::size_t i = 0; i < m.size(); ++i) at[m.id[i]] = i;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const std::size_t j = at.at(s.id[i]);
            if (s.kind[i] != cmd::kBoundary) {
                EXPECT_EQ(s.normal_x[i], 0.0);
                continue;
            }
            EXPECT_EQ(s.normal_x[i], static_cast<double>(static_cast<float>(m.normal_x[j]))) << s.id[i];
            EXPECT_EQ(s.normal_z[i], static_cast<double>(static_cast<float>(m.normal_z[j]))) << s.id[i];
        }
    }
    std::ifstream xs(dir / "v2" / "snapshots.xmf");
    std::stringstream ss;
    ss << xs.rdbuf();
    EXPECT_NE(ss.str().find("normal"), std::string::npos) << "the series shows the normals";

    // A version-1 model: no normals, and it stays version 1.
    cmd::ParticleData v1 = m;
    v1.normal_x.clear(), v1.normal_y.clear(), v1.normal_z.clear();
    cmd::ParticleAttributes a1;
    a1.d0 = 0.05;
    a1.schema_version = 1;
    cmd::write_particle_file(dir / "v1.h5", v1, a1);
    const cmd::ShapeLayer b = sphtest::left_wall_footprint(7);
    const fs::path grid = sphtest::write_tank_grid(dir, 0.05, 40, 6676, &b);
    const cmd::Report r1 = run(keys, {{"time.end", "0.02"}, {"time.checkpoint-every", "0.02"}, {"hazard.grid", grid.string()}},
                               dir / "v1.h5", dir / "v1");
    EXPECT_EQ(r1.json["sph"]["hazard"]["maps"]["ground_offset"].get<double>(), 0.025) << "d0/2 for schema 1";
    run(keys, {{"time.end", "0.04"}, {"hazard.grid", grid.string()}, {"restart.from", (dir / "v1" / "checkpoint.json").string()}},
        dir / "v1.h5", dir / "v1");
    for (const auto& f : cmd::snapshot_files(dir / "v1")) {
        cmd::ParticleAttributes a;
        const cmd::ParticleData s = cmd::read_particle_file(f, &a);
        EXPECT_EQ(a.schema_version, 1) << f;
        EXPECT_FALSE(s.has_normals()) << f;
    }
    const cmd::Report r2 = run(keys, {{"time.end", "0.02"}, {"hazard.grid", grid.string()}}, model, dir / "v2maps");
    EXPECT_EQ(r2.json["sph"]["hazard"]["maps"]["ground_offset"].get<double>(), 0.0) << "schema 2: the surface";
}
