// Speed of ContourElevationInference and the gridders (Google Benchmark).
// The inference sheet has about 10^5 contour vertices (SPEC 6: "labels in well
// under a second"): dmgen's full-sheet hills on a plane, 2 m contours traced on
// a 4 m lattice and cut into pieces of 40 vertices, 30 spot heights.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "cmdhub/terrain/contour_inference.hpp"
#include "cmdhub/terrain/elevation_grid.hpp"
#include "cmdhub/terrain/isolines.hpp"

using namespace cmd;
using namespace cmd::terrain;

namespace {

double full_sheet(double x, double y) {
    const double hills[][4] = {{300, 300, 160, 200}, {900, 250, 120, 150}, {1500, 400, 180, 220}, {1200, 1100, 90, 260}};
    double z = 2 + 0.03 * x + 0.005 * y;
    for (auto& h : hills) {
        const double dx = x - h[0], dy = y - h[1];
        z += h[2] * std::exp(-(dx * dx + dy * dy) / (2 * h[3] * h[3]));
    }
    return z;
}

struct Sheet {
    ShapeLayer contours, points;
    std::vector<double> truth;
    std::size_t vertices = 0;
};

const Sheet& sheet() {
    static const Sheet s = [] {
        Sheet m;
        m.points.geometry = GeometryType::Point;
        for (double L = 2; L < 300; L += 2)
            for (auto& r : trace_isolines(full_sheet, 0, 0, 4.0, 501, 376, L)) {
                const bool index = std::llround(L / 2) % 5 == 0;
                for (std::size_t k = 0; k + 1 < r.size(); k += 39) {
                    Feature f;
                    f.parts.push_back(Ring(r.begin() + long(k), r.begin() + long(std::min(r.size(), k + 40))));
                    f.attributes["kind"] = std::string(index ? "index" : "main");
                    m.vertices += f.parts[0].size();
                    m.contours.features.push_back(std::move(f));
                    m.truth.push_back(L);
                }
            }
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> ux(0, 2000), uy(0, 1500);
        for (int k = 0; k < 30; ++k) {
            const double x = ux(rng), y = uy(rng);
            Feature f;
            f.parts.push_back({Node{x, y, std::round(full_sheet(x, y) * 10) / 10}});
            m.points.features.push_back(f);
        }
        return m;
    }();
    return s;
}

void BM_ContourElevationInference(benchmark::State& state) {
    const Sheet& s = sheet();
    InferenceOptions o;
    o.mode = state.range(0) ? InferenceMode::Extended : InferenceMode::Paper;
    o.dz = 2;
    InferenceResult r;
    for (auto _ : state) {
        state.PauseTiming();
        ShapeLayer c = s.contours;
        state.ResumeTiming();
        r = infer_contour_elevations(c, &s.points, o, &s.truth);
        benchmark::DoNotOptimize(r.n);
    }
    state.counters["vertices"] = double(s.vertices);
    state.counters["N0"] = double(r.n0);
    state.counters["R_percent"] = r.r_percent;
    state.counters["wrong"] = double(r.wrong);
    state.SetLabel(to_string(o.mode));
}
BENCHMARK(BM_ContourElevationInference)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Gridder(benchmark::State& state) {
    // The set-up: 2 km sheet, 2 m contours, 5 m grid (400 x 300 cells).
    static const Samples samples = [] {
        ShapeLayer c = sheet().contours;
        for (std::size_t k = 0; k < c.features.size(); ++k) c.features[k].attributes["z"] = sheet().truth[k];
        return collect_elevation_samples(&c, &sheet().points, 5);
    }();
    const GridSpec spec = grid_spec_for(Extent{0, 0, 2000, 1500}, 5);
    GridOptions o;
    o.method = static_cast<GridMethod>(state.range(0));
    o.tension = 0.5;
    o.tension_edges_only = state.range(1) != 0;
    for (auto _ : state) {
        auto g = grid_elevation(samples, spec, o);
        benchmark::DoNotOptimize(g.values.data());
    }
    state.counters["cells"] = double(spec.size());
    state.counters["samples"] = double(samples.size());
    state.SetLabel(std::string(to_string(o.method)) + (o.tension_edges_only ? " edges" : ""));
}
BENCHMARK(BM_Gridder)
    ->Args({int(GridMethod::Nearest), 0})
    ->Args({int(GridMethod::MinimumCurvature), 0})
    ->Args({int(GridMethod::Tension), 0})
    ->Args({int(GridMethod::Tension), 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace
