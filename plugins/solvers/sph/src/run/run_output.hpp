#pragma once
// A run's files in its folder: snapshots (RUN/snapshots/snap_NNNNNN.h5, each
// written by every rank's slice, with RUN/snapshots.xmf for ParaView's time
// slider) and checkpoints (checkpoint_<step>.h5 + checkpoint.json + the
// hazard recorder's state; the previous ones removed once the new ones are
// complete). Rank 0 writes the small files alone; every rank learns whether
// it could (on_root), so that an error stops all ranks alike.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cmdhub/particle_file.hpp"

#include "hazard/hazard_recorder.hpp"
#include "parallel/communicator.hpp"
#include "run/checkpoint.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

// Outputs due every `every` s of simulated time, the k-th at t = k every
// (time.output-every, time.checkpoint-every). The index resumes from a
// checkpoint that counted in the same interval (so a continued run writes
// the uninterrupted run's files); with another interval the next output is
// the first of the new interval after the restart's time, so that a restart
// that halves the interval does not write one at every step until its
// counter catches up (issue 20 item 4).
struct OutputSchedule {
    std::optional<double> every;  // not given: never
    std::int64_t next = 0;

    bool due(double t, double dt) const { return every && t >= static_cast<double>(next) * *every - 0.5 * dt; }
    // After an output at t: the first index due later than this step.
    void done(double t, double dt);
    // At a restart at t: `was_every`, `was_next` from the checkpoint.
    void resume(const std::optional<double>& was_every, std::int64_t was_next, bool known, double t, double dt);
};

class RunOutput {
public:
    // Makes the folder (collective). A restart in the same folder lists the
    // checkpoint's earlier snapshots again. `schema_version`: the model's
    // particle-file convention, which snapshots and checkpoints keep;
    // `normals`: whether the model's boundary particles carry normals (every
    // rank alike), which they keep too.
    RunOutput(const std::filesystem::path& folder, const Communicator& comm, const CheckpointMeta* restart,
              int schema_version = kParticleSchemaVersion, bool normals = false);

    // Collective.
    void snapshot(const Simulation& sim);
    // Collective. `snapshots`, `checkpoints`: the schedule to resume.
    void checkpoint(const Simulation& sim, HazardRecorder& hazard, const OutputSchedule& snapshots,
                    const OutputSchedule& checkpoints);
    // Runs f on rank 0; its error, if any, is thrown on every rank.
    void on_root(const std::function<void()>& f) const;

    const std::filesystem::path& folder() const { return out_; }
    std::filesystem::path series_file() const { return out_ / "snapshots.xmf"; }
    const std::vector<SnapshotEntry>& series() const { return series_; }
    const std::string& last_snapshot() const { return last_snapshot_; }  // full path; empty: none
    bool has_checkpoint() const { return !last_checkpoint_.empty(); }

private:
    std::size_t write_particles(const Simulation& sim, const std::filesystem::path& file) const;

    std::filesystem::path out_;
    Communicator comm_;
    int schema_version_;
    bool normals_;
    std::vector<SnapshotEntry> series_;
    std::int64_t snap_index_ = 0;
    std::string last_snapshot_, last_checkpoint_, last_hazard_checkpoint_;
};

}  // namespace cmd::sph
