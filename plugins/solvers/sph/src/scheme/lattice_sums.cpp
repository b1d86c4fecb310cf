#include "scheme/lattice_sums.hpp"

#include <cmath>

namespace cmd::sph {

double viscous_lattice_sum(const CubicSplineKernel& k, double d0, double eta2, int dim) {
    // sum_j V_j 2 F r^2/(r^2 + eta^2) (u_i - u_j) for u = z^2 / 2 at a lattice
    // point, whose Laplacian is 1 (Morris et al. 1997 eq. 8 with rho uniform).
    const int m = static_cast<int>(std::ceil(k.support() / d0)) + 1;
    const double V = dim == 2 ? d0 * d0 : d0 * d0 * d0;
    double s = 0;
    for (int i = -m; i <= m; ++i)
        for (int j = (dim == 2 ? 0 : -m); j <= (dim == 2 ? 0 : m); ++j)
            for (int l = -m; l <= m; ++l) {
                const double r2 = d0 * d0 * double(i * i + j * j + l * l);
                if (r2 == 0 || r2 >= k.support() * k.support()) continue;
                const double dz = l * d0;
                s += V * 2.0 * k.F(std::sqrt(r2)) * r2 / (r2 + eta2) * (-0.5 * dz * dz);
            }
    return s;
}

double viscous_lattice_sum_sheared(const CubicSplineKernel& k, double d0, double eta2, int dim, int samples) {
    const int m = static_cast<int>(std::ceil(k.support() / d0)) + 1;
    const double V = dim == 2 ? d0 * d0 : d0 * d0 * d0;
    const double s2 = k.support() * k.support();
    double total = 0;
    for (int q = 0; q < samples; ++q) {
        const double X = d0 * (q + 0.5) / samples;
        double s = 0;
        for (int l = -m; l <= m; ++l)
            for (int j = (dim == 2 ? 0 : -m); j <= (dim == 2 ? 0 : m); ++j)
                for (int i = -2 * m - 1; i <= 2 * m + 1; ++i) {
                    // Layer l's particles sit at x = i d0 + l X (mod d0 the shift is what matters).
                    double x = i * d0 + std::fmod(l * X, d0);
                    const double dz = l * d0, dy = j * d0;
                    const double r2 = x * x + dy * dy + dz * dz;
                    if (r2 == 0 || r2 >= s2) continue;
                    s += V * 2.0 * k.F(std::sqrt(r2)) * r2 / (r2 + eta2) * (-0.5 * dz * dz);
                }
        total += s;
    }
    return total / samples;
}

}  // namespace cmd::sph
