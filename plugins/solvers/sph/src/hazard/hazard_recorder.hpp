#pragma once
// What tsunami engineers take from a run (issue 10), recorded while it goes:
// hazard maps on the elevation grid's cells ([hazard] grid), gauge time
// series ([probes] file) and building forces ([hazard] forces). run.cpp owns
// one recorder:
//
//   HazardRecorder rec(cfg, comm);                  // reads hazard.grid and probes.file (InputError)
//   rec.sample(sim);                                // at the start, and after every step (collective)
//   ...
//   rec.sample(sim, true);                          // at the end (collective)
//   rec.finish(run_dir);                            // rank 0 writes; others return
//
// Checkpoints: rec.save(file) (rank 0) keeps everything accumulated so far
// and the schedule of the next samples; a run continued from the checkpoint
// calls rec.restore(file, checkpoint) (every rank, before the first sample)
// and then writes the outputs the uninterrupted run would have written.
//
// sample() decides itself whether a sample is due (hazard.every,
// probes.every), so it is called after every step on every rank. It may call
// Simulation::refresh_neighbours() (building forces need the ghosts).
//
// Files of finish(run_dir), each written atomically (temporary, then rename):
//   hazard.cmd.h5          CMD file: grids max_depth (m), max_speed (m/s),
//                          arrival_time (s), and the `buildings` footprints of
//                          hazard.grid with max_force (N) and friends, in its CRS;
//   gauges.csv             t,gauge,name,x,y,depth,u,v,w
//   building_forces.csv    t,building_id,fx,fy,fz,f_horizontal
//   building_forces_max.csv  building_id,max_force,time,fx,fy,fz,max_uplift (most loaded first)
// docs/hazard.md describes them.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"

#include "hazard/building_forces.hpp"
#include "run/case_config.hpp"
#include "hazard/hazard_maps.hpp"
#include "parallel/communicator.hpp"
#include "hazard/probes.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

class HazardRecorder {
public:
    HazardRecorder(const CaseConfig& cfg, const Communicator& comm);

    // Anything to record (maps, gauges or forces)?
    bool active() const { return want_maps_ || !gauges_.empty() || cfg_.hazard_forces; }

    // Samples what is due at sim.time() (the first call samples everything);
    // `now`: sample everything not yet sampled at this time (the run's end).
    // Collective: every rank calls it at the same step.
    void sample(Simulation& sim, bool now = false);

    // Writes the files listed above into `run_dir` (rank 0 only; no
    // communication, so other ranks may skip it). May be called more than
    // once (e.g. at every checkpoint): each call rewrites complete files.
    void finish(const std::filesystem::path& run_dir) const;

    // Writes the recorder's whole state (maps, force and gauge series, peaks,
    // the next sample times) and the settings it was recorded with to the
    // HDF5 file `file`, atomically (rank 0 only; every rank holds the same
    // state, so the file does not depend on the number of ranks).
    void save(const std::filesystem::path& file) const;
    // Continues from a state save() wrote (every rank reads it), in place of
    // the first sample. Throws InputError, one line naming `checkpoint`, when
    // the case's hazard settings differ from those of the state (grid window
    // or ground, grid layer, arrival depth, hazard.every, forces on or off,
    // gauges and their interval and radius), or when the file is not such a state.
    void restore(const std::filesystem::path& file, const std::string& checkpoint);

    // Figures for the report (rank 0's copy is complete on every rank).
    nlohmann::json summary() const;
    // File names finish() writes (relative to the run folder).
    std::vector<std::string> files() const;

    // For tests and the report.
    const HazardMaps* maps() const { return maps_ ? &*maps_ : nullptr; }
    const BuildingForces* forces() const { return forces_ ? &*forces_ : nullptr; }
    const std::vector<Probe>& gauges() const { return gauges_; }
    const std::vector<double>& gauge_times() const { return gauge_t_; }
    // gauge_samples()[s][k]: gauge k at gauge_times()[s].
    const std::vector<std::vector<ProbeSample>>& gauge_samples() const { return gauge_s_; }

private:
    void start(Simulation& sim);
    // The gauge interval: probes.every, else time.output-every.
    double gauge_every() const { return cfg_.probes_every > 0 ? cfg_.probes_every : cfg_.output_every; }

    CaseConfig cfg_;
    Communicator comm_;
    bool want_maps_ = false;
    // From hazard.grid:
    Metadata grid_meta_;
    GridLayer elevation_;
    std::optional<GridLayer> building_height_;
    std::optional<ShapeLayer> buildings_;

    bool started_ = false;
    double d0_ = 0;
    std::optional<HazardMaps> maps_;
    std::optional<BuildingForces> forces_;
    std::vector<Probe> gauges_;
    std::vector<double> gauge_t_;
    std::vector<std::vector<ProbeSample>> gauge_s_;
    double hazard_last_ = -1, gauge_last_ = -1;
    std::int64_t hazard_next_ = 0, gauge_next_ = 0;
    double t_first_ = 0, t_last_ = 0;
};

}  // namespace cmd::sph
