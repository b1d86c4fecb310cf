#pragma once
#include <cmath>

namespace cmd::sph {

// Tait equation of state (Monaghan 1994 eq. 3.4): p = B ((rho/rho0)^gamma - 1),
// B = c0^2 rho0 / gamma.
struct TaitEquationOfState {
    double rho0 = 1000, c0 = 10, gamma = 7;
    double B() const { return c0 * c0 * rho0 / gamma; }
    double pressure(double rho) const {
        const double x = rho / rho0;
        double xg;
        if (gamma == 7.0) {
            const double x2 = x * x;
            xg = x2 * x2 * x2 * x;
        } else {
            xg = std::pow(x, gamma);
        }
        return B() * (xg - 1.0);
    }
    // Inverse, for starting from a given pressure (hydrostatic start).
    double density(double p) const { return rho0 * std::pow(1.0 + p / B(), 1.0 / gamma); }
};
}  // namespace cmd::sph
