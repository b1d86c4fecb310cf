// The `particles` writer: a Dataset with elevation and building grids in, a
// particle city model (SPEC 9, paper 2.(1)b) out, as the core's HDF5 particle
// file with its XDMF sidecar.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/text.hpp"
#include "particle_city_model.hpp"
#include "transect.hpp"

namespace cmd::particles {
namespace {

// The summary's lengths and volumes, on the core's formatting (cmdhub/text.hpp).

constexpr std::size_t kMaxParticles = 1000000000;  // 10^9: about 60 GB with the write buffer

// Lengths in the summary to a tenth of d0 (d0 = 1 m: 0.1 m; 0.02 m: 1 mm).
int length_digits(double d0) { return std::clamp(static_cast<int>(std::ceil(-std::log10(d0))) + 1, 1, 6); }
// v to about 4 significant digits (volumes from a tank to a city).
std::string significant(double v) {
    const double a = std::abs(v);
    const int d = a > 0 ? std::clamp(3 - static_cast<int>(std::floor(std::log10(a))), 0, 9) : 0;
    return to_fixed(v, d);
}
std::string range(double lo, double hi, int digits, const std::string& unit) {
    if (to_fixed(lo, digits) == to_fixed(hi, digits)) return to_fixed(lo, digits) + unit;
    return to_fixed(lo, digits) + " .. " + to_fixed(hi, digits) + unit;
}

}  // namespace

class ParticlesWriter : public Writer {
public:
    void declare_options(OptionSet& o) override {
        o.add("d0", "particle spacing d0, m; not given: the elevation grid's cell size", d0_);
        o.add("n0", "boundary thickness in particle layers (paper: 2)", n0_, 2);
        o.add("extent", "xmin,ymin,xmax,ymax of the model, m; not given: the whole elevation grid", extent_);
        o.add("transect",
              "x0,y0,x1,y1: a 2D x-z model along the line from (x0, y0) to (x1, y1) of the elevation grid instead of "
              "the 3D model (x = distance along the line, y = 0; run it with sph.dimensions = 2); fluid boxes stay in "
              "map coordinates; also writes OUTPUT's .transect.cmd.h5, the line's ground for the solver's hazard.grid",
              transect_);
        o.add_repeatable("fluid-box",
                         "xmin,ymin,xmax,ymax,surface_z: water up to elevation surface_z over the box",
                         fluid_boxes_);
        o.add_repeatable("fluid-depth",
                         "xmin,ymin,xmax,ymax,depth: water `depth` m above the ground elevation over the box",
                         fluid_depths_);
        o.add("lattice",
              "bcc: body-centred cubic, cube side 2^(1/3) d0 (particle volume d0^3), stable at h = 1.2 d0 (issue 16); "
              "sc: simple cubic d0 apart, the paper's (linearly unstable at h = 1.2 d0: water at rest moves); "
              "not given: bcc in 3D, sc for a transect",
              lattice_);
        o.add("fluid-clearance",
              "sc: the lowest fluid particle's centre at least this far above the ground or roof surface, in units of "
              "d0; bcc: the highest fluid half-layer's centre at least this far below the water surface, in units of "
              "a/2 (>= 0; 0.5: depths rounded down to whole layers, 0: to the nearest); not given: 0.5 (sc), 0 (bcc)",
              clearance_);
        o.add("walls",
              "close these sides of the model (any of x- x+ y- y+) with walls n0 columns thick up to wall-top, "
              "standing outside the extent (their inner faces on its edges), so that water stays in; beyond the paper",
              walls_, "");
        o.add("wall-top",
              "elevation of the walls' top, m; not given: the highest water surface of the fluid regions plus 2 d0",
              wall_top_);
    }

private:
    void do_write(const Dataset& data, const std::filesystem::path& output, Context& ctx) override {
        Stopwatch clock;
        if (n0_ < 1 || n0_ > 1000)
            throw OptionError("particles.n0: the boundary thickness must be 1 .. 1000 layers, not " + std::to_string(n0_));
        if (d0_ && !(*d0_ > 0)) throw OptionError("particles.d0: must be positive, not " + to_text(*d0_));
        double d0 = d0_.value_or(0.0);
        if (!d0_) {
            // Default: the particle lattice is the elevation grid itself.
            auto it = data.grids.find("elevation");
            if (it != data.grids.end()) {
                const GridSpec& s = it->second.spec;
                if (std::abs(s.dx - s.dy) > 1e-9 * s.dx)
                    throw OptionError("particles.d0: not given, and the elevation grid's cells are not square (" +
                                      to_fixed(s.dx, 6) + " x " + to_fixed(s.dy, 6) + " m); give --particles.d0");
                d0 = s.dx;
            }
        }
        std::optional<Extent> extent;
        if (extent_) {
            if (extent_->size() != 4)
                throw OptionError("particles.extent: needs four numbers xmin,ymin,xmax,ymax, got " +
                                  std::to_string(extent_->size()));
            extent = Extent{(*extent_)[0], (*extent_)[1], (*extent_)[2], (*extent_)[3]};
        }
        std::optional<Transect> transect;
        if (transect_) {
            if (extent_) throw OptionError("particles.transect: give either particles.transect or particles.extent");
            transect = Transect::parse(*transect_, "particles.transect");
        }
        const Lattice lattice = lattice_ ? parse_lattice(*lattice_, "particles.lattice")
                                         : transect ? Lattice::SC : Lattice::BCC;
        if (transect && lattice != Lattice::SC)
            throw OptionError("particles.lattice: a transect is a 2D model on the simple cubic (sc) lattice");
        // The ModelGrid's cell: d0 (sc), a/2 (bcc); bcc layers are a apart.
        const double cell = lattice_cell(lattice, d0);
        const double layer = lattice == Lattice::SC ? d0 : bcc_cube_side(d0);
        std::vector<FluidRegion> regions;
        for (const auto& t : fluid_boxes_)
            regions.push_back(FluidRegion::parse(t, FluidRegion::Form::Surface, "particles.fluid-box"));
        for (const auto& t : fluid_depths_)
            regions.push_back(FluidRegion::parse(t, FluidRegion::Form::Depth, "particles.fluid-depth"));

        // Every check on options and data happens before anything is written.
        // A transect: one row of columns along the line, and the fluid boxes
        // as intervals of it (transect.hpp).
        ModelGrid grid = transect ? make_transect_grid(data, d0, *transect)
                                  : make_model_grid(data, cell, extent, lattice);  // throws for a missing grid or bad d0
        if (transect) regions = transect_regions(regions, *transect, d0);
        // The extent as asked and as made (whole d0 columns from its south-west corner).
        const GridSpec& es = data.grids.at("elevation").spec;
        const Extent asked = transect ? Extent{0, grid.spec.y0, transect->length(), grid.spec.y1()}
                                      : extent.value_or(Extent{es.x0, es.y0, es.x1(), es.y1()});
        const Extent made{grid.spec.x0, grid.spec.y0, grid.spec.x1(), grid.spec.y1()};
        std::string walls;
        double wall_top = wall_top_.value_or(0.0);
        if (!walls_.empty()) {
            if (transect && walls_.find('y') != std::string::npos)
                throw OptionError("particles.walls: a transect has the sides x- and x+ only (its ends), not '" +
                                  walls_ + "'");
            if (!wall_top_) {
                if (regions.empty())
                    throw OptionError("particles.walls: give particles.wall-top (there is no fluid region to "
                                      "take it from)");
                wall_top = -INFINITY;
                double zmax = -INFINITY;
                for (double z : grid.z) zmax = std::max(zmax, z);
                for (const auto& r : regions)
                    wall_top = std::max(wall_top, r.form == FluidRegion::Form::Surface ? r.value : zmax + r.value);
                wall_top += 2 * d0;
                if (lattice == Lattice::BCC) {
                    // A whole number of cube sides above the lowest ground, so
                    // that the walls' lattice continues the water's there.
                    double zmin = INFINITY;
                    for (double z : grid.z) zmin = std::min(zmin, z);
                    wall_top = zmin + std::ceil((wall_top - zmin) / layer - 1e-9) * layer;
                }
            }
            // n0 layers thick: n0 cells (sc), 2 n0 cells of a/2 (bcc).
            walls = add_side_walls(grid, walls_, wall_top, lattice == Lattice::SC ? n0_ : 2 * n0_, "particles.walls");
        }
        // The extent's columns in the (possibly walled) grid.
        const Extent inner{grid.spec.x0 + static_cast<double>(grid.i0) * cell, grid.spec.y0 + static_cast<double>(grid.j0) * cell,
                           grid.spec.x0 + static_cast<double>(grid.i1) * cell, grid.spec.y0 + static_cast<double>(grid.j1) * cell};
        BoundaryParticleSampler boundary(d0, n0_, lattice);
        FluidParticleSampler fluid(d0, clearance_.value_or(lattice == Lattice::SC ? 0.5 : 0.0), lattice);
        const std::vector<std::uint32_t> bcount = boundary.column_counts(grid);
        const FluidParticleSampler::Columns fcols = fluid.columns(grid, regions);
        std::size_t n_boundary = 0;
        for (auto c : bcount) n_boundary += c;
        const std::size_t n = n_boundary + fcols.total;
        // 37 bytes a particle plus the position buffer of the write: stop
        // before an allocation the machine cannot make.
        if (n > kMaxParticles)
            throw InputError("the model would have " + with_commas(n) + " particles (" + with_commas(n_boundary) +
                             " boundary, " + with_commas(fcols.total) + " fluid), more than " +
                             with_commas(kMaxParticles) + ": check the heights in the grids, d0 and the fluid regions");

        // Exact sizes first: one allocation per field, no solver fields.
        ParticleData p;
        p.x.reserve(n);
        p.y.reserve(n);
        p.z.reserve(n);
        p.kind.reserve(n);
        p.id.reserve(n);
        p.group.reserve(n);
        p.normal_x.reserve(n);
        p.normal_y.reserve(n);
        p.normal_z.reserve(n);
        std::uint64_t next_id = 0;
        // Progress on a large model (the core's: nothing for short work, a bar
        // with the share done on a terminal, plain lines otherwise): making
        // the particles is the first half, writing the file the second.
        Progress progress("particles", 2.0 * static_cast<double>(n));
        boundary.sample(grid, bcount, p, next_id, [&](std::size_t d) { progress.update(static_cast<double>(d)); });
        fluid.sample(grid, regions, fcols, p, next_id,
                     [&](std::size_t d) { progress.update(static_cast<double>(n_boundary + d)); });
        if (transect) transect_normals(grid, p);  // in the x-z plane, as in 3D
        const double t_model = clock.seconds();

        ParticleAttributes attr;
        attr.d0 = d0;
        attr.n0 = n0_;
        attr.smoothing_length = 1.2 * d0;  // paper 2.(2)a: h = 1.2 d0
        attr.lattice = lattice_name(lattice);
        attr.crs_epsg = transect ? 0 : data.meta.crs_epsg;  // a transect's x-z plane is not the map's
        const std::filesystem::path transect_grid =
            std::filesystem::path(output).replace_extension("").string() + ".transect.cmd.h5";
        if (transect) write_cmd_file(transect_grid_dataset(grid, *transect, data.meta.crs_epsg), transect_grid);
        write_particle_file(output, p, attr,
                            [&](double share) { progress.update(static_cast<double>(n) * (1.0 + share)); });
        progress.finish();
        const double t_total = clock.seconds();

        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        const std::vector<double>* axes[3] = {&p.x, &p.y, &p.z};
        for (int a = 0; a < 3; ++a)
            for (double v : *axes[a]) {
                lo[a] = std::min(lo[a], v);
                hi[a] = std::max(hi[a], v);
            }
        const std::size_t peak = peak_memory_bytes();

        nlohmann::json r;
        r["boundary"] = n_boundary;
        r["fluid"] = fcols.total;
        r["total"] = n;
        r["d0"] = d0;
        r["n0"] = n0_;
        r["lattice"] = lattice_name(lattice);
        r["cell"] = cell;
        r["smoothing_length"] = attr.smoothing_length;
        r["crs_epsg"] = attr.crs_epsg;
        r["fluid_clearance"] = fluid.clearance();
        r["extent"] = {{"xmin", inner.xmin}, {"ymin", inner.ymin}, {"xmax", inner.xmax}, {"ymax", inner.ymax},
                       {"columns_x", grid.i1 - grid.i0}, {"columns_y", grid.j1 - grid.j0}};
        if (transect)
            r["transect"] = {{"from", {transect->x0, transect->y0}}, {"to", {transect->x1, transect->y1}},
                             {"length", transect->length()}, {"columns", grid.i1 - grid.i0},
                             {"map_crs_epsg", data.meta.crs_epsg}, {"hazard_grid", transect_grid.string()},
                             {"dimensions", 2}};
        // Where the walls stand (issue 20 item 2): outside the extent, their
        // inner faces on its edges.
        std::string walls_line;
        if (!walls.empty()) {
            const double t = n0_ * layer;
            nlohmann::json faces = nlohmann::json::array();
            std::string where;
            std::istringstream in(walls);
            for (std::string side; in >> side;) {
                const bool x = side[0] == 'x', lo = side[1] == '-';
                const double face = x ? (lo ? inner.xmin : inner.xmax) : (lo ? inner.ymin : inner.ymax);
                const double outer = lo ? face - t : face + t;
                faces.push_back({{"side", side}, {"inner_face", face}, {"outer_face", outer}});
                where += (where.empty() ? "" : ", ") + side + " " + std::string(x ? "x" : "y") + " " +
                         to_fixed(std::min(face, outer), length_digits(d0)) + " .. " +
                         to_fixed(std::max(face, outer), length_digits(d0));
            }
            const int cells = lattice == Lattice::SC ? n0_ : 2 * n0_;
            r["walls"] = {{"sides", walls}, {"top", wall_top}, {"thickness_columns", cells}, {"thickness", t},
                          {"faces", faces}};
            walls_line = "particles: walls outside the extent, " + std::to_string(cells) +
                         (lattice == Lattice::SC ? " columns (" : " cells of a/2 (") +
                         to_fixed(t, length_digits(d0)) + " m) thick, top at z = " + to_fixed(wall_top, length_digits(d0)) +
                         " m: " + where + " m (inner faces on the extent's edges)";
        }
        // Lengths the d0 lattice rounded (issue 20 item 2): the extent, and
        // each fluid box as its columns make it (within the extent).
        nlohmann::json rounded = nlohmann::json::array();
        std::string rounded_text;
        auto compare = [&](const std::string& what, double a0, double a1, double m0, double m1) {
            if (std::abs(a0 - m0) <= 1e-6 * d0 && std::abs(a1 - m1) <= 1e-6 * d0) return;
            rounded.push_back({{"what", what}, {"asked", {a0, a1}}, {"made", {m0, m1}}});
            const int ldg = length_digits(d0);
            rounded_text += (rounded_text.empty() ? "" : "; ") + what + " " + to_fixed(a0, ldg) + " .. " + to_fixed(a1, ldg) +
                            " -> " + to_fixed(m0, ldg) + " .. " + to_fixed(m1, ldg) + " m";
        };
        compare("extent x", asked.xmin, asked.xmax, made.xmin, made.xmax);
        compare("extent y", asked.ymin, asked.ymax, made.ymin, made.ymax);
        for (std::size_t k = 0; k < regions.size(); ++k) {
            const Extent& b = regions[k].box;
            const Extent& m = fcols.figures[k].made_box;
            compare("fluid " + std::to_string(k + 1) + " box x", b.xmin, b.xmax, m.xmin, m.xmax);
            compare("fluid " + std::to_string(k + 1) + " box y", b.ymin, b.ymax, m.ymin, m.ymax);
        }
        r["rounded"] = rounded;
        // Particles on an invented ground (issue 18 item 7): columns of the
        // extent whose elevation was extrapolated beyond the data (code 2) or
        // is a water level with the depth unknown (code 3).
        std::vector<std::string> warnings;
        if (!grid.source.empty()) {
            std::size_t per_code[5] = {0, 0, 0, 0, 0}, wet[5] = {0, 0, 0, 0, 0}, all = 0;
            for (std::size_t j = grid.j0; j < grid.j1; ++j)
                for (std::size_t i = grid.i0; i < grid.i1; ++i) {
                    const std::size_t k = j * grid.spec.nx + i;
                    const std::uint8_t c = grid.source[k];
                    ++all;
                    ++per_code[c];
                    if (fcols.count[k] > 0) ++wet[c];
                }
            auto share = [&](std::size_t m) { return all ? 100.0 * static_cast<double>(m) / static_cast<double>(all) : 0.0; };
            nlohmann::json es = {{"columns", all}};
            const char* names[5] = {"no_data", "data", "extrapolated", "water_level_only", "bathymetry"};
            for (int c = 1; c <= 4; ++c)
                es[names[c]] = {{"code", c}, {"columns", per_code[c]}, {"share_percent", share(per_code[c])},
                                {"fluid_columns", wet[c]}};
            r["elevation_source"] = es;
            if (per_code[kSourceExtrapolated] + per_code[kSourceWaterLevel] > 0) {
                std::string what;
                auto part = [&](int c, const char* text) {
                    if (!per_code[c]) return;
                    what += (what.empty() ? "" : " and ") + with_commas(per_code[c]) + " (" + to_fixed(share(per_code[c]), 1) +
                            " %) on " + text + " (elevation_source " + std::to_string(c) + ", " +
                            with_commas(wet[c]) + " with fluid)";
                };
                part(kSourceExtrapolated, "elevation extrapolated beyond the data");
                part(kSourceWaterLevel, "sea or water whose level is known but not its depth");
                warnings.push_back("particles: warning: of the model's " + with_commas(all) + " columns, " + what +
                                   ": their boundary particles stand on an invented ground; check the model there, or "
                                   "give an extent without them or bathymetry");
            }
        }
        r["warnings"] = warnings;
        r["bounds"] = {{"xmin", lo[0]}, {"ymin", lo[1]}, {"zmin", lo[2]},
                       {"xmax", hi[0]}, {"ymax", hi[1]}, {"zmax", hi[2]}};
        r["grid"] = {{"nx", grid.spec.nx}, {"ny", grid.spec.ny}, {"x0", grid.spec.x0}, {"y0", grid.spec.y0},
                     {"resampled", grid.resampled}};
        // Per region: the water asked against the water made (issue 20 item 1).
        const int ld = length_digits(d0);
        const double area = cell * cell, cube = d0 * d0 * d0;
        nlohmann::json rj = nlohmann::json::array();
        std::vector<std::string> region_lines;
        for (std::size_t k = 0; k < regions.size(); ++k) {
            const FluidRegion& fr = regions[k];
            const auto& f = fcols.figures[k];
            const bool surface = fr.form == FluidRegion::Form::Surface;
            const double made = static_cast<double>(fcols.per_region[k]) * cube;
            const double dmade_min = f.layers_min * fluid.layer(), dmade_max = f.layers_max * fluid.layer();
            const double pct = f.volume_asked > 0 ? 100.0 * (made - f.volume_asked) / f.volume_asked : 0.0;
            rj.push_back({{"group", k + 1},
                          {"form", surface ? "surface" : "depth"},
                          {"box", fr.text},
                          {"asked", fr.value},
                          {"particles", fcols.per_region[k]},
                          {"columns", f.columns},
                          {"open_columns", f.open_columns},
                          {"open_area", static_cast<double>(f.open_columns) * area},
                          {"surface", {{"min", f.surface_min}, {"max", f.surface_max}}},
                          {"depth_asked", {{"min", f.depth_asked_min}, {"max", f.depth_asked_max}}},
                          {"depth_made", {{"min", dmade_min}, {"max", dmade_max}}},
                          {"layers", {{"min", f.layers_min}, {"max", f.layers_max}}},
                          {"largest_depth_difference", f.largest_difference},
                          {"volume_asked", f.volume_asked},
                          {"volume_made", made},
                          {"volume_difference", made - f.volume_asked},
                          {"volume_difference_percent", pct},
                          {"box_made", {{"xmin", f.made_box.xmin}, {"ymin", f.made_box.ymin},
                                        {"xmax", f.made_box.xmax}, {"ymax", f.made_box.ymax}}}});
            std::string line = "particles: fluid " + std::to_string(k + 1) + " (" +
                               (surface ? "fluid-box " : "fluid-depth ") + fr.text + "): water surface " +
                               range(f.surface_min, f.surface_max, ld, " m") + " over " +
                               with_commas(f.open_columns) + " columns (" +
                               significant(static_cast<double>(f.open_columns) * area) + " m2); depth asked " +
                               range(f.depth_asked_min, f.depth_asked_max, ld, " m") + ", made " +
                               range(dmade_min, dmade_max, ld, " m") + " (" +
                               range(f.layers_min, f.layers_max, 0, lattice == Lattice::SC ? " layers" : " half-layers") +
                               "); volume asked " +
                               significant(f.volume_asked) + " m3, made " + significant(made) + " m3 (" +
                               (pct >= 0 ? "+" : "") + to_fixed(pct, 2) + " %); largest depth difference " +
                               (f.largest_difference >= 0 ? "+" : "") + to_fixed(f.largest_difference, ld) + " m";
            region_lines.push_back(line);
        }
        r["fluid_regions"] = rj;
        r["peak_memory_bytes"] = peak;
        r["seconds_model"] = t_model;
        r["seconds"] = t_total;
        r["output"] = output.string();
        ctx.report.json["particles"] = r;

        ctx.report.say("particles: " + with_commas(n_boundary) + " boundary + " + with_commas(fcols.total) +
                       " fluid = " + with_commas(n) + " particles (d0 " + to_fixed(d0, 3) + " m, n0 " +
                       std::to_string(n0_) + ", " + std::to_string(grid.spec.nx) + " x " +
                       std::to_string(grid.spec.ny) + " columns" +
                       (lattice == Lattice::SC ? std::string()
                                               : std::string(" of a/2 = ") + to_fixed(cell, 3) +
                                                     " m, bcc lattice: cube side a = " + to_fixed(layer, 3) + " m") +
                       (grid.resampled ? ", resampled" : "") + ")");
        if (transect)
            ctx.report.say("particles: a 2D transect from (" + to_text(transect->x0, 10) + ", " +
                           to_text(transect->y0, 10) + ") to (" + to_text(transect->x1, 10) + ", " +
                           to_text(transect->y1, 10) + "), " + to_fixed(transect->length(), length_digits(d0)) + " m, " +
                           with_commas(grid.i1 - grid.i0) + " columns: x = distance along it, y = 0; run it with "
                           "sph.dimensions = 2 and hazard.grid = " + transect_grid.string());
        for (const auto& w : warnings) ctx.report.say(w);
        if (!walls_line.empty()) ctx.report.say(walls_line);
        if (!rounded_text.empty())
            ctx.report.say(std::string("particles: rounded to whole columns of ") + (lattice == Lattice::SC ? "d0" : "a/2") +
                           " = " + to_fixed(cell, length_digits(d0) + 1) + " m: " + rounded_text);
        for (const auto& line : region_lines) ctx.report.say(line);
        ctx.report.say("particles: bounds x " + to_fixed(lo[0], 2) + " .. " + to_fixed(hi[0], 2) + ", y " +
                       to_fixed(lo[1], 2) + " .. " + to_fixed(hi[1], 2) + ", z " + to_fixed(lo[2], 2) + " .. " +
                       to_fixed(hi[2], 2) + " m");
        ctx.report.say("particles: peak memory " + to_fixed(static_cast<double>(peak) / (1024.0 * 1024.0), 1) +
                       " MiB, " + to_fixed(t_total, 2) + " s");
    }

    std::optional<double> d0_;
    int n0_ = 2;
    std::optional<std::vector<double>> extent_, transect_;
    std::vector<std::string> fluid_boxes_, fluid_depths_;
    std::optional<std::string> lattice_;
    std::optional<double> clearance_;
    std::string walls_;
    std::optional<double> wall_top_;
};

}  // namespace cmd::particles

CMD_PLUGIN(cmd::particles::ParticlesWriter, cmd::PluginKind::Writer, "particles", "1.0",
           "particle city model for SPH (SPEC 9): boundary particles from the elevation and building grids, "
           "fluid regions; HDF5 + XDMF",
           {".h5"})
