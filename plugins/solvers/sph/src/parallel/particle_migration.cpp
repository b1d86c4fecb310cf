#include "parallel/particle_migration.hpp"


#include <algorithm>
#include <stdexcept>

namespace cmd::sph {

std::size_t migrate_particles(ParticleSet& p, const TreeDecomposition& d, const Communicator& comm,
                              const std::vector<int>* peers) {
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
    // Over the peers when every destination of every rank is one of its peers.
    bool to_peers = peers != nullptr && !peers->empty();
    if (to_peers) {
        for (std::size_t r = 0; r < P && to_peers; ++r)
            to_peers = counts[r] == 0 || std::binary_search(peers->begin(), peers->end(), static_cast<int>(r));
        to_peers = comm.max(static_cast<std::int64_t>(!to_peers)) == 0;
    }
    std::vector<char> in;
    if (to_peers) {
        std::vector<std::size_t> pc;  // counts per peer: the send buffer is in rank order, so in peer order too
        for (int r : *peers) pc.push_back(counts[static_cast<std::size_t>(r)]);
        in = comm.exchange(send, pc, *peers, nullptr);
    } else {
        in = comm.exchange(send, counts, nullptr);
    }
    std::vector<char>().swap(send);
    if (sent) p.compact_local(keep);
    for (std::size_t k = 0; k * rb < in.size(); ++k) p.append(in.data() + k * rb);
    p.n_local = p.size();
    return sent;
}

}  // namespace cmd::sph
