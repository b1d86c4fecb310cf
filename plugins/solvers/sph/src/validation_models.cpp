#include "validation_models.hpp"

#include <cmath>
#include <numbers>

namespace cmd::sph {

ParticleData channel_model(double d0, double L, int nx, int ny, int layers) {
    ParticleData p;
    const int nz = static_cast<int>(std::lround(L / d0));
    std::uint64_t id = 1;
    for (int k = -layers; k < nz + layers; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const double x = (i + 0.5) * d0, y = (j + 0.5) * d0, z = (k + 0.5) * d0;
                if (k < 0) p.push(x, y, z, kBoundary, id++, kBottomPlate);
                else if (k >= nz) p.push(x, y, z, kBoundary, id++, kTopPlate);
                else p.push(x, y, z, kFluid, id++, kFluidBody);
            }
    return p;
}

ParticleData tank_model(const TankSpec& s) {
    ParticleData p;
    const bool two_d = s.ny == 0;
    const int jl = two_d ? 0 : (s.walls_y ? -s.layers : 0);
    const int jh = two_d ? 1 : (s.walls_y ? s.ny + s.layers : s.ny);
    std::uint64_t id = 1;
    for (int k = -s.layers; k < s.nz_wall; ++k)
        for (int j = jl; j < jh; ++j)
            for (int i = -s.layers; i < s.nx + s.layers; ++i) {
                const double x = (i + 0.5) * s.d0, y = two_d ? 0.0 : (j + 0.5) * s.d0, z = (k + 0.5) * s.d0;
                const bool inside = i >= 0 && i < s.nx && k >= 0 && (two_d || (j >= 0 && j < s.ny));
                if (!inside) {
                    p.push(x, y, z, kBoundary, id++, kTankWalls);
                } else if (i < s.fx && k < s.fz && (two_d || j < s.fy)) {
                    p.push(x, y, z, kFluid, id++, kFluidBody);
                }
            }
    return p;
}

double couette_velocity(double z, double t, double L, double nu, double v0) {
    const double pi = std::numbers::pi;
    double u = v0 * z / L;
    for (int n = 1; n <= 10000; ++n) {
        const double e = std::exp(-nu * n * n * pi * pi * t / (L * L));
        const double term = 2.0 * v0 / (n * pi) * (n % 2 ? -1.0 : 1.0) * std::sin(n * pi * z / L) * e;
        u += term;
        if (e < 1e-17 && n > 5) break;
    }
    return u;
}

double poiseuille_velocity(double z, double t, double L, double nu, double F) {
    const double pi = std::numbers::pi;
    double u = F / (2.0 * nu) * z * (L - z);
    for (int n = 0; n <= 10000; ++n) {
        const double m = 2.0 * n + 1.0;
        const double e = std::exp(-m * m * pi * pi * nu * t / (L * L));
        u -= 4.0 * F * L * L / (nu * pi * pi * pi * m * m * m) * std::sin(m * pi * z / L) * e;
        if (e < 1e-17 && n > 5) break;
    }
    return u;
}

}  // namespace cmd::sph
