#include "neighbours/candidate_filter.hpp"

#include <cmath>

#include "simulation/simd_path.hpp"

namespace cmd::sph {

namespace {

std::size_t filter_portable(const float* sx, const float* sy, const float* sz, const float* tag, std::size_t b,
                            std::size_t e, float x, float y, float z, float s2, std::uint32_t* out) {
    std::size_t m = 0;
    for (std::size_t t = b; t < e; ++t) {
        const float dx = sx[t] - x, dy = sy[t] - y, dz = sz[t] - z;
        out[m] = static_cast<std::uint32_t>(t);
        m += (dx * dx + dy * dy + dz * dz < s2) & (!tag || tag[t] == 0.0f);
    }
    return m;
}

void sqrt_portable(const double* r2, double* r, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) r[k] = std::sqrt(r2[k]);
}

}  // namespace

const CandidateKernels kPortableCandidateKernels{filter_portable, sqrt_portable};

const CandidateKernels& candidate_kernels() {
#if CMDHUB_SPH_X86_KERNELS
    // The AVX2 path keeps the portable filter (compiled for the baseline ISA).
    static const CandidateKernels& k =
        simd_path() == SimdPath::Avx512 ? kAvx512CandidateKernels : kPortableCandidateKernels;
    return k;
#else
    return kPortableCandidateKernels;
#endif
}

}  // namespace cmd::sph
