// Kernel checks after SPlisHSPlasH's Tests/Kernel: the cubic spline
// integrates to 1, its gradient sums to 0 over a symmetric neighbourhood,
// it is non-negative with compact support 2h, and F is dW/dr / r.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "cell_list.hpp"
#include "cubic_spline_kernel.hpp"

using cmd::sph::CellList;
using cmd::sph::CubicSplineKernel;

namespace {
// Composite Simpson rule of f over [0, b], n even.
template <class F>
double simpson(F f, double b, int n) {
    const double dr = b / n;
    double s = f(0.0) + f(b);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * dr);
    return s * dr / 3.0;
}
}  // namespace

TEST(SphCubicSplineKernel, IntegratesToOne3D) {
    const CubicSplineKernel k(1.2, 3);
    // r^2 W is piecewise of degree 5, so Simpson's rule is not exact: a fine grid.
    const double I = simpson([&](double r) { return 4.0 * std::numbers::pi * r * r * k.W(r); }, k.support(), 20000);
    EXPECT_NEAR(I, 1.0, 1e-10);
}

TEST(SphCubicSplineKernel, IntegratesToOne2D) {
    const CubicSplineKernel k(0.7, 2);
    const double I = simpson([&](double r) { return 2.0 * std::numbers::pi * r * k.W(r); }, k.support(), 20000);
    EXPECT_NEAR(I, 1.0, 1e-10);
}

TEST(SphCubicSplineKernel, LatticeSumIsNearOneAtPaperSmoothingLength) {
    // sum_j V_j W(x_i - x_j) on the d0 lattice with h = 1.2 d0 (SPEC 10): the
    // SPH estimate of 1. Its error is the kernel's discretisation error.
    const double d0 = 1.0;
    const CubicSplineKernel k(1.2 * d0, 3);
    double s = 0;
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j)
            for (int l = -3; l <= 3; ++l) s += d0 * d0 * d0 * k.W(d0 * std::sqrt(double(i * i + j * j + l * l)));
    EXPECT_NEAR(s, 1.0, 0.01);
}

TEST(SphCubicSplineKernel, GradientSumVanishesOnSymmetricNeighbourhood) {
    const double d0 = 1.0;
    const CubicSplineKernel k(1.2 * d0, 3);
    double gx = 0, gy = 0, gz = 0, gabs = 0;
    // Particle i on a lattice point: its neighbourhood is point-symmetric.
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j)
            for (int l = -3; l <= 3; ++l) {
                if (i == 0 && j == 0 && l == 0) continue;
                const double dx = -i * d0, dy = -j * d0, dz = -l * d0;  // r_ij = x_i - x_j
                const double F = k.F(std::sqrt(dx * dx + dy * dy + dz * dz));
                gx += F * dx, gy += F * dy, gz += F * dz;
                gabs += std::abs(F * dx);
            }
    EXPECT_GT(gabs, 0.1);  // the sum has non-zero terms to cancel
    EXPECT_NEAR(gx, 0.0, 1e-14);
    EXPECT_NEAR(gy, 0.0, 1e-14);
    EXPECT_NEAR(gz, 0.0, 1e-14);
}

TEST(SphCubicSplineKernel, GradientIntegratesToZeroAndMatchesFiniteDifference) {
    const CubicSplineKernel k(1.2, 3);
    // dW/dr against central differences.
    for (double r : {0.1, 0.5, 1.0, 1.5, 2.0, 2.3}) {
        const double e = 1e-6;
        const double fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
        EXPECT_NEAR(k.dWdr(r), fd, 1e-7) << "r = " << r;
        EXPECT_NEAR(k.F(r) * r, k.dWdr(r), 1e-12) << "r = " << r;
    }
    // Integration by parts: int 4 pi r^2 W' dr = -int 8 pi r W dr (W(2h) = 0).
    const double a = simpson([&](double r) { return 4 * std::numbers::pi * r * r * k.dWdr(r); }, k.support(), 20000);
    const double b = simpson([&](double r) { return -8 * std::numbers::pi * r * k.W(r); }, k.support(), 20000);
    EXPECT_NEAR(a, b, 1e-9);
}

TEST(SphCubicSplineKernel, CompactSupportNonNegativeAndContinuous) {
    const CubicSplineKernel k(0.6, 3);
    for (double q = 0; q < 3.0; q += 0.001) {
        const double r = q * k.h();
        EXPECT_GE(k.W(r), 0.0);
        EXPECT_LE(k.dWdr(r), 0.0);
        if (q >= 2.0) {
            EXPECT_EQ(k.W(r), 0.0);
            EXPECT_EQ(k.dWdr(r), 0.0);
            EXPECT_EQ(k.F(r), 0.0);
        }
    }
    const double h = k.h(), e = 1e-12;
    EXPECT_NEAR(k.W(h - e), k.W(h + e), 1e-9);
    EXPECT_NEAR(k.dWdr(h - e), k.dWdr(h + e), 1e-9);
    EXPECT_NEAR(k.W(2 * h - e), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(k.W_zero(), k.W(0.0));
}

TEST(SphCellList, FindsExactlyTheBruteForceNeighbours) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3.0, 5.0);
    const std::size_t n = 2000;
    std::vector<double> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = 0.3 * u(rng);
    const double support = 0.8;
    CellList cl;
    cl.build(x.data(), y.data(), z.data(), n, 2.5 / 2.0 * support);
    for (std::size_t i = 0; i < n; i += 37) {
        std::set<std::size_t> a, b;
        cl.for_each_candidate(i, [&](std::size_t j) {
            const double r2 = (x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]) + (z[i] - z[j]) * (z[i] - z[j]);
            if (r2 < support * support) EXPECT_TRUE(a.insert(j).second) << "visited twice";
        });
        for (std::size_t j = 0; j < n; ++j) {
            const double r2 = (x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]) + (z[i] - z[j]) * (z[i] - z[j]);
            if (r2 < support * support) b.insert(j);
        }
        EXPECT_EQ(a, b) << "particle " << i;
    }
}
