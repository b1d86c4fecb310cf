#pragma once
// What particle_file.cpp shares with the collective writer
// (parallel_io/particle_file_collective.cpp); not installed.
#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cmdhub/particle_file.hpp"

namespace cmd::detail {

// x, y, z as one N x 3 array.
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c);
// The root attributes of a particle file (SPEC 9); in a collective write every rank passes the same.
void write_attributes(hid_t f, const ParticleAttributes& a);
// The normals' N x 3 array, float32 (cmd_schema/particle-file.md).
std::vector<float> interleave_float(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c);
// The XDMF sidecar of one particle file of n particles.
std::string single_xdmf(const std::filesystem::path& path, std::size_t n, bool solver_fields, bool normals,
                        double time);
// Name of the vertex cells' connectivity dataset in /particles.
extern const char* const kConnectivity;
// What every writer checks before it writes: the fields agree in length and
// the schema version can hold what is written. Throws Error naming `path`.
void check_fields(const std::filesystem::path& path, const ParticleData& p, const ParticleAttributes& a);

}  // namespace cmd::detail
