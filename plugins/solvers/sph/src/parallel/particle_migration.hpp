#pragma once
// Migration (SPEC 11): local particles that the decomposition gives to
// another part move to that rank, every field with them, appended there in
// rank order. The particle set must hold no ghosts.
#include <cstddef>
#include <vector>

#include "simulation/particle_set.hpp"
#include "parallel/communicator.hpp"
#include "parallel/tree_decomposition.hpp"

namespace cmd::sph {

// Collective. Returns the number of particles this rank sent away. With
// `peers` (a symmetric neighbour set such as HaloPlan::peers(); every rank
// passes one or every rank none), the particles go point-to-point to those
// ranks when every leaving particle of every rank goes to one of its peers
// (agreed with one reduction), as in a step where particles move less than a
// halo's reach; otherwise (start-up, re-balance, or without peers) any rank
// may send to any rank.
std::size_t migrate_particles(ParticleSet& p, const TreeDecomposition& d, const Communicator& comm,
                              const std::vector<int>* peers = nullptr);

}  // namespace cmd::sph
