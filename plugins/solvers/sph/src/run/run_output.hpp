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
#include <string>
#include <vector>

#include "cmdhub/particle_file.hpp"

#include "hazard/hazard_recorder.hpp"
#include "parallel/communicator.hpp"
#include "run/checkpoint.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

class RunOutput {
public:
    // Makes the folder (collective). A restart in the same folder lists the
    // checkpoint's earlier snapshots again.
    RunOutput(const std::filesystem::path& folder, const Communicator& comm, const CheckpointMeta* restart);

    // Collective.
    void snapshot(const Simulation& sim);
    // Collective. `next_snapshot`, `next_checkpoint`: the schedule to resume.
    void checkpoint(const Simulation& sim, HazardRecorder& hazard, std::int64_t next_snapshot,
                    std::int64_t next_checkpoint);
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
    std::vector<SnapshotEntry> series_;
    std::int64_t snap_index_ = 0;
    std::string last_snapshot_, last_checkpoint_, last_hazard_checkpoint_;
};

}  // namespace cmd::sph
