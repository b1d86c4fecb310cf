#pragma once
// The elevation grid (SPEC 7, paper 2.(1)a end): from known samples (labelled
// contour vertices densified to the grid spacing, points with z) to the grid
// layer `elevation`, by one of three gridders:
//   NearestNeighbourGridder  nearest sample, then a 3x3 mean (the paper's choice)
//   MinimumCurvatureGridder  Briggs (1974): minimise the squared curvature
//   TensionSplineGridder     Smith & Wessel (1990): (1 - T) L^2 z - T L z = 0
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/grid.hpp"
#include "cmdhub/shape.hpp"

namespace cmd::terrain {

struct Samples {
    std::vector<double> x, y, z;
    std::size_t size() const { return x.size(); }
    void push(double px, double py, double pz) { x.push_back(px); y.push_back(py); z.push_back(pz); }
};

// Labelled contours (attribute `z`; nodes' z where the attribute is null and
// every node has the same z) densified so that consecutive samples are at most
// `spacing` apart, plus the points with z (node z, else attribute `z`).
// Either layer may be null.
Samples collect_elevation_samples(const ShapeLayer* contours, const ShapeLayer* points, double spacing);

struct Extent {
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    bool empty() const { return !(xmax > xmin && ymax > ymin); }
};
Extent extent_of(const Samples&);
Extent extent_of(const ShapeLayer&);
// The grid of cells `spacing` square that covers `e` (at least one cell each way).
// Throws OptionError for spacing <= 0 or an empty extent.
GridSpec grid_spec_for(const Extent& e, double spacing);

enum class GridMethod { Nearest, MinimumCurvature, Tension };
GridMethod grid_method_from_string(const std::string&);  // "nearest"|"mincurv"|"tension"; throws OptionError
const char* to_string(GridMethod);

struct GridOptions {
    GridMethod method = GridMethod::Tension;
    // Tension factor T in [0, 1] (grid units, as GMT's surface -T). For
    // `tension` with edges_only, T acts at the edges only; inside, T = 0.
    double tension = 0.35;
    bool tension_edges_only = false;
    // Weight of a sample against the smoothness terms (least squares, grid
    // units). 10 lets the surface pass within mm of consistent samples while
    // the lattice noise of traced contours is smoothed (100 was less accurate
    // on the benchmark sheet: 0.022 against 0.005 m RMS) and CG converges faster.
    double sample_weight = 10.0;
};

// What the spline solve did, per level of the coarse-to-fine ladder (coarsest
// first): for the benchmark, the report and the progress line.
struct GridSolveStats {
    struct Level {
        std::size_t nx = 0, ny = 0;
        std::string solver;       // "cholesky" or the preconditioned CG used
        std::size_t iterations = 0;
        double residual = 0;      // final |b - A z| / |b|
        double system_seconds = 0, seconds = 0;  // building the normal equations; solving them
    };
    std::vector<Level> levels;
    nlohmann::json to_json() const;
};

class NearestNeighbourGridder {
public:
    GridLayer grid(const Samples& s, const GridSpec& spec) const;
};

// Briggs (1974) minimum curvature. We minimise the discrete thin-plate energy
// sum(z_xx^2 + 2 z_xy^2 + z_yy^2) (its Euler-Lagrange equation inside is
// Briggs' L^2 z = 0, and its natural boundary conditions are his z_nn = 0 ones)
// plus sample_weight^2 sum (bilinear z at sample - z_k)^2, as one sparse SPD
// system solved by sparse Cholesky (Eigen SimplicialLDLT).
class MinimumCurvatureGridder {
public:
    explicit MinimumCurvatureGridder(double sample_weight = 10.0) : w_(sample_weight) {}
    GridLayer grid(const Samples& s, const GridSpec& spec, GridSolveStats* stats = nullptr) const;
private:
    double w_;
};

// Smith & Wessel (1990) continuous curvature splines in tension: minimise
// (1 - T) thin-plate energy + T sum(z_x^2 + z_y^2), whose Euler-Lagrange
// equation is (1 - T) L^2 z - T L z = 0. With edges_only, T is applied
// through their boundary condition (1 - T) z_nn + T z_n = 0 on the edges and
// is 0 inside.
class TensionSplineGridder {
public:
    TensionSplineGridder(double tension, bool edges_only = false, double sample_weight = 10.0);
    GridLayer grid(const Samples& s, const GridSpec& spec, GridSolveStats* stats = nullptr) const;
private:
    double t_;
    bool edges_only_;
    double w_;
};

// Dispatch on options.method. The layer is named "elevation", units m.
// Throws InputError when there are no samples (or fewer than 3 for the
// spline methods, which need a plane's worth of data).
// A solve of more than a second shows a progress line on stderr (level,
// iterations, residual). `stats`, when given, receives the per-level figures.
GridLayer grid_elevation(const Samples& s, const GridSpec& spec, const GridOptions& options,
                         GridSolveStats* stats = nullptr);

// Error of a grid against a known terrain, at cell centres: over the whole
// grid, and inside the convex hull of the samples.
struct GridError {
    double rms_all = 0, max_all = 0;
    double rms_hull = 0, max_hull = 0;
    std::size_t cells_all = 0, cells_hull = 0;
    nlohmann::json to_json() const;
};
GridError grid_error(const GridLayer& g, const std::function<double(double, double)>& truth,
                     const Samples& s);

// Cells whose centre lies inside the convex hull of the samples (1) or not (0).
std::vector<unsigned char> convex_hull_mask(const Samples& s, const GridSpec& spec);

}  // namespace cmd::terrain
