#pragma once
// c ? a : b for two values already computed, as bit operations: the
// compiler keeps a loop that uses it branch-free (a conditional division
// would stop vectorisation). For the kernel and the pair terms.
#include <bit>
#include <cstdint>

namespace cmd::sph {

[[gnu::always_inline]] inline double select(bool c, double a, double b) {
    const std::uint64_t m = std::uint64_t(0) - std::uint64_t(c);
    return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) | (std::bit_cast<std::uint64_t>(b) & ~m));
}

}  // namespace cmd::sph
