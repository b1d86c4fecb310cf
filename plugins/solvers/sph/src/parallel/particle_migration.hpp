#pragma once
// Migration (SPEC 11): local particles that the decomposition gives to
// another part move to that rank, every field with them, appended there in
// rank order. The particle set must hold no ghosts.
#include <cstddef>

#include "simulation/particle_set.hpp"
#include "parallel/communicator.hpp"
#include "parallel/tree_decomposition.hpp"

namespace cmd::sph {

// Collective. Returns the number of particles this rank sent away.
std::size_t migrate_particles(ParticleSet& p, const TreeDecomposition& d, const Communicator& comm);

}  // namespace cmd::sph
