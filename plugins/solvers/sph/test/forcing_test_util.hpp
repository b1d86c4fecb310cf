#pragma once
// Shared by the tsunami forcing tests (issue 17): flume runs through the
// Simulation, the solitary wave's series at a side, gauges.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "forcing/solitary_wave.hpp"
#include "sph_test_util.hpp"

namespace sphtest {

using KV = std::vector<std::pair<std::string, std::string>>;

// The solitary wave's level and velocity at a side, as a CSV series
// t,eta,u: the crest passes at t0 = theta0 / (k c) (eta(0) = H sech^2(theta0)),
// u = c eta / (d + eta) (the wave's mass flux); with_u false writes t,eta only.
inline std::filesystem::path write_solitary_series(const std::filesystem::path& file, double H, double d,
                                                   double duration, bool with_u = true, double theta0 = 3.8,
                                                   double step = 0.002) {
    const cmd::sph::SolitaryWave w{H, d, 9.81};
    const double t0 = theta0 / (w.k() * w.celerity());
    std::ofstream o(file);
    o << (with_u ? "t,eta,u\n" : "t,eta\n");
    o.precision(12);
    for (double t = 0; t <= duration + 1e-12; t += step) {
        const double e = w.eta(w.celerity() * (t - t0));
        o << t << "," << e;
        if (with_u) o << "," << w.velocity(e);
        o << "\n";
    }
    return file;
}

inline double solitary_crest_time(double H, double d, double theta0 = 3.8) {
    const cmd::sph::SolitaryWave w{H, d, 9.81};
    return theta0 / (w.k() * w.celerity());
}

// A Simulation of a flume (validation_models.hpp) with the case's keys.
struct FlumeRun {
    cmd::sph::FlumeSpec spec;
    KV keys;
};

inline KV flume_keys(const cmd::sph::FlumeSpec& s, double end) {
    const double c = std::sqrt(9.81 * s.depth);
    return {{"sph.dimensions", "2"},
            {"fluid.c0", std::to_string(10 * c)},
            {"time.end", std::to_string(end)},
            {"time.progress-every", "1e9"},
            // Explicit: the figures were measured with these, whatever the defaults become.
            {"sph.boundary", "dynamic"},
            {"sph.density-diffusion", "0"}};
}

inline cmd::sph::StartState flume_start(const cmd::sph::FlumeSpec& s) {
    cmd::sph::StartState st;
    st.particles = cmd::sph::flume_model(s);
    st.d0 = s.d0();
    return st;
}

}  // namespace sphtest

namespace sphtest {

// A wave gauge: the water surface at x (surface_elevation, averaged over
// x +- half_width in 9 samples: the particles' lattice noise smoothed over a
// few particles, far shorter than the waves).
inline double gauge_level(const cmd::ParticleData& p, const cmd::sph::FlumeSpec& s, double x, double half_width) {
    double e = 0;
    for (int q = 0; q < 9; ++q) e += cmd::sph::surface_elevation(p, s, x + (q - 4) / 4.0 * half_width);
    return e / 9;
}

// A gauge's record: the crest's height, and the time of the wave's passage
// (the centroid in time of the record's part above half its maximum, which
// noise at the crest hardly moves).
struct GaugeRecord {
    std::vector<double> t, eta;
    double max() const {
        double m = -1e300;
        for (double e : eta) m = std::max(m, e);
        return m;
    }
    double passage(double t_lo = -1e300, double t_hi = 1e300) const {
        double m = -1e300;
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] >= t_lo && t[k] <= t_hi) m = std::max(m, eta[k]);
        double sw = 0, st = 0;
        for (std::size_t k = 0; k < t.size(); ++k) {
            if (t[k] < t_lo || t[k] > t_hi) continue;
            const double w = std::max(0.0, eta[k] - 0.5 * m);
            sw += w, st += w * t[k];
        }
        return st / sw;
    }
    double max_in(double t_lo, double t_hi) const {
        double m = -1e300;
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] >= t_lo && t[k] <= t_hi) m = std::max(m, eta[k]);
        return m;
    }
};

// Least-squares speed of a wave from passage times at positions (|dx/dt|).
inline double fitted_speed(const std::vector<double>& x, const std::vector<double>& t) {
    const double n = double(x.size());
    double sx = 0, st = 0, sxx = 0, sxt = 0;
    for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], st += t[k], sxx += x[k] * x[k], sxt += x[k] * t[k];
    return std::abs((n * sxx - sx * sx) / (n * sxt - sx * st));
}

}  // namespace sphtest
