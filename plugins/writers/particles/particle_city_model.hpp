#pragma once
// The particle city model (SPEC 9, paper 2.(1)b): boundary particles from the
// elevation and building grids, fluid particles in user-given regions.
// Everything here works on one ModelGrid: the grids resampled to the particle
// spacing d0, so that grid point (i, j) is a particle column.
//
// Heights are surfaces (particle schema 2, cmd_schema/particle-file.md): the
// solid of column c is the prism |x - x_c| <= d0/2, |y - y_c| <= d0/2,
// z <= Z_c = z + h, so its top boundary particle stands d0/2 below Z_c; a
// fluid region's surface S is the water surface, its top particle d0/2
// below S. Each particle stands for a d0 cube centred on it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cmdhub/dataset.hpp"
#include "cmdhub/grid.hpp"
#include "cmdhub/particle_file.hpp"

namespace cmd::particles {

// A rectangle in x-y, metres.
struct Extent {
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    std::string text() const;
};

// The lattice the particles sit on. Simple cubic (SC, the paper's): columns d0
// apart, layers d0 apart, each particle the d0 cube centred on it. Body-
// centred cubic (bcc, issue 16 item 2: SC is linearly unstable at
// h = 1.2 d0 with the cubic spline, bcc is stable): the conventional cube
// side a = 2^(1/3) d0, so that each particle still stands for d0^3 and its
// mass rho0 d0^3 is unchanged; the ModelGrid's cells are a/2 wide, columns
// stand at the cells with (i - i0) and (j - j0) both even (A columns) or both
// odd (B columns), so A columns form a square grid of spacing a and B the
// same grid offset by (a/2, a/2); particles in a column are a apart, B a/2
// above or below A. Solid below a surface Z: A at Z - a/4 - k a, B at
// Z - 3a/4 - k a; fluid above it: B at Z + a/4 + k a, A at Z + 3a/4 + k a, so
// that a flat surface has particle layers a/2 apart, the surface half a layer
// from each side, and walls on cell faces the same horizontally.
enum class Lattice { SC, BCC };
// "sc" or "bcc"; throws OptionError naming `option` otherwise.
Lattice parse_lattice(const std::string& text, const std::string& option);
const char* lattice_name(Lattice l);
// The bcc cube side a = 2^(1/3) d0.
double bcc_cube_side(double d0);

// Codes of the grid layer `elevation_source` (cmd_schema/layers.md): where
// each cell's elevation comes from.
enum ElevationSource : std::uint8_t {
    kSourceNoData = 0,        // no data: an error inside the model, like nodata
    kSourceData = 1,          // from data
    kSourceExtrapolated = 2,  // extrapolated beyond the data
    kSourceWaterLevel = 3,    // sea or water whose level is known but not its depth
    kSourceBathymetry = 4,    // bathymetry
};

// The ground elevation z, building height h and building id on the d0
// lattice. Index k = j * nx + i, column centre (spec.xc(i), spec.yc(j)).
// Columns [i0, i1) x [j0, j1) are the model extent; outside them, walls
// (add_side_walls).
struct ModelGrid {
    GridSpec spec;                       // dx = dy = d0
    std::vector<double> z;               // ground elevation, m
    std::vector<double> h;               // building height, m (0: no building)
    std::vector<std::int32_t> building;  // building id, 0 where none (all 0 without a building_id grid)
    std::vector<std::uint8_t> source;    // elevation_source codes; empty without that grid
    bool resampled = false;              // false when the input grids were used as they are
    std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    Lattice lattice = Lattice::SC;       // SC: cells of d0; bcc: cells of a/2 (above)

    // Whether cell (i, j) holds a particle column: SC every cell, bcc the
    // cells with i - i0 and j - j0 both even (A) or both odd (B).
    bool is_column(std::size_t i, std::size_t j) const {
        return lattice == Lattice::SC || ((i + i0 + j + j0) % 2 == 0);
    }
    // bcc: a B column (i - i0 odd); false for A columns and SC.
    bool is_b(std::size_t i) const { return lattice == Lattice::BCC && ((i + i0) % 2 == 1); }

    std::size_t size() const { return spec.size(); }
    bool in_extent(std::size_t i, std::size_t j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
    // Z = z + h, the solid surface of the column (SPEC 9's Z).
    double top(std::size_t k) const { return z[k] + h[k]; }
    // The top of the solid beyond the model's edge next to edge column k:
    // outside the model the edge columns' ground continues outwards, and
    // their buildings do not, so that a building cut by the extent gets a
    // wall on the cut side like on any other (issue 15 item 3: it was an open
    // shell there, and water could enter it).
    double beyond(std::size_t k) const { return z[k]; }
};

// Builds the ModelGrid from the dataset's `elevation`, `building_height` and
// (optional) `building_id` and `elevation_source` grids over `extent`
// (default: the elevation grid). Cells are copied when the input already lies on the d0 lattice;
// otherwise elevation is interpolated bilinearly between cell centres and
// building height and id are taken from the nearest cell (heights must not
// be smeared across a wall; the source codes likewise). Throws InputError for
// a missing grid, nodata or NaN inside the extent, a negative height, an
// elevation_source of code 0 (no data) or not a code, or an extent the grids
// do not cover; OptionError for a bad d0 or extent.
// `cell` is the ModelGrid's cell size: d0 for SC, a/2 for bcc
// (lattice_cell); `lattice` is stored in the grid.
ModelGrid make_model_grid(const Dataset& data, double cell, const std::optional<Extent>& extent,
                          Lattice lattice = Lattice::SC);
// The ModelGrid cell of a lattice of particle spacing d0: d0 (SC), a/2 (bcc).
double lattice_cell(Lattice l, double d0);

// Side walls (beyond the paper): `thickness` columns of ground at `top`
// added outside the extent on each of `sides` (any of x- x+ y- y+, space- or
// comma-separated; corners where two walled sides meet are wall too), so
// that the walls' inner faces are the extent's edges: a tank drawn as the
// extent holds exactly that much water. The boundary particles then close
// those sides of the model up to `top` and the water stays in (a tank, a
// reservoir, a strip cut out of a town). Returns the sides in a canonical
// order ("x- y- y+"). Throws OptionError naming `option` for an unknown side.
std::string add_side_walls(ModelGrid& g, const std::string& sides, double top, int thickness,
                           const std::string& option);

// Resampling of one layer onto `target` (exposed for tests).
enum class Resampling { Bilinear, Nearest };
std::vector<double> resample(const GridLayer& layer, const GridSpec& target, Resampling how);

// Boundary particles, paper 2.(1)b with the surface convention: for each
// grid point (i, j),
//   X = (x_i, y_j, Z_ij - (a + 1/2) d0),  a = 0 .. A_ij,
//   A_ij = floor((Z_ij - min_N Z) / d0 + 1/2) + (n0 - 1),
// N the (2 n0 + 1)^2 neighbourhood of (i, j), where columns beyond the model's
// edge have the top ModelGrid::beyond gives. Every particle gets its normal
// (boundary_normal below). On the bcc lattice the same rule with the layer
// spacing a for d0 and N the (4 n0 + 1)^2 cells of a/2 (n0 a either side),
// in the columns only: Z - a/4 - k a (A) or Z - 3a/4 - k a (B),
// k = 0 .. floor((Z - min_N Z) / a + 1/2) + (n0 - 1).
class BoundaryParticleSampler {
public:
    BoundaryParticleSampler(double d0, int n0, Lattice lattice = Lattice::SC);

    // min over the clipped (2 r + 1)^2 neighbourhood of every point; separable
    // (row minima, then column minima of those), O(size * (2 r + 1)).
    static std::vector<double> neighbourhood_min(const std::vector<double>& Z, std::size_t nx,
                                                 std::size_t ny, int r);
    // A_ij + 1 particles per column. Throws InputError if a column would need
    // an absurd number of particles (a height error in the data).
    std::vector<std::uint32_t> column_counts(const ModelGrid& g) const;
    // Appends the boundary particles (kind 1, ids from next_id, group = the
    // building id for particles of a building column above its ground
    // surface (z_p > z: the cube they stand for is mostly in the building),
    // 0 = ground) with their normals. Returns the number added. `progress`,
    // when given, is told the particles made so far, now and then.
    std::size_t sample(const ModelGrid& g, const std::vector<std::uint32_t>& counts, ParticleData& out,
                       std::uint64_t& next_id, const std::function<void(std::size_t)>& progress = {}) const;

    double d0() const { return d0_; }
    int n0() const { return n0_; }

private:
    double d0_;
    int n0_;
    Lattice lattice_;
    double layer_;  // spacing of a column's particles: d0 (SC), a (bcc)
    int radius_;    // neighbourhood radius in cells: n0 (SC), 2 n0 (bcc)
};

// The normal of boundary particles (issue 16, for the modified dynamic
// boundary condition of English et al. 2022): the vector from a boundary
// particle to the nearest point of the fluid side of the solid surface, so
// that its ghost node, position + 2 normal, is its mirror image through the
// surface. The solid is the union of the column prisms (the convention
// above), continued beyond the model's edge by ModelGrid::beyond; the fluid
// side is everything above the columns' tops. Candidates are the column's own
// top and every column lower than it (the rest cannot be nearer); where
// several points are equally near (within 1e-6 d0: the top particle of a wall
// or a step, a thin wall), the vector with the largest z component wins, then
// the smallest x, then the smallest y component, so that the choice does not
// depend on rounding. Computes the normals of the particles of column (i, j)
// at heights zp[0..n) into nx, ny, nz.
void boundary_normals(const ModelGrid& g, std::size_t i, std::size_t j, const double* zp, std::size_t n,
                      double* nx, double* ny, double* nz);

// A body of water given by the user (SPEC 9 "Fluid"): a box in x-y, x in
// [xmin, xmax), y in [ymin, ymax), and its water surface, either one
// elevation (Form::Surface) or a depth above the ground elevation z of each
// column (Form::Depth).
struct FluidRegion {
    enum class Form { Surface, Depth };
    Form form = Form::Surface;
    Extent box;
    double value = 0;   // surface elevation or depth, m
    std::string text;   // the option as given, for messages

    // "xmin,ymin,xmax,ymax,value"; throws OptionError naming `option`.
    static FluidRegion parse(const std::string& text, Form form, const std::string& option);
    // Water surface over column k.
    double surface(const ModelGrid& g, std::size_t k) const {
        return form == Form::Surface ? value : g.z[k] + value;
    }
};

// Fluid particles on the d0 lattice: in each column whose centre lies in a
// region, at S - (m + 1/2) d0 (m = 0, 1, ...) for every level whose centre is
// at least clearance * d0 above the column's solid surface Z = z + h, where S
// is the region's water surface. So the top particle stands d0/2 below the
// water surface and, with the default clearance of 1/2, the lowest d0/2 above
// the ground or roof where the depth S - Z is a whole number of d0, and
// between d0/2 and 3 d0/2 above it where it is not: the depth made is the
// asked one rounded down to whole layers (clearance 0: to the nearest). No
// fluid is ever inside a building and (clearance >= 0, columns d0 apart) none
// is within d0/2 of a boundary particle. A column in several regions belongs
// to the first.
//
// On the bcc lattice the fluid is laid from the solid surface up, so that it
// continues the boundary's lattice (above): half-layers of a/2 at
// Z + (n + 1/2) a/2, n = 0, 1, ..., n even in B columns, odd in A columns,
// kept while the half-layer's centre is at least clearance * a/2 below the
// water surface S (clearance 1/2: depths rounded down to whole half-layers,
// 0: to the nearest). Each cell of a/2 in a region counts for the area and
// the asked volume; the particles stand in its columns (half the cells).
class FluidParticleSampler {
public:
    FluidParticleSampler(double d0, double clearance_d0, Lattice lattice = Lattice::SC);

    // Which region owns each column and how many particles it gets there.
    // What a region asked and what it made (issue 20 item 1), over its open
    // columns: those it owns where its water surface S is above the solid
    // surface Z (the water the user asked for is there; a column belongs to
    // the first region that is open over it).
    struct RegionFigures {
        std::size_t columns = 0;           // column centres of the model in the box
        std::size_t open_columns = 0;
        double surface_min = INFINITY, surface_max = -INFINITY;  // S asked, m
        double depth_asked_min = INFINITY, depth_asked_max = -INFINITY;  // S - Z, m
        std::uint32_t layers_min = 0, layers_max = 0;  // layers per open column (bcc: half-layers of a/2)
        double volume_asked = 0;           // sum (S - Z) d0^2, m^3
        double largest_difference = 0;     // made - asked depth (layers d0 - (S - Z)) largest in magnitude, m
        Extent made_box;                   // faces of the box's columns: the box as the lattice makes it
    };
    struct Columns {
        std::vector<std::uint16_t> region;  // 0: none, r + 1: regions[r]
        std::vector<std::uint32_t> count;   // fluid particles in the column
        std::vector<std::size_t> per_region;
        std::vector<RegionFigures> figures;  // per region
        std::size_t total = 0;
    };
    // Throws OptionError for a region that holds no column centre of the
    // model or makes no particle (its surface is below every column's top
    // plus the clearance): such a region is a mistake in the command.
    Columns columns(const ModelGrid& g, const std::vector<FluidRegion>& regions) const;
    // Appends fluid particles (kind 0, group = region number 1, 2, ...; normal
    // zero); `progress` as for the boundary.
    std::size_t sample(const ModelGrid& g, const std::vector<FluidRegion>& regions, const Columns& c,
                       ParticleData& out, std::uint64_t& next_id,
                       const std::function<void(std::size_t)>& progress = {}) const;

    double clearance() const { return clearance_; }
    // The thickness of one layer of `layers` above: d0 (SC), a/2 (bcc).
    double layer() const { return layer_; }

private:
    double d0_;
    double clearance_;  // metres
    Lattice lattice_;
    double layer_;
};

}  // namespace cmd::particles
