#include "hazard/pressure_sensor.hpp"

#include <cmath>
#include <vector>

namespace cmd::sph {

double sensor_pressure(const ParticleSet& p, const SensorPoint& at, const CubicSplineKernel& W,
                       const Communicator& comm) {
    const double r2max = W.support() * W.support();
    std::vector<double> s = {0.0, 0.0};  // sum p W V, sum W V
    for (std::size_t i = 0; i < p.n_local; ++i) {
        if (p.kind[i] != cmd::kFluid) continue;
        const double dx = p.x[i] - at.x, dy = p.y[i] - at.y, dz = p.z[i] - at.z;
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= r2max) continue;
        const double wv = W.W(std::sqrt(r2)) * p.mass[i] / p.rho[i];
        s[0] += p.p[i] * wv;
        s[1] += wv;
    }
    comm.sum(s);
    return s[1] > 0 ? s[0] / s[1] : 0.0;
}

}  // namespace cmd::sph
