#pragma once
// The solitary wave and the long-wave relations the forcing uses, and the
// paddle law that makes a solitary wave in a flume.
//
// Solitary wave of height H in still water of depth d (Boussinesq; the form
// of the NTHMP benchmarks, Synolakis 1987 eq. 2.1):
//   eta(xi) = H sech^2(k xi),  k = sqrt(3 H / (4 d^3)),  c = sqrt(g (d + H)),
// xi the distance from the crest along the direction of travel. Its
// depth-averaged velocity carries its mass at speed c: u (d + eta) = c eta.
//
// Goring (1978), "Tsunamis - the propagation of long waves onto a shelf",
// Caltech report KH-R-38, ch. 3: a piston whose speed equals the wave's
// depth-averaged velocity at the piston, dX/dt = c eta(X, t) / (d + eta),
// makes the wave. With theta = k (c t - X - lambda) this integrates to
//   X = (H / (k d)) (1 + tanh theta),
// so theta solves theta + (H/d)(1 + tanh theta) = k (c t - lambda): the
// stroke is 2 H / (k d) = sqrt(16 H d / 3).
#include <cmath>

namespace cmd::sph {

// The long-wave relation between level and depth-averaged velocity of a wave
// entering still water of depth h: u = eta sqrt(g / (h + eta)) (issue 17; the
// velocity whose flux u (h + eta) travels at sqrt(g (h + eta))).
inline double long_wave_velocity(double eta, double h, double g) {
    const double depth = h + eta;
    return depth > 0 ? eta * std::sqrt(g / depth) : 0.0;
}

struct SolitaryWave {
    double H = 0, d = 1, g = 9.81;

    double k() const { return std::sqrt(3.0 * H / (4.0 * d * d * d)); }
    double celerity() const { return std::sqrt(g * (d + H)); }
    // Surface elevation at distance xi from the crest.
    double eta(double xi) const {
        const double s = 1.0 / std::cosh(k() * xi);
        return H * s * s;
    }
    // Depth-averaged velocity along the direction of travel where the level is eta.
    double velocity(double eta_here) const { return celerity() * eta_here / (d + eta_here); }
    // Integral of eta over (-inf, xi): the wave's volume per unit width behind xi.
    double volume_below(double xi) const { return H / k() * (std::tanh(k() * xi) + 1.0); }
};

// Goring's (1978) piston for a solitary wave. The motion starts at t = 0
// with theta = -theta0 (eta at the paddle then H sech^2(theta0), 0.2 % of H
// for theta0 = 3.8) and ends with the full stroke.
struct GoringPaddle {
    SolitaryWave wave;
    double theta0 = 3.8;

    double stroke() const { return 2.0 * wave.H / (wave.k() * wave.d); }
    // The phase at time t (Newton on theta + (H/d)(1 + tanh theta) = k c t - theta0 + (H/d)(1 - tanh theta0)).
    double theta(double t) const {
        const double a = wave.H / wave.d, kc = wave.k() * wave.celerity();
        const double rhs = kc * t - theta0 + a * (1.0 - std::tanh(theta0));
        double th = rhs - a;  // a first guess
        for (int it = 0; it < 60; ++it) {
            const double f = th + a * (1.0 + std::tanh(th)) - rhs;
            const double s = 1.0 / std::cosh(th);
            const double step = f / (1.0 + a * s * s);
            th -= step;
            if (std::abs(step) < 1e-15 * (1.0 + std::abs(th))) break;
        }
        return th;
    }
    // Displacement from the start position, m (0 at t <= 0).
    double displacement(double t) const {
        if (t <= 0) return 0.0;
        return wave.H / (wave.k() * wave.d) * (std::tanh(theta(t)) - std::tanh(-theta0));
    }
    // Time at which the crest leaves the paddle (theta = 0).
    double crest_time() const {
        const double a = wave.H / wave.d, kc = wave.k() * wave.celerity();
        return (theta0 + a - a * (1.0 - std::tanh(theta0))) / kc;
    }
    // Time by which the stroke is complete but for 0.2 % (theta = theta0).
    double duration() const {
        const double a = wave.H / wave.d, kc = wave.k() * wave.celerity();
        return (2.0 * theta0 + a * (1.0 + std::tanh(theta0)) - a * (1.0 - std::tanh(theta0))) / kc;
    }
};

}  // namespace cmd::sph
