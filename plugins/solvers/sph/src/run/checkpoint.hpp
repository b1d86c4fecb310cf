#pragma once
// Where a run starts (the model, or a checkpoint) and the checkpoint files:
// RUN/checkpoint.json (read once, here) naming checkpoint_<step>.h5 (the
// particles with their solver fields, every rank writing its slice), the
// hazard recorder's state file, the decomposition, the output schedule and
// the snapshot series so far.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cmdhub/particle_file.hpp"

#include "parallel/communicator.hpp"
#include "run/case_config.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

// What checkpoint.json says beyond the particles (StartState has those).
struct CheckpointMeta {
    std::filesystem::path file;              // the checkpoint.json read
    // The output schedule: the next snapshot (checkpoint) index and the
    // interval it counts in (not given: the run had none).
    std::int64_t next_snapshot = 0, next_checkpoint = 1;
    std::optional<double> output_every, checkpoint_every;
    bool intervals_known = false;            // older checkpoints do not say
    std::vector<SnapshotEntry> snapshots;    // the series so far, names relative to its folder
    std::string hazard;                      // hazard state file name, relative; empty: none
};

struct RunStart {
    StartState state;
    // The model's particle-file convention (ParticleAttributes::schema_version),
    // kept by snapshots and checkpoints: the hazard ground depends on it.
    int schema_version = kParticleSchemaVersion;
    std::optional<CheckpointMeta> checkpoint;  // set when restarting
};

// Reads the start: the model, or the checkpoint named by restart.from; on
// several ranks this rank's share of the particles (a checkpoint's own rows
// per rank when the rank count is the same). Throws InputError naming the
// file.
RunStart load_start(const CaseConfig& cfg, const std::filesystem::path& model, const Communicator& comm = {});

// The checkpoint.json of `sim`'s state now (the particle file and the hazard
// state file are written by the caller under these names).
struct CheckpointRecord {
    std::string particles;  // checkpoint_<step>.h5
    std::string hazard;     // empty: none
    std::int64_t next_snapshot = 0, next_checkpoint = 1;
    std::optional<double> output_every, checkpoint_every;
    int schema_version = kParticleSchemaVersion;
    const std::vector<SnapshotEntry>* snapshots = nullptr;
};
std::string checkpoint_json(const Simulation& sim, const CheckpointRecord& r, const std::vector<std::uint64_t>& counts);

}  // namespace cmd::sph
