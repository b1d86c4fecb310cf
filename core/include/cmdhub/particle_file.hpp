#pragma once
// The particle file (SPEC 9): the particle city model that a writer makes and
// a particle solver reads, and the solver's snapshots. Layout in
// cmd_schema/particle-file.md. Every file gets an XDMF sidecar (<file>.xmf)
// so that ParaView opens it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cmd {

constexpr int kParticleSchemaVersion = 1;

enum ParticleKind : std::uint8_t { kFluid = 0, kBoundary = 1 };

// Group numbers: boundary particles of the ground are group 0, those of a
// building carry the building's id (> 0); fluid particles carry the number of
// the fluid region they were made in (1, 2, ...).
constexpr std::int32_t kGroundGroup = 0;

// Structure of arrays. The solver fields (velocity, density, pressure) are
// empty in a particle city model and filled in snapshots.
struct ParticleData {
    std::vector<double> x, y, z;
    std::vector<std::uint8_t> kind;
    std::vector<std::uint64_t> id;
    std::vector<std::int32_t> group;
    std::vector<double> vx, vy, vz;
    std::vector<double> density, pressure;

    std::size_t size() const { return x.size(); }
    bool has_solver_fields() const { return !density.empty(); }
    void reserve(std::size_t n);
    void push(double px, double py, double pz, std::uint8_t k, std::uint64_t pid, std::int32_t g);
};

struct ParticleAttributes {
    double d0 = 0;                 // particle spacing, m
    int n0 = 0;                    // boundary thickness in layers
    double smoothing_length = 0;   // h, m
    int crs_epsg = 0;              // 0 when unknown
    double time = 0;               // s (snapshots)
    std::int64_t step = 0;         // (snapshots)
};

// Writes `path` and `path.xmf` atomically. Throws Error on failure.
void write_particle_file(const std::filesystem::path& path, const ParticleData& p,
                         const ParticleAttributes& a);
// Reads every field present. Throws InputError naming the file and problem.
ParticleData read_particle_file(const std::filesystem::path& path, ParticleAttributes* a = nullptr);
// Rows [begin, begin + count) only (one rank's share); the file's particle
// count in *total when given.
ParticleData read_particle_file_rows(const std::filesystem::path& path, ParticleAttributes* a, std::size_t begin,
                                     std::size_t count, std::size_t* total = nullptr);

// The collective writer is in cmdhub/parallel_io.hpp, library
// cmdhub::parallel_io (which a caller must link). Declared here as well only
// until the callers that still find it here include that header (issue 15).
std::size_t write_particle_file_collective(const std::filesystem::path& path, const ParticleData& local,
                                           const ParticleAttributes& a, int mpi_comm_f);

// XDMF for one particle file (`h5_name` relative to the .xmf), as text.
std::string particle_xdmf(const std::string& h5_name, std::size_t n, bool solver_fields);

// XDMF temporal collection over snapshots, for ParaView's time slider.
struct SnapshotEntry {
    double time;
    std::string h5_name;   // relative to the series file
    std::size_t n;
};
void write_xdmf_series(const std::filesystem::path& path, const std::vector<SnapshotEntry>& snaps,
                       bool solver_fields);

// The snapshot files of a solver run folder (RUN/snapshots/*.h5), in order.
// Throws InputError when there are none.
std::vector<std::filesystem::path> snapshot_files(const std::filesystem::path& run);

}  // namespace cmd
