#include "probes.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

std::vector<Probe> read_probes(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(file.string() + ": cannot open the probe file (probes.file)");
    std::vector<Probe> v;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string where = file.string() + " line " + std::to_string(n);
        std::vector<double> xy;
        try {
            xy = parse_real_list(line, where);
        } catch (const Error& e) {
            throw InputError(e.what());
        }
        if (xy.size() != 2) throw InputError(where + ": expected 'x,y', got '" + line + "'");
        v.push_back({xy[0], xy[1]});
    }
    if (v.empty()) throw InputError(file.string() + ": no probe points");
    return v;
}

ProbeSample sample_probe(const ParticleSet& p, const Probe& at, double radius, double d0) {
    const double r2 = radius * radius;
    double zf_lo = std::numeric_limits<double>::infinity(), zf_hi = -zf_lo;
    ProbeSample s;
    std::size_t nf = 0;
    for (std::size_t i = 0; i < p.n_local; ++i) {
        const double dx = p.x[i] - at.x, dy = p.y[i] - at.y;
        if (dx * dx + dy * dy >= r2 || p.kind[i] != kFluid) continue;
        zf_lo = std::min(zf_lo, p.z[i]);
        zf_hi = std::max(zf_hi, p.z[i]);
        s.vx += p.vx[i], s.vy += p.vy[i], s.vz += p.vz[i];
        ++nf;
    }
    if (nf == 0) return s;
    double ground = zf_lo - 0.5 * d0;
    double zb = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.n_local; ++i) {
        const double dx = p.x[i] - at.x, dy = p.y[i] - at.y;
        if (dx * dx + dy * dy >= r2 || p.kind[i] != kBoundary || p.z[i] >= zf_lo) continue;
        zb = std::max(zb, p.z[i]);
    }
    if (zb > -std::numeric_limits<double>::infinity()) ground = zb + 0.5 * d0;
    s.depth = zf_hi + 0.5 * d0 - ground;
    s.vx /= nf, s.vy /= nf, s.vz /= nf;
    return s;
}

}  // namespace cmd::sph
