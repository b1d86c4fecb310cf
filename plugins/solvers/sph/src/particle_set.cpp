#include "particle_set.hpp"

#include <stdexcept>

namespace cmd::sph {

namespace {
template <class F>
void for_each_field(ParticleSet& s, F&& f) {
    f(s.x); f(s.y); f(s.z);
    f(s.vx); f(s.vy); f(s.vz);
    f(s.rho); f(s.p); f(s.mass);
    f(s.kind); f(s.group); f(s.id); f(s.wall);
}
}  // namespace

void ParticleSet::resize(std::size_t n) {
    for_each_field(*this, [n](auto& v) { v.resize(n); });
    n_local = n;
    ghost_source.clear();
}

void ParticleSet::clear_ghosts() {
    for_each_field(*this, [this](auto& v) { v.resize(n_local); });
    ghost_source.clear();
}

std::size_t ParticleSet::add_ghost(std::size_t i, double sx, double sy, double sz) {
    for_each_field(*this, [i](auto& v) { v.push_back(v[i]); });
    const std::size_t g = x.size() - 1;
    x[g] += sx;
    y[g] += sy;
    z[g] += sz;
    // A ghost of a ghost (a corner image) copies the same local particle.
    ghost_source.push_back(i < n_local ? i : ghost_source[i - n_local]);
    return g;
}

void ParticleSet::permute_local(const std::vector<std::size_t>& order) {
    if (n_ghost() != 0 || order.size() != n_local)
        throw std::logic_error("ParticleSet::permute_local: ghosts present or wrong order size");
    for_each_field(*this, [&order](auto& v) {
        auto old = v;
        for (std::size_t k = 0; k < order.size(); ++k) v[k] = old[order[k]];
    });
}

void ParticleSet::compact_local(const std::vector<std::uint8_t>& keep) {
    if (n_ghost() != 0 || keep.size() != n_local)
        throw std::logic_error("ParticleSet::compact_local: ghosts present or wrong mask size");
    std::size_t n = 0;
    for (std::size_t i = 0; i < n_local; ++i) {
        if (!keep[i]) continue;
        if (n != i) for_each_field(*this, [n, i](auto& v) { v[n] = v[i]; });
        ++n;
    }
    resize(n);
}

std::size_t ParticleSet::bytes_per_particle() const {
    return 9 * sizeof(double) + sizeof(std::uint8_t) + 2 * sizeof(std::int32_t) + sizeof(std::uint64_t);
}

}  // namespace cmd::sph
