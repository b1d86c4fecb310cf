#pragma once
// What tsunami engineers take from a run (issue 10), recorded while it goes:
// hazard maps on the elevation grid's cells ([hazard] grid), gauge time
// series ([probes] file), building forces ([hazard] forces) and pressure
// sensors ([sensors] file). run.cpp owns one recorder:
//
//   HazardRecorder rec(cfg, comm, schema_version);  // reads the files (InputError)
//   rec.sample(sim);                                // at the start (collective)
//   rec.open_series(run_dir);                       // rank 0: the CSVs, continued after a restart
//   rec.sample(sim);                                // after every step (collective)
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
// probes.every, sensors.every: 0 every step), so it is called after every
// step on every rank. It may call Simulation::refresh_neighbours() (building
// forces need the ghosts).
//
// Files, each in the run folder:
//   gauges.csv             t,gauge,name,x,y,depth,u,v,w
//   building_forces.csv    t,building_id,fx,fy,fz,f_horizontal
//   pressure_sensors.csv   t,sensor,name,x,y,z,p_fluid,p_wall,wet
//     time series: after open_series() a line for each sample as it is taken,
//     appended and flushed (issue 20 item 3), so a user can watch a run;
//     a continued run first writes the checkpoint's lines again (atomically)
//     and continues them;
//   hazard.cmd.h5          CMD file: grids max_depth (m), max_speed (m/s),
//                          arrival_time (s), the `buildings` footprints of
//                          hazard.grid with max_force (N) and friends, the
//                          `inundation_limit` lines and the `max_runup`
//                          point, in its CRS;
//   inundation_limit.geojson  the inundation limit and the maximum run-up as GeoJSON;
//   building_forces_max.csv  building_id,max_force,time,fx,fy,fz,max_uplift (most loaded first)
//     written whole (temporary, then rename) by finish(), at every checkpoint
//     and at the end (and the time series too when open_series() was not called).
// docs/hazard.md describes them.
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/dataset.hpp"
#include "cmdhub/particle_file.hpp"

#include "hazard/building_forces.hpp"
#include "run/case_config.hpp"
#include "hazard/hazard_maps.hpp"
#include "parallel/communicator.hpp"
#include "hazard/pressure_sensor.hpp"
#include "hazard/probes.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

class HazardRecorder {
public:
    // `schema_version`: the model's particle-file convention, which places the
    // ground (hazard_maps.hpp).
    HazardRecorder(const CaseConfig& cfg, const Communicator& comm, int schema_version = kParticleSchemaVersion);

    // Anything to record (maps, gauges, forces or sensors)?
    bool active() const { return want_maps_ || !gauges_.empty() || cfg_.hazard_forces || !sensors_.empty(); }

    // Samples what is due at sim.time() (the first call samples everything);
    // `now`: sample everything not yet sampled at this time (the run's end).
    // Collective: every rank calls it at the same step.
    void sample(Simulation& sim, bool now = false);

    // Rank 0 (others return): writes the time series files with what has
    // been recorded so far (a continued run's lines before the restart), each
    // atomically, and from now on appends a line for each sample and flushes.
    void open_series(const std::filesystem::path& run_dir);

    // Writes the files listed above into `run_dir` (rank 0 only; no
    // communication, so other ranks may skip it). May be called more than
    // once (e.g. at every checkpoint): each call rewrites complete files.
    void finish(const std::filesystem::path& run_dir);

    // Writes the recorder's whole state (maps, force, gauge and sensor
    // series, peaks, the next sample times) and the settings it was recorded
    // with to the HDF5 file `file`, atomically (rank 0 only; every rank holds
    // the same state, so the file does not depend on the number of ranks).
    void save(const std::filesystem::path& file) const;
    // Continues from a state save() wrote (every rank reads it), in place of
    // the first sample. Throws InputError, one line naming `checkpoint`, when
    // the case's hazard settings differ from those of the state (grid window
    // or ground, grid layer, arrival and wet depth, hazard.every, forces on or
    // off, gauges and their radius, sensors), or when the file is not such a
    // state. The gauges' and sensors' intervals may change: their series
    // continue on the new interval, by simulated time.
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
    const std::vector<SensorPoint>& sensors() const { return sensors_; }
    const std::vector<double>& sensor_times() const { return sensor_t_; }
    const std::vector<std::vector<SensorSample>>& sensor_samples() const { return sensor_s_; }

private:
    // A sampling schedule by simulated time: every > 0 the k-th sample at k
    // every; 0 every step; < 0 only at the start and the end.
    struct Clock {
        double every = 0;
        std::int64_t next = 0;  // -1: to be set from the time at the next sample (a restart with another interval)
        double last = -1;
    };
    bool due(Clock& c, double t, double dt, bool first, bool now) const;
    void start(Simulation& sim);
    // The lines of sample k of each series (CSV text).
    std::string gauge_lines(std::size_t k) const;
    std::string force_lines(std::size_t k) const;
    std::string sensor_lines(std::size_t k) const;
    void append(std::unique_ptr<std::ofstream>& f, const std::filesystem::path& path, const std::string& text);

    CaseConfig cfg_;
    Communicator comm_;
    int schema_version_;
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
    std::vector<SensorPoint> sensors_;
    std::vector<double> sensor_t_;
    std::vector<std::vector<SensorSample>> sensor_s_;
    Clock hazard_clock_, gauge_clock_, sensor_clock_;
    double t_first_ = 0, t_last_ = 0;

    // The open time series (rank 0, after open_series()).
    std::filesystem::path run_dir_;
    std::unique_ptr<std::ofstream> gauge_csv_, force_csv_, sensor_csv_;
};

}  // namespace cmd::sph
