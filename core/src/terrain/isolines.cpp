#include "cmdhub/terrain/isolines.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>

namespace cmd::terrain {

std::vector<Ring> trace_isolines(const std::function<double(double, double)>& f, double x0, double y0,
                                 double h, std::size_t nx, std::size_t ny, double level) {
    std::vector<Ring> out;
    if (nx < 2 || ny < 2) return out;
    std::vector<double> v(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) v[j * nx + i] = f(x0 + double(i) * h, y0 + double(j) * h);
    auto above = [&](std::size_t i, std::size_t j) { return v[j * nx + i] >= level; };
    // Edge keys: horizontal edge (i,j)-(i+1,j) is 2 (j nx + i), vertical (i,j)-(i,j+1) is that + 1.
    auto hkey = [&](std::size_t i, std::size_t j) { return std::uint64_t(2 * (j * nx + i)); };
    auto vkey = [&](std::size_t i, std::size_t j) { return std::uint64_t(2 * (j * nx + i) + 1); };
    std::unordered_map<std::uint64_t, std::array<std::int64_t, 2>> adj;
    auto link1 = [&](std::uint64_t a, std::uint64_t b) {
        auto it = adj.try_emplace(a, std::array<std::int64_t, 2>{-1, -1}).first;
        (it->second[0] < 0 ? it->second[0] : it->second[1]) = std::int64_t(b);
    };
    auto link = [&](std::uint64_t a, std::uint64_t b) { link1(a, b); link1(b, a); };

    for (std::size_t j = 0; j + 1 < ny; ++j)
        for (std::size_t i = 0; i + 1 < nx; ++i) {
            const bool a = above(i, j), b = above(i + 1, j), c = above(i + 1, j + 1), d = above(i, j + 1);
            const std::uint64_t bottom = hkey(i, j), right = vkey(i + 1, j), top = hkey(i, j + 1),
                                left = vkey(i, j);
            std::vector<std::uint64_t> cut;
            if (a != b) cut.push_back(bottom);
            if (b != c) cut.push_back(right);
            if (c != d) cut.push_back(top);
            if (d != a) cut.push_back(left);
            if (cut.size() == 2) {
                link(cut[0], cut[1]);
            } else if (cut.size() == 4) {
                // Saddle: the corners whose class differs from the centre's are cut off.
                const double m = 0.25 * (v[j * nx + i] + v[j * nx + i + 1] + v[(j + 1) * nx + i + 1] +
                                         v[(j + 1) * nx + i]);
                const bool centre = m >= level;
                if (a != centre) link(left, bottom);
                if (b != centre) link(bottom, right);
                if (c != centre) link(right, top);
                if (d != centre) link(top, left);
            }
        }

    auto point_of = [&](std::uint64_t key) {
        const std::size_t cell = key / 2;
        const std::size_t i = cell % nx, j = cell / nx;
        const std::size_t i2 = (key & 1) ? i : i + 1, j2 = (key & 1) ? j + 1 : j;
        const double va = v[j * nx + i], vb = v[j2 * nx + i2];
        const double t = (level - va) / (vb - va);
        Node n;
        n.x = x0 + h * (double(i) + t * double(i2 - i));
        n.y = y0 + h * (double(j) + t * double(j2 - j));
        return n;
    };
    std::unordered_map<std::uint64_t, bool> used;
    auto walk = [&](std::uint64_t start) {
        Ring r;
        std::int64_t prev = -1;
        std::uint64_t cur = start;
        while (true) {
            used[cur] = true;
            r.push_back(point_of(cur));
            const auto& nb = adj[cur];
            std::int64_t next = -1;
            for (std::int64_t k : nb)
                if (k >= 0 && k != prev && !used[std::uint64_t(k)]) { next = k; break; }
            if (next < 0) {
                // Closed when the start is a neighbour of the end.
                if (r.size() > 2 && (nb[0] == std::int64_t(start) || nb[1] == std::int64_t(start)))
                    r.push_back(r.front());
                break;
            }
            prev = std::int64_t(cur);
            cur = std::uint64_t(next);
        }
        if (r.size() >= 2) out.push_back(std::move(r));
    };
    std::vector<std::uint64_t> keys;
    keys.reserve(adj.size());
    for (auto& [k, nb] : adj) keys.push_back(k);
    std::sort(keys.begin(), keys.end());  // deterministic output
    for (auto k : keys)  // open lines start at an end (an edge on the lattice border)
        if (adj[k][1] < 0 && !used[k]) walk(k);
    for (auto k : keys)
        if (!used[k]) walk(k);
    return out;
}

}  // namespace cmd::terrain
