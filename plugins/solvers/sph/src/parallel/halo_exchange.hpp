#pragma once
// Halo exchange (SPEC 11): the particles within reach of another part (or of
// a periodic side) are copied there as ghosts before each force evaluation.
// The plan (which local particle goes to which rank, with which periodic
// shift) is built once per step; exchange() sends every field and appends the
// ghosts, update() refreshes the moving fields (position, velocity, density,
// pressure) of the same ghosts in the same order, e.g. after the predictor.
// Ghosts are appended in rank order, and a rank's own periodic images are
// among them, so one rank and many ranks visit the same pairs.
// Only neighbouring parts exchange (issue 15 item 6): build() finds the peers,
// the ranks whose particles can be within reach of this part or whose part
// this rank's particles can reach, from every rank's particle bounding box
// (one allgather of 6 numbers a rank) and the decomposition's part boxes,
// periodic images included; the transfers are point-to-point with them.
#include <array>
#include <cstdint>
#include <vector>

#include "simulation/particle_set.hpp"
#include "parallel/communicator.hpp"
#include "parallel/tree_decomposition.hpp"

namespace cmd::sph {

struct Periodicity {
    std::array<bool, 3> periodic{false, false, false};
    std::array<double, 3> lo{}, hi{};
};

class HaloPlan {
public:
    // Every local particle of `p` within `reach` of another part, or of the
    // far side of a periodic axis, is planned as a ghost there; fluid
    // particles within reach + fluid_extra (the modified dynamic boundary
    // samples the fluid around ghost nodes up to twice a normal's length
    // beyond the boundary particles). Collective.
    void build(const ParticleSet& p, const TreeDecomposition& d, const Periodicity& per, double reach,
               const Communicator& comm, double fluid_extra = 0);
    // Appends the ghosts with all their fields; `p` must hold no ghosts. Collective.
    void exchange(ParticleSet& p);
    // Refreshes position, velocity, density and pressure of the ghosts that
    // exchange() appended, from their sources' current values. Collective.
    void update(ParticleSet& p) const;
    // Refreshes density and pressure only (after the boundary particles'
    // densities were assigned from the fluid). Collective.
    void update_density(ParticleSet& p) const;

    std::size_t ghosts() const { return n_recv_total_; }
    // The ranks this rank exchanges with, ascending, itself included (empty
    // before the first build); symmetric over the ranks.
    const std::vector<int>& peers() const { return peers_; }
    // Bytes this rank sent to other ranks since construction.
    std::uint64_t bytes_sent() const { return bytes_sent_; }

private:
    struct Entry {
        std::uint32_t index;
        std::array<std::int8_t, 3> shift;  // in periods, per axis
    };
    template <class Pack, class Unpack>
    void transfer(std::size_t record_bytes, Pack&& pack, Unpack&& unpack) const;

    Communicator comm_;  // a copy (a small value): the plan never refers to its builder
    std::array<double, 3> period_{};
    std::vector<int> peers_;
    std::vector<std::vector<Entry>> send_;  // per peer (own rank: periodic images)
    std::size_t n_recv_total_ = 0;
    mutable std::uint64_t bytes_sent_ = 0;
    mutable std::vector<char> send_buffer_;  // kept between transfers: no allocation once grown
};

}  // namespace cmd::sph
