#include "hazard/probes.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(const std::string& s) {
    std::vector<std::string> f;
    std::size_t b = 0;
    for (;;) {
        const auto c = s.find(',', b);
        f.push_back(trim(s.substr(b, c == std::string::npos ? std::string::npos : c - b)));
        if (c == std::string::npos) break;
        b = c + 1;
    }
    return f;
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

std::vector<Probe> read_probes(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(file.string() + ": cannot open the probe file (probes.file)");
    std::vector<Probe> v;
    std::set<std::string> names;
    std::string line;
    int n = 0;
    bool first = true;
    while (std::getline(in, line)) {
        ++n;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string where = file.string() + " line " + std::to_string(n);
        const auto f = split_commas(line);
        if (first && f.size() == 3 && lower(f[0]) == "name" && lower(f[1]) == "x" && lower(f[2]) == "y") {
            first = false;
            continue;  // the CSV header
        }
        first = false;
        Probe p;
        try {
            if (f.size() == 3) {
                // name,x,y
                if (f[0].empty()) throw InputError(where + ": the gauge name is empty");
                if (f[0].find_first_of("\"'") != std::string::npos)
                    throw InputError(where + ": gauge name '" + f[0] + "' has a quote (not allowed)");
                p.name = f[0];
                p.x = parse_real(f[1], where + ": x");
                p.y = parse_real(f[2], where + ": y");
            } else {
                std::vector<double> xy;
                try {
                    xy = parse_real_list(line, where);
                } catch (const Error&) {
                }
                if (xy.size() != 2)
                    throw InputError(where + ": expected 'name,x,y' or 'x,y', got '" + trim(line) + "'");
                p.x = xy[0], p.y = xy[1];
                p.name = std::to_string(v.size());
            }
        } catch (const InputError&) {
            throw;
        } catch (const Error& e) {
            throw InputError(std::string(e.what()) + " (expected 'name,x,y' or 'x,y')");
        }
        if (!names.insert(p.name).second) throw InputError(where + ": gauge name '" + p.name + "' is used twice");
        v.push_back(std::move(p));
    }
    if (v.empty()) throw InputError(file.string() + ": no probe points");
    return v;
}

std::vector<ProbeSample> sample_probes(const ParticleSet& p, const std::vector<Probe>& at, double radius,
                                       double d0, const Communicator& comm) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const std::size_t m = at.size();
    const double r2 = radius * radius;
    // Round 1: each column's fluid extent, velocity sum and count.
    std::vector<double> lo(m, kInf), hi(m, -kInf), sums(4 * m, 0.0);
    for (std::size_t k = 0; k < m; ++k)
        for (std::size_t i = 0; i < p.n_local; ++i) {
            const double dx = p.x[i] - at[k].x, dy = p.y[i] - at[k].y;
            if (dx * dx + dy * dy >= r2 || p.kind[i] != kFluid) continue;
            lo[k] = std::min(lo[k], p.z[i]);
            hi[k] = std::max(hi[k], p.z[i]);
            sums[4 * k] += p.vx[i], sums[4 * k + 1] += p.vy[i], sums[4 * k + 2] += p.vz[i];
            sums[4 * k + 3] += 1;
        }
    comm.min(lo);
    comm.max(hi);
    comm.sum(sums);
    // Round 2: the highest boundary particle under the column's lowest fluid particle.
    std::vector<double> zb(m, -kInf);
    for (std::size_t k = 0; k < m; ++k) {
        if (sums[4 * k + 3] == 0) continue;
        for (std::size_t i = 0; i < p.n_local; ++i) {
            const double dx = p.x[i] - at[k].x, dy = p.y[i] - at[k].y;
            if (dx * dx + dy * dy >= r2 || p.kind[i] != kBoundary || p.z[i] >= lo[k]) continue;
            zb[k] = std::max(zb[k], p.z[i]);
        }
    }
    comm.max(zb);
    std::vector<ProbeSample> out(m);
    for (std::size_t k = 0; k < m; ++k) {
        const double nf = sums[4 * k + 3];
        if (nf == 0) continue;
        const double ground = zb[k] > -kInf ? zb[k] + 0.5 * d0 : lo[k] - 0.5 * d0;
        ProbeSample& s = out[k];
        s.depth = hi[k] + 0.5 * d0 - ground;
        s.vx = sums[4 * k] / nf, s.vy = sums[4 * k + 1] / nf, s.vz = sums[4 * k + 2] / nf;
    }
    return out;
}

ProbeSample sample_probe(const ParticleSet& p, const Probe& at, double radius, double d0) {
    return sample_probes(p, {at}, radius, d0, Communicator{})[0];
}

}  // namespace cmd::sph
