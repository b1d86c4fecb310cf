#pragma once
// Cell-linked-list neighbour search (Monaghan & Gingold 1983; the paper uses
// cells of 2.5 h). Particles are binned into cubic cells of side >= the kernel
// support, so every neighbour of a particle lies in its own cell or one of
// the 26 around it. Built by a counting sort, O(N).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cmd::sph {

class CellList {
public:
    // Bin particles 0..n-1 into cells of side `cell_size` over their bounding box.
    void build(const double* x, const double* y, const double* z, std::size_t n, double cell_size);

    std::size_t cell_of(std::size_t i) const { return cell_[i]; }
    std::size_t num_cells() const { return start_.empty() ? 0 : start_.size() - 1; }
    // Particles of cell c: sorted()[begin(c) .. end(c)).
    std::size_t begin(std::size_t c) const { return start_[c]; }
    std::size_t end(std::size_t c) const { return start_[c + 1]; }
    const std::vector<std::uint32_t>& sorted() const { return sorted_; }

    // Calls f(j) for every particle j in the 27 cells around particle i's cell
    // (including i itself).
    template <class F>
    void for_each_candidate(std::size_t i, F&& f) const {
        const std::size_t c = cell_[i];
        const long ci = static_cast<long>(c % nx_);
        const long cj = static_cast<long>((c / nx_) % ny_);
        const long ck = static_cast<long>(c / (nx_ * ny_));
        const long k0 = ck > 0 ? ck - 1 : 0, k1 = ck + 1 < static_cast<long>(nz_) ? ck + 1 : ck;
        const long j0 = cj > 0 ? cj - 1 : 0, j1 = cj + 1 < static_cast<long>(ny_) ? cj + 1 : cj;
        const long i0 = ci > 0 ? ci - 1 : 0, i1 = ci + 1 < static_cast<long>(nx_) ? ci + 1 : ci;
        for (long k = k0; k <= k1; ++k)
            for (long j = j0; j <= j1; ++j) {
                // Cells i0..i1 of one row are contiguous in the sorted array.
                const std::size_t row = (static_cast<std::size_t>(k) * ny_ + static_cast<std::size_t>(j)) * nx_;
                const std::size_t b = start_[row + static_cast<std::size_t>(i0)];
                const std::size_t e = start_[row + static_cast<std::size_t>(i1) + 1];
                for (std::size_t s = b; s < e; ++s) f(static_cast<std::size_t>(sorted_[s]));
            }
    }

    std::size_t nx() const { return nx_; }
    std::size_t ny() const { return ny_; }
    std::size_t nz() const { return nz_; }

private:
    std::size_t nx_ = 0, ny_ = 0, nz_ = 0;
    std::vector<std::size_t> cell_;      // per particle
    std::vector<std::size_t> start_;     // per cell + 1
    std::vector<std::uint32_t> sorted_;  // particle indices by cell
};

}  // namespace cmd::sph
