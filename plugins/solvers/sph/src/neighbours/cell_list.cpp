#include "neighbours/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cmd::sph {

void CellList::build(const double* x, const double* y, const double* z, std::size_t n,
                     double cell_size, double reach) {
    if (n >= std::numeric_limits<std::uint32_t>::max())
        throw std::runtime_error("cell list: more than 2^32 particles on one process");
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (n > 0) {
        lo[0] = hi[0] = x[0];
        lo[1] = hi[1] = y[0];
        lo[2] = hi[2] = z[0];
    }
    for (std::size_t i = 1; i < n; ++i) {
        lo[0] = std::min(lo[0], x[i]); hi[0] = std::max(hi[0], x[i]);
        lo[1] = std::min(lo[1], y[i]); hi[1] = std::max(hi[1], y[i]);
        lo[2] = std::min(lo[2], z[i]); hi[2] = std::max(hi[2], z[i]);
    }
    const double inv = 1.0 / cell_size;
    auto dim = [&](int a) {
        return static_cast<std::size_t>(std::floor((hi[a] - lo[a]) * inv)) + 1;
    };
    nx_ = dim(0);
    ny_ = dim(1);
    nz_ = dim(2);
    cell_size_ = cell_size;
    for (int a = 0; a < 3; ++a) lo_[a] = lo[a];
    reach_cells_ = reach > cell_size ? static_cast<long>(std::ceil(reach / cell_size - 1e-12)) : 1;
    const double cells = static_cast<double>(nx_) * static_cast<double>(ny_) * static_cast<double>(nz_);
    if (cells > 4e8)
        throw std::runtime_error("cell list: " + std::to_string(nx_) + " x " + std::to_string(ny_) +
                                 " x " + std::to_string(nz_) +
                                 " cells; the particles are spread too widely for cell size " +
                                 std::to_string(cell_size) + " m");
    const std::size_t nc = nx_ * ny_ * nz_;
    cell_.resize(n);
    start_.assign(nc + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        auto idx = [&](double v, int a, std::size_t nd) {
            auto c = static_cast<std::size_t>((v - lo[a]) * inv);
            return c < nd ? c : nd - 1;
        };
        const std::size_t c = (idx(z[i], 2, nz_) * ny_ + idx(y[i], 1, ny_)) * nx_ + idx(x[i], 0, nx_);
        cell_[i] = static_cast<std::uint32_t>(c);
        ++start_[c + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) start_[c + 1] += start_[c];
    // Place from the back of each cell (ascending particle index within a
    // cell), which leaves start_[c + 1] = begin(c); then shift by one.
    sorted_.resize(n);
    for (std::size_t i = n; i-- > 0;) sorted_[--start_[cell_[i] + 1]] = static_cast<std::uint32_t>(i);
    for (std::size_t c = 0; c < nc; ++c) start_[c] = start_[c + 1];
    start_[nc] = static_cast<std::uint32_t>(n);
    sx_.resize(n);
    sy_.resize(n);
    sz_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
        const std::uint32_t i = sorted_[s];
        sx_[s] = static_cast<float>(x[i] - lo[0]);
        sy_[s] = static_cast<float>(y[i] - lo[1]);
        sz_[s] = static_cast<float>(z[i] - lo[2]);
    }
}

}  // namespace cmd::sph
