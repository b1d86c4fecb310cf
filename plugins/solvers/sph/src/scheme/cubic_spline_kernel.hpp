#pragma once
// Cubic spline kernel (Monaghan & Lattanzio 1985), support 2h, as SPEC 10
// writes it. A small value class (SPlisHSPlasH's kernel idea): the smoothing
// length is a member, never a global. One formula serves every use: F_W is
// the branch-free form the pair loop vectorises, W and F the scalar ones.
#include <cmath>
#include <numbers>

#include "scheme/branch_free.hpp"

namespace cmd::sph {

class CubicSplineKernel {
public:
    // dim = 2 or 3 (normalisation 10/(7 pi h^2) or 1/(pi h^3)).
    explicit CubicSplineKernel(double h, int dim = 3) : h_(h), inv_h_(1.0 / h) {
        sigma_ = dim == 2 ? 10.0 / (7.0 * std::numbers::pi * h * h)
                          : 1.0 / (std::numbers::pi * h * h * h);
    }

    double h() const { return h_; }
    double inv_h() const { return inv_h_; }
    double support() const { return 2.0 * h_; }

    // F = (dW/dr) / r and W at 0 <= r < 2h, without branches (both pieces
    // computed, one selected), for a pair already known to be within the
    // support. grad_i W_ij = F(r) r_ij; F is finite as r -> 0 (dW/dr ~
    // -3 sigma q / h), so coincident particles need no special case.
    [[gnu::always_inline]] void F_W(double r, double& F, double& W) const {
        const double q = r * inv_h_;
        const double t = 2.0 - q;
        const double F_in = sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
        const double F_out = -sigma_ * inv_h_ * 0.75 * t * t / r;
        const double W_in = sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        const double W_out = sigma_ * 0.25 * t * t * t;
        F = select(q < 1.0, F_in, F_out);
        W = select(q < 1.0, W_in, W_out);
    }

    // W(r, h), 0 beyond the support.
    double W(double r) const {
        if (!(r < support())) return 0.0;
        double F, W;
        F_W(r, F, W);
        return W;
    }
    double W_zero() const { return sigma_; }
    // F(r) = (dW/dr) / r, 0 beyond the support.
    double F(double r) const {
        if (!(r < support())) return 0.0;
        double F, W;
        F_W(r, F, W);
        return F;
    }
    // dW/dr (<= 0).
    double dWdr(double r) const { return F(r) * r; }

private:
    double h_, inv_h_, sigma_;
};

}  // namespace cmd::sph
