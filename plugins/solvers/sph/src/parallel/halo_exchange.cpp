#include "parallel/halo_exchange.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace cmd::sph {

void HaloPlan::build(const ParticleSet& p, const TreeDecomposition& d, const Periodicity& per, double reach_all,
                     const Communicator& comm, double fluid_extra) {
    comm_ = comm;
    const int P = comm.size(), me = comm.rank();
    for (int a = 0; a < 3; ++a) period_[a] = per.periodic[a] ? per.hi[a] - per.lo[a] : 0.0;
    const double* c[3] = {p.x.data(), p.y.data(), p.z.data()};
    const double far = std::max(reach_all, reach_all + fluid_extra);
    // The peers. Rank q can send to part r only if its particles' bounding
    // box, shifted by some period (none for r = q), comes within the farthest
    // reach of r's box: a necessary condition for the test per particle
    // below (rounding is monotone, so the box's corner is never farther than
    // a particle inside it). Every rank evaluates it for every pair from the
    // same numbers, so the peers agree; empty messages where a peer has
    // nothing to send.
    {
        constexpr double inf = std::numeric_limits<double>::infinity();
        double bb[6] = {inf, inf, inf, -inf, -inf, -inf};
        for (std::size_t i = 0; i < p.n_local; ++i)
            for (int a = 0; a < 3; ++a) bb[a] = std::min(bb[a], c[a][i]), bb[3 + a] = std::max(bb[3 + a], c[a][i]);
        const std::vector<double> all = comm.allgather(bb, 6);
        const double far2 = far * far * (1 + 1e-9);
        auto reaches = [&](int q, int r) {
            const double* b = &all[6 * static_cast<std::size_t>(q)];
            if (!(b[0] <= b[3])) return false;  // no particles
            const PartBox& t = d.box(r);
            for (int sx = -1; sx <= 1; ++sx)
                for (int sy = -1; sy <= 1; ++sy)
                    for (int sz = -1; sz <= 1; ++sz) {
                        const int s[3] = {sx, sy, sz};
                        bool ok = q != r || sx || sy || sz;
                        double d2 = 0;
                        for (int a = 0; a < 3 && ok; ++a) {
                            if (s[a] && !per.periodic[a]) ok = false;
                            const double lo = b[a] + s[a] * period_[a], hi = b[3 + a] + s[a] * period_[a];
                            const double g = std::max({t.lo[a] - hi, 0.0, lo - t.hi[a]});
                            d2 += g * g;
                        }
                        if (ok && d2 < far2) return true;
                    }
            return false;
        };
        peers_.clear();
        for (int r = 0; r < P; ++r)
            if (r == me || reaches(me, r) || reaches(r, me)) peers_.push_back(r);
    }
    send_.assign(peers_.size(), {});
    // A particle's images: itself and, near a periodic side, its copies one
    // period away (near both sides of a short period, both; and the corner
    // combinations).
    std::array<std::int8_t, 3> shifts[27];
    for (std::size_t i = 0; i < p.n_local; ++i) {
        const double reach = p.kind[i] == 0 ? reach_all + fluid_extra : reach_all;
        const double r2 = reach * reach;
        int ns = 1;
        shifts[0] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) {
            if (!per.periodic[a]) continue;
            const double v = c[a][i];
            std::int8_t ks[2];
            int nk = 0;
            if (v < per.lo[a] + reach) ks[nk++] = 1;
            if (v > per.hi[a] - reach) ks[nk++] = -1;
            const int base = ns;
            for (int k = 0; k < nk; ++k)
                for (int s = 0; s < base; ++s) {
                    shifts[ns] = shifts[s];
                    shifts[ns][static_cast<std::size_t>(a)] = ks[k];
                    ++ns;
                }
        }
        // Deep inside its own part and near no periodic side: nobody needs it.
        if (ns == 1 && d.depth_inside(me, c[0][i], c[1][i], c[2][i]) >= reach) continue;
        for (int s = 0; s < ns; ++s) {
            const double q[3] = {c[0][i] + shifts[s][0] * period_[0], c[1][i] + shifts[s][1] * period_[1],
                                 c[2][i] + shifts[s][2] * period_[2]};
            for (std::size_t k = 0; k < peers_.size(); ++k) {
                const int r = peers_[k];
                if (r == me && s == 0) continue;
                if (d.distance2(r, q[0], q[1], q[2]) < r2)
                    send_[k].push_back({static_cast<std::uint32_t>(i), shifts[s]});
            }
        }
    }
    n_recv_total_ = 0;
}

template <class Pack, class Unpack>
void HaloPlan::transfer(std::size_t rb, Pack&& pack, Unpack&& unpack) const {
    const std::size_t P = send_.size();
    std::vector<std::size_t> counts(P);
    std::size_t total = 0;
    for (std::size_t r = 0; r < P; ++r) total += counts[r] = send_[r].size() * rb;
    send_buffer_.resize(total);
    char* o = send_buffer_.data();
    for (std::size_t r = 0; r < P; ++r) {
        for (const Entry& e : send_[r]) {
            pack(e.index, e.shift[0] * period_[0], e.shift[1] * period_[1], e.shift[2] * period_[2], o);
            o += rb;
        }
        if (peers_[r] != comm_.rank()) bytes_sent_ += counts[r];
    }
    const std::vector<char> in = comm_.exchange(send_buffer_, counts, peers_, nullptr);
    for (std::size_t k = 0; k * rb < in.size(); ++k) unpack(k, in.data() + k * rb);
}

void HaloPlan::exchange(ParticleSet& p) {
    const std::size_t rb = ParticleSet::record_bytes();
    transfer(
        rb, [&p](std::size_t i, double sx, double sy, double sz, char* o) { p.pack(i, sx, sy, sz, o); },
        [&p](std::size_t, const char* rec) { p.append(rec); });
    n_recv_total_ = p.n_ghost();
}

void HaloPlan::update_density(ParticleSet& p) const {
    constexpr std::size_t rb = 2 * sizeof(double);
    const std::size_t base = p.n_local;
    transfer(
        rb,
        [&p](std::size_t i, double, double, double, char* o) {
            const double v[2] = {p.rho[i], p.p[i]};
            std::memcpy(o, v, sizeof v);
        },
        [&p, base](std::size_t k, const char* rec) {
            double v[2];
            std::memcpy(v, rec, sizeof v);
            p.rho[base + k] = v[0], p.p[base + k] = v[1];
        });
}

void HaloPlan::update(ParticleSet& p) const {
    // Position (shifted), velocity, density, pressure: 8 doubles.
    constexpr std::size_t rb = 8 * sizeof(double);
    const std::size_t base = p.n_local;
    transfer(
        rb,
        [&p](std::size_t i, double sx, double sy, double sz, char* o) {
            const double v[8] = {p.x[i] + sx, p.y[i] + sy, p.z[i] + sz, p.vx[i], p.vy[i], p.vz[i], p.rho[i], p.p[i]};
            std::memcpy(o, v, sizeof v);
        },
        [&p, base](std::size_t k, const char* rec) {
            double v[8];
            std::memcpy(v, rec, sizeof v);
            const std::size_t g = base + k;
            p.x[g] = v[0], p.y[g] = v[1], p.z[g] = v[2];
            p.vx[g] = v[3], p.vy[g] = v[4], p.vz[g] = v[5];
            p.rho[g] = v[6], p.p[g] = v[7];
        });
}

}  // namespace cmd::sph
