// AVX-512 versions of the candidate filter and square roots
// (candidate_filter.hpp), x86-64 only: CMake leaves this file out elsewhere.
#include "neighbours/candidate_filter.hpp"

#if CMDHUB_SPH_X86_KERNELS
#include <immintrin.h>

namespace cmd::sph {

namespace {

// 16 candidates a pass; the kept indices compressed into `out`.
__attribute__((target("avx512f"))) std::size_t filter_avx512(const float* sx, const float* sy, const float* sz,
                                                             const float* tag, std::size_t b, std::size_t e,
                                                             float x, float y, float z, float s2,
                                                             std::uint32_t* out) {
    const __m512 vx = _mm512_set1_ps(x), vy = _mm512_set1_ps(y), vz = _mm512_set1_ps(z), vs = _mm512_set1_ps(s2);
    __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(b)),
                                   _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    const __m512i sixteen = _mm512_set1_epi32(16);
    std::size_t m = 0;
    for (std::size_t t = b; t < e; t += 16) {
        const std::size_t left = e - t;
        const __mmask16 live = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1u);
        const __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, sx + t), vx);
        const __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, sy + t), vy);
        const __m512 dz = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, sz + t), vz);
        const __m512 r2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)),
                                        _mm512_mul_ps(dz, dz));
        __mmask16 keep = _mm512_mask_cmp_ps_mask(live, r2, vs, _CMP_LT_OQ);
        if (tag) keep = _mm512_mask_cmp_ps_mask(keep, _mm512_maskz_loadu_ps(live, tag + t), _mm512_setzero_ps(), _CMP_EQ_OQ);
        _mm512_storeu_si512(out + m, _mm512_maskz_compress_epi32(keep, idx));
        m += static_cast<std::size_t>(__builtin_popcount(keep));
        idx = _mm512_add_epi32(idx, sixteen);
    }
    return m;
}

__attribute__((target("avx512f"))) void sqrt_avx512(const double* r2, double* r, std::size_t n) {
    for (std::size_t k = 0; k < n; k += 8) {
        const __mmask8 live = n - k >= 8 ? __mmask8(0xFF) : __mmask8((1u << (n - k)) - 1u);
        _mm512_mask_storeu_pd(r + k, live, _mm512_maskz_sqrt_pd(live, _mm512_maskz_loadu_pd(live, r2 + k)));
    }
}

}  // namespace

const CandidateKernels kAvx512CandidateKernels{filter_avx512, sqrt_avx512};

}  // namespace cmd::sph
#endif
