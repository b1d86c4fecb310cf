#include "hazard/hazard_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"

namespace fs = std::filesystem;

namespace cmd::sph {

namespace {

std::string list_names(const std::map<std::string, GridLayer>& m) {
    std::string s;
    for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "none" : s;
}

void write_text(AtomicOutput& ao, const fs::path& path, const std::string& text) {
    std::ofstream f(ao.add(path));
    f << text;
    f.close();
    if (!f) throw Error(path.string() + ": cannot write");
}

}  // namespace

HazardRecorder::HazardRecorder(const CaseConfig& cfg, const Communicator& comm) : cfg_(cfg), comm_(comm) {
    if (!cfg_.hazard_grid.empty()) {
        const fs::path file = cfg_.hazard_grid;
        if (!fs::is_regular_file(file))
            throw InputError(file.string() + ": cannot open the hazard grid file (hazard.grid: a CMD file, .cmd.h5)");
        Dataset d = read_cmd_file(file);
        auto it = d.grids.find(cfg_.hazard_grid_layer);
        if (it == d.grids.end())
            throw InputError(file.string() + ": no grid layer '" + cfg_.hazard_grid_layer +
                             "' (hazard.grid-layer); its grid layers: " + list_names(d.grids));
        elevation_ = std::move(it->second);
        if (elevation_.spec.size() == 0) throw InputError(file.string() + ": grid '" + elevation_.name + "' is empty");
        auto b = d.grids.find("building_height");
        if (b != d.grids.end() && b->second.spec == elevation_.spec && cfg_.hazard_grid_layer != "building_height")
            building_height_ = std::move(b->second);
        auto s = d.shapes.find("buildings");
        if (s != d.shapes.end()) buildings_ = std::move(s->second);
        grid_meta_ = d.meta;
        want_maps_ = true;
    }
    if (!cfg_.probes_file.empty()) gauges_ = read_probes(cfg_.probes_file);
}

void HazardRecorder::start(Simulation& sim) {
    started_ = true;
    d0_ = sim.d0();
    t_first_ = sim.time();
    if (want_maps_) {
        HazardGround g = hazard_ground(elevation_, building_height_ ? &*building_height_ : nullptr, d0_, sim.state(),
                                       comm_, cfg_.hazard_grid + " (hazard.grid)");
        maps_.emplace(std::move(g), d0_, cfg_.hazard_arrival_depth);
    }
    if (cfg_.hazard_forces) forces_.emplace(building_ids(sim.state(), comm_));
}

void HazardRecorder::sample(Simulation& sim, bool now) {
    if (!active()) return;
    const bool first = !started_;
    if (first) start(sim);
    const double t = sim.time(), dt = sim.dt();
    auto due = [&](double every, std::int64_t next, double last) {
        if (!first && t == last) return false;
        if (first || now) return true;
        if (every <= 0) return false;
        return t >= static_cast<double>(next) * every - 0.5 * dt;
    };
    auto next_after = [&](double every) {
        return every > 0 ? static_cast<std::int64_t>(std::floor(t / every + 0.5)) + 1 : 0;
    };
    t_last_ = t;

    // Maps and forces: every hazard.every, or every step when 0.
    const bool hz = (maps_ || forces_) &&
                    (cfg_.hazard_every > 0 ? due(cfg_.hazard_every, hazard_next_, hazard_last_)
                                           : (first || t != hazard_last_));
    if (hz) {
        if (maps_) maps_->sample(sim.state(), t, comm_);
        if (forces_) {
            sim.refresh_neighbours();
            forces_->add(t, local_building_forces(sim.state(), sim.cells(), sim.hydro().kernel, sim.support(),
                                                  forces_->ids()),
                         comm_);
        }
        hazard_last_ = t;
        hazard_next_ = next_after(cfg_.hazard_every);
    }

    // Gauges: every probes.every, else at every snapshot (time.output-every),
    // else at the start and the end only.
    const double ge = gauge_every();
    if (!gauges_.empty() && due(ge, gauge_next_, gauge_last_)) {
        const double radius = cfg_.probes_radius > 0 ? cfg_.probes_radius : d0_;
        gauge_s_.push_back(sample_probes(sim.state(), gauges_, radius, d0_, comm_));
        gauge_t_.push_back(t);
        gauge_last_ = t;
        gauge_next_ = next_after(ge);
    }
}

std::vector<std::string> HazardRecorder::files() const {
    std::vector<std::string> f;
    if (maps_ || (forces_ && buildings_)) f.push_back("hazard.cmd.h5");
    if (!gauges_.empty()) f.push_back("gauges.csv");
    if (forces_) {
        f.push_back("building_forces.csv");
        f.push_back("building_forces_max.csv");
    }
    return f;
}

void HazardRecorder::finish(const fs::path& dir) const {
    if (comm_.rank() != 0 || !started_) return;
    AtomicOutput ao;
    char b[512];

    if (maps_ || (forces_ && buildings_)) {
        Dataset d;
        d.meta.crs_epsg = grid_meta_.crs_epsg;
        d.meta.units = grid_meta_.units;
        d.meta.provenance = grid_meta_.provenance;
        d.meta.provenance.push_back({cfg_.hazard_grid, "sph hazard maps",
                                     "hazard.grid-layer=" + cfg_.hazard_grid_layer +
                                         "; hazard.every=" + std::to_string(cfg_.hazard_every) +
                                         "; hazard.arrival-depth=" + std::to_string(cfg_.hazard_arrival_depth)});
        auto& x = d.meta.extra;
        x["hazard.d0"] = std::to_string(d0_);
        x["hazard.time_first"] = std::to_string(t_first_);
        x["hazard.time_last"] = std::to_string(t_last_);
        x["hazard.ground"] = std::string(cfg_.hazard_grid_layer) + (building_height_ ? " + building_height" : "") +
                             " + d0/2 (the solid surface of the particle model)";
        if (maps_) {
            x["hazard.samples"] = std::to_string(maps_->samples());
            for (GridLayer g : {maps_->max_depth(), maps_->max_speed(), maps_->arrival_time()})
                d.grids[g.name] = std::move(g);
        }
        if (buildings_) {
            ShapeLayer L = *buildings_;
            std::map<std::int64_t, std::size_t> at;
            if (forces_)
                for (std::size_t k = 0; k < forces_->ids().size(); ++k) at[forces_->ids()[k]] = k;
            for (auto& f : L.features) {
                const auto id = f.get_int("building_id");
                auto it = id ? at.find(*id) : at.end();
                const bool have = forces_ && it != at.end();
                const auto& p = have ? forces_->peaks()[it->second] : BuildingForces::Peak{};
                auto put = [&](const char* key, double v) {
                    f.attributes[key] = have ? AttributeValue(v) : AttributeValue(std::monostate{});
                };
                put("max_force", p.force);
                put("max_force_time", p.time);
                put("max_force_x", p.fx);
                put("max_force_y", p.fy);
                put("max_uplift", p.max_up);
            }
            d.shapes[L.name.empty() ? "buildings" : L.name] = std::move(L);
        }
        write_cmd_file(d, ao.add(dir / "hazard.cmd.h5"));
    }

    if (!gauges_.empty()) {
        std::string s = "t,gauge,name,x,y,depth,u,v,w\n";
        for (std::size_t k = 0; k < gauge_t_.size(); ++k)
            for (std::size_t g = 0; g < gauges_.size(); ++g) {
                const auto& v = gauge_s_[k][g];
                std::snprintf(b, sizeof b, "%.10g,%zu,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", gauge_t_[k], g,
                              gauges_[g].name.c_str(), gauges_[g].x, gauges_[g].y, v.depth, v.vx, v.vy, v.vz);
                s += b;
            }
        write_text(ao, dir / "gauges.csv", s);
    }

    if (forces_) {
        const auto& ids = forces_->ids();
        std::string s = "t,building_id,fx,fy,fz,f_horizontal\n";
        for (std::size_t k = 0; k < forces_->times().size(); ++k) {
            const auto& f = forces_->series()[k];
            for (std::size_t i = 0; i < ids.size(); ++i) {
                std::snprintf(b, sizeof b, "%.10g,%d,%.10g,%.10g,%.10g,%.10g\n", forces_->times()[k], ids[i],
                              f[3 * i], f[3 * i + 1], f[3 * i + 2], std::hypot(f[3 * i], f[3 * i + 1]));
                s += b;
            }
        }
        write_text(ao, dir / "building_forces.csv", s);
        std::vector<std::size_t> order(ids.size());
        std::iota(order.begin(), order.end(), 0);
        const auto& pk = forces_->peaks();
        std::stable_sort(order.begin(), order.end(), [&](auto a, auto c) { return pk[a].force > pk[c].force; });
        std::string m = "building_id,max_force,time,fx,fy,fz,max_uplift\n";
        for (auto i : order) {
            std::snprintf(b, sizeof b, "%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", ids[i], pk[i].force, pk[i].time,
                          pk[i].fx, pk[i].fy, pk[i].fz, pk[i].max_up);
            m += b;
        }
        write_text(ao, dir / "building_forces_max.csv", m);
    }
    ao.commit();
}

nlohmann::json HazardRecorder::summary() const {
    nlohmann::json j = nlohmann::json::object();
    if (maps_) {
        j["maps"] = {{"grid", cfg_.hazard_grid},
                     {"layer", cfg_.hazard_grid_layer},
                     {"samples", maps_->samples()},
                     {"nx", maps_->spec().nx},
                     {"ny", maps_->spec().ny},
                     {"x0", maps_->spec().x0},
                     {"y0", maps_->spec().y0},
                     {"cell", maps_->spec().dx},
                     {"model_cells", maps_->model_cells()},
                     {"wet_cells", maps_->wet_cells()},
                     {"peak_depth", maps_->peak_depth()},
                     {"peak_speed", maps_->peak_speed()},
                     {"crs_epsg", grid_meta_.crs_epsg}};
    }
    if (!gauges_.empty()) j["gauges"] = {{"count", gauges_.size()}, {"samples", gauge_t_.size()}};
    if (forces_) {
        nlohmann::json f = {{"buildings", forces_->ids().size()}, {"samples", forces_->times().size()}};
        const auto& pk = forces_->peaks();
        if (!pk.empty()) {
            const auto m = std::max_element(pk.begin(), pk.end(), [](auto& a, auto& c) { return a.force < c.force; });
            f["most_loaded_building"] = forces_->ids()[static_cast<std::size_t>(m - pk.begin())];
            f["max_force"] = m->force;
            f["max_force_time"] = m->time;
        }
        j["forces"] = f;
    }
    j["files"] = files();
    return j;
}

}  // namespace cmd::sph
