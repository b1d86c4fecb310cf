#include "parallel/particle_migration.hpp"


#include <stdexcept>

namespace cmd::sph {

std::size_t migrate_particles(ParticleSet& p, const TreeDecomposition& d, const Communicator& comm) {
    if (p.n_ghost() != 0) throw std::logic_error("migrate_particles: ghosts present");
    if (comm.size() == 1) return 0;
    const int me = comm.rank();
    const std::size_t rb = ParticleSet::record_bytes(), P = static_cast<std::size_t>(comm.size());
    // Owners first, then each leaving particle packed straight into its rank's
    // part of one send buffer (no per-rank buffers to concatenate).
    std::vector<int> owner(p.n_local);
    std::vector<std::size_t> counts(P, 0);
    std::size_t sent = 0;
    for (std::size_t i = 0; i < p.n_local; ++i) {
        owner[i] = d.owner(p.x[i], p.y[i], p.z[i]);
        if (owner[i] != me) counts[static_cast<std::size_t>(owner[i])] += rb, ++sent;
    }
    std::vector<std::size_t> at(P, 0);
    for (std::size_t r = 1; r < P; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<char> send(sent * rb);
    std::vector<std::uint8_t> keep(p.n_local, 1);
    for (std::size_t i = 0; i < p.n_local; ++i) {
        if (owner[i] == me) continue;
        const auto r = static_cast<std::size_t>(owner[i]);
        p.pack(i, 0, 0, 0, send.data() + at[r]);
        at[r] += rb;
        keep[i] = 0;
    }
    std::vector<int>().swap(owner);
    const std::vector<char> in = comm.exchange(send, counts, nullptr);
    std::vector<char>().swap(send);
    if (sent) p.compact_local(keep);
    for (std::size_t k = 0; k * rb < in.size(); ++k) p.append(in.data() + k * rb);
    p.n_local = p.size();
    return sent;
}

}  // namespace cmd::sph
