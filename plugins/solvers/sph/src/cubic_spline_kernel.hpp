#pragma once
// Cubic spline kernel (Monaghan & Lattanzio 1985), support 2h, as SPEC 10
// writes it. A small value class (SPlisHSPlasH's kernel idea): the smoothing
// length is a member, never a global.
#include <cmath>
#include <numbers>

namespace cmd::sph {

class CubicSplineKernel {
public:
    // dim = 2 or 3 (normalisation 10/(7 pi h^2) or 1/(pi h^3)).
    explicit CubicSplineKernel(double h, int dim = 3) : h_(h), inv_h_(1.0 / h) {
        sigma_ = dim == 2 ? 10.0 / (7.0 * std::numbers::pi * h * h)
                          : 1.0 / (std::numbers::pi * h * h * h);
    }

    double h() const { return h_; }
    double support() const { return 2.0 * h_; }

    // W(r, h)
    double W(double r) const {
        const double q = r * inv_h_;
        if (q < 1.0) return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        if (q < 2.0) {
            const double t = 2.0 - q;
            return sigma_ * 0.25 * t * t * t;
        }
        return 0.0;
    }
    double W_zero() const { return sigma_; }

    // dW/dr (<= 0).
    double dWdr(double r) const {
        const double q = r * inv_h_;
        if (q < 1.0) return sigma_ * inv_h_ * (-3.0 * q + 2.25 * q * q);
        if (q < 2.0) {
            const double t = 2.0 - q;
            return -sigma_ * inv_h_ * 0.75 * t * t;
        }
        return 0.0;
    }
    // grad_i W_ij = F(r) r_ij with F = (dW/dr) / r; F is finite as r -> 0
    // (dW/dr ~ -3 sigma q / h), so no special case at coincident particles.
    double F(double r) const {
        const double q = r * inv_h_;
        if (q < 1.0) return sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
        if (q < 2.0) {
            const double t = 2.0 - q;
            return -sigma_ * inv_h_ * 0.75 * t * t / r;
        }
        return 0.0;
    }

private:
    double h_, inv_h_, sigma_;
};

}  // namespace cmd::sph
