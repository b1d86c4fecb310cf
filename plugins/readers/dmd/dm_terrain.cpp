// Issue 4 in the DM reader: inference, elevation grid and building grids.
#include "dm_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace cmd::dm {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SheetRect {
    double x0, y0, x1, y1;
};

std::vector<SheetRect> sheet_rects(const std::vector<File>& files) {
    std::vector<SheetRect> r;
    for (const auto& f : files)
        for (const auto& s : f.sheets) {
            const auto& h = s.header;
            // x = east from Y, y = north from X (record (b) corners, as dm_dataset.cpp).
            r.push_back({double(h.sw_y) + h.frac_y, double(h.sw_x) + h.frac_x, double(h.ne_y) + h.frac_y,
                         double(h.ne_x) + h.frac_x});
        }
    return r;
}

// Per feature of `contours`, the true z (NaN unknown): dmgen truth by (sheet,
// record) of the feature's first element, else the z stored in the sheet.
std::vector<double> contour_truth(const ShapeLayer& contours, const ShapeLayer* stored,
                                  const std::vector<nlohmann::json>& truths, std::size_t* from_file,
                                  std::size_t* from_sheet) {
    std::map<std::pair<std::string, std::int64_t>, double> by_sheet_record;
    for (const auto& t : truths) {
        const std::string sheet = t.at("sheet").at("id").get<std::string>();
        for (const auto& c : t.at("contours"))
            by_sheet_record[{sheet, c.at("record").get<std::int64_t>()}] = c.at("z").get<double>();
    }
    std::map<std::pair<std::string, std::int64_t>, double> by_file_record;
    if (stored)
        for (const auto& f : stored->features) {
            const auto z = f.get_real("z");
            const auto file = f.get_text("source_file");
            const auto rec = f.get_int("record");
            if (z && file && rec) by_file_record[{*file, *rec}] = *z;
        }
    std::vector<double> truth(contours.features.size(), kNaN);
    for (std::size_t k = 0; k < contours.features.size(); ++k) {
        const Feature& f = contours.features[k];
        const auto rec = f.get_int("record");
        if (!rec) continue;
        if (const auto sh = f.get_text("sheet")) {
            if (auto it = by_sheet_record.find({*sh, *rec}); it != by_sheet_record.end()) {
                truth[k] = it->second;
                ++*from_file;
                continue;
            }
        }
        if (const auto file = f.get_text("source_file")) {
            if (auto it = by_file_record.find({*file, *rec}); it != by_file_record.end()) {
                truth[k] = it->second;
                ++*from_sheet;
            }
        }
    }
    return truth;
}

}  // namespace

double map_level_contour_interval(int level) {
    switch (level) {
        case 500: return 1.0;
        case 1000: return 1.0;
        case 2500: return 2.0;
        case 5000: return 5.0;
        case 10000: return 10.0;
        default: return 0.0;
    }
}

std::function<double(double, double)> dmgen_terrain(const nlohmann::json& truth) {
    // dmgen.py, class Terrain: z = z0 + sx (x - x_ref) + sy (y - y_ref) + sum A exp(-r^2 / (2 s^2)),
    // each hill cut off beyond r^2 = 50 s^2 as there.
    const auto& t = truth.at("terrain");
    const double z0 = t.at("z0").get<double>(), sx = t.at("slope_east").get<double>(),
                 sy = t.at("slope_north").get<double>(), xr = t.at("x_ref").get<double>(),
                 yr = t.at("y_ref").get<double>();
    struct Hill {
        double hx, hy, a, s;
    };
    std::vector<Hill> hills;
    for (const auto& h : t.at("hills"))
        hills.push_back({h.at("hx").get<double>(), h.at("hy").get<double>(), h.at("A").get<double>(),
                         h.at("s").get<double>()});
    return [=](double x, double y) {
        const double u = x - xr, v = y - yr;
        double z = z0 + sx * u + sy * v;
        for (const auto& h : hills) {
            const double d2 = (u - h.hx) * (u - h.hx) + (v - h.hy) * (v - h.hy);
            if (d2 < 50 * h.s * h.s) z += h.a * std::exp(-d2 / (2 * h.s * h.s));
        }
        return z;
    };
}

TerrainResult apply_terrain(Dataset& ds, const std::vector<File>& files, const MapOptions& mo,
                            const TerrainOptions& o) {
    TerrainResult res;
    const bool have_truth_files = !o.truths.empty();
    for (std::size_t k = 1; k < o.truths.size(); ++k)
        if (o.truths[k].at("terrain") != o.truths[0].at("terrain"))
            throw OptionError("dmd: option truth: " + o.truth_paths[k] + " describes another terrain than " +
                              o.truth_paths[0]);
    ShapeLayer* contours = ds.shapes.count("contours") ? &ds.shapes["contours"] : nullptr;
    const ShapeLayer* points = ds.shapes.count("elevation_points") ? &ds.shapes.at("elevation_points") : nullptr;

    // ---- Contour elevation inference (SPEC 6).
    if (o.inference != "none" && contours) {
        terrain::InferenceOptions io;
        io.mode = terrain::inference_mode_from_string(o.inference);
        io.dz = o.dz;
        std::set<double> level_dz;
        for (const auto& f : files)
            for (const auto& s : f.sheets) level_dz.insert(map_level_contour_interval(s.header.map_level));
        // Sheets of different levels imply no single interval: estimate or ask.
        if (level_dz.size() == 1 && *level_dz.begin() > 0) io.map_level_dz = *level_dz.begin();
        // The truth: dmgen files, and the stored z when --dmd.ignore-contour-z hides it.
        std::vector<double> truth;
        std::size_t from_file = 0, from_sheet = 0;
        std::string truth_source;
        if (have_truth_files || mo.ignore_contour_z) {
            Dataset stored;
            if (mo.ignore_contour_z) {
                MapOptions keep = mo;
                keep.ignore_contour_z = false;
                MapStats st;
                stored = to_dataset(files, keep, st);
            }
            const ShapeLayer* sl = stored.shapes.count("contours") ? &stored.shapes.at("contours") : nullptr;
            truth = contour_truth(*contours, sl, o.truths, &from_file, &from_sheet);
            truth_source = from_file && from_sheet ? "dmgen truth and stored z"
                           : from_file            ? "dmgen truth"
                           : from_sheet           ? "stored z (--dmd.ignore-contour-z)"
                                                  : "none matched";
        }
        terrain::InferenceResult r;
        try {
            r = terrain::infer_contour_elevations(*contours, points, io, truth.empty() ? nullptr : &truth);
        } catch (const InputError& e) {
            // The core names no reader's options: say which one gives the interval.
            throw InputError(std::string(e.what()) + (io.dz ? "" : " (--dmd.dz)"));
        }
        res.inference = r.to_json();
        res.inference["mode"] = o.inference;
        if (!truth.empty()) {
            res.inference["truth_source"] = truth_source;
            res.inference["truth_contours"] = from_file + from_sheet;
        }
        std::string line = "dmd: " + r.summary() + " (" + o.inference + ", " + std::to_string(r.iterations) +
                           " passes, " + to_fixed(r.seconds, 3) + " s)";
        if (!truth.empty()) line += "; truth: " + truth_source;
        res.lines.push_back(line);
    } else {
        res.inference = {{"mode", o.inference}, {"ran", false}};
        if (o.inference != "none") res.lines.push_back("dmd: contour inference: no contours");
    }

    // ---- Grids (SPEC 7, 8).
    if (!(o.grid_spacing > 0)) {
        res.grid = {{"made", false}, {"reason", "grid-spacing none"}};
        return res;
    }
    terrain::Extent ext;
    if (o.extent) {
        ext = *o.extent;
    } else {
        const auto rects = sheet_rects(files);
        if (rects.empty()) throw InputError("dmd: no sheet to take the grid extent from");
        ext = {rects[0].x0, rects[0].y0, rects[0].x1, rects[0].y1};
        for (const auto& r : rects) {
            ext.xmin = std::min(ext.xmin, r.x0);
            ext.ymin = std::min(ext.ymin, r.y0);
            ext.xmax = std::max(ext.xmax, r.x1);
            ext.ymax = std::max(ext.ymax, r.y1);
        }
    }
    // Refuse before allocating: three float grids and a sparse solve per cell.
    const double cells = std::ceil((ext.xmax - ext.xmin) / o.grid_spacing) * std::ceil((ext.ymax - ext.ymin) / o.grid_spacing);
    if (cells > 1e8) {
        std::ostringstream m;
        m << "dmd: option grid-spacing: " << o.grid_spacing << " m over " << (ext.xmax - ext.xmin) << " x "
          << (ext.ymax - ext.ymin) << " m gives " << cells << " cells (more than 10^8); give a larger spacing or "
          << "a smaller --dmd.extent";
        throw OptionError(m.str());
    }
    const GridSpec spec = terrain::grid_spec_for(ext, o.grid_spacing);
    Stopwatch tg;
    auto samples = terrain::collect_elevation_samples(contours, points, o.grid_spacing);
    // Issue 18 item 7: the coastline. Land marks for its sea side: the
    // samples so far and the building vertices.
    const ShapeLayer* coast = nullptr;
    for (const char* name : {"code_5106", "code_5106_polyline"})
        if (ds.shapes.count(name) && !ds.shapes.at(name).features.empty()) {
            coast = &ds.shapes.at(name);
            break;
        }
    if (!o.coastline) coast = nullptr;
    terrain::Samples land = samples;
    std::size_t coast_samples = 0;
    if (coast) {
        if (ds.shapes.count("buildings"))
            for (const auto& f : ds.shapes.at("buildings").features)
                for (const auto& part : f.parts)
                    for (const auto& nd : part) land.push(nd.x, nd.y, 0);
        const auto cs = terrain::coastline_samples(*coast, o.grid_spacing, o.still_water_level);
        for (std::size_t k = 0; k < cs.size(); ++k) samples.push(cs.x[k], cs.y[k], cs.z[k]);
        coast_samples = cs.size();
    }
    terrain::GridOptions go;
    go.method = terrain::grid_method_from_string(o.grid_method);
    go.tension = o.tension;
    go.tension_edges_only = o.tension_edges_only;
    res.grid = {{"method", o.grid_method},
                {"spacing", o.grid_spacing},
                {"extent", {ext.xmin, ext.ymin, ext.xmax, ext.ymax}},
                {"nx", spec.nx},
                {"ny", spec.ny},
                {"samples", samples.size()}};
    if (go.method == terrain::GridMethod::Tension) {
        res.grid["tension"] = o.tension;
        res.grid["tension_edges_only"] = o.tension_edges_only;
    }
    const std::size_t need = go.method == terrain::GridMethod::Nearest ? 1 : 3;
    // The coastline alone (all at one level) says nothing of the land: it does not count.
    const std::size_t relief_samples = samples.size() - coast_samples;
    if (relief_samples < need) {
        res.grid["made"] = false;
        res.grid["reason"] = "too few samples with z";
        res.lines.push_back("dmd: warning: no elevation grid: " + std::to_string(relief_samples) +
                            " sample(s) with z (labelled contours and points); " + o.grid_method + " needs " +
                            std::to_string(need));
    } else {
        terrain::GridSolveStats stats;
        GridLayer elevation = terrain::grid_elevation(samples, spec, go, &stats);
        // The sea side of the coastline: the still-water level, marked sea
        // (elevation_source 3), never an extrapolated sea floor.
        std::vector<unsigned char> sea;
        std::size_t sea_cells = 0;
        if (coast) {
            std::size_t regions_sea = 0, regions = 0;
            sea = terrain::sea_mask(*coast, land, spec, &regions_sea, &regions);
            for (std::size_t c = 0; c < sea.size(); ++c)
                if (sea[c]) {
                    elevation.values[c] = float(o.still_water_level);
                    ++sea_cells;
                }
            res.grid["coastline"] = {{"layer", coast->name},
                                     {"elements", coast->features.size()},
                                     {"samples", coast_samples},
                                     {"still_water_level", o.still_water_level},
                                     {"regions", regions},
                                     {"sea_regions", regions_sea},
                                     {"sea_cells", sea_cells}};
        }
        GridLayer source =
            terrain::elevation_source_grid(samples, spec, coast ? &sea : nullptr, o.extrapolation_distance);
        const auto counts = terrain::count_sources(source);
        res.grid["sources"] = {{"from_data", counts.from_data},
                               {"extrapolated", counts.extrapolated},
                               {"sea", counts.sea},
                               {"extrapolation_distance", o.extrapolation_distance}};
        res.grid["levels"] = stats.to_json();
        ds.grids["elevation"] = std::move(elevation);
        const double secs = tg.seconds();
        res.grid["made"] = true;
        res.grid["seconds"] = secs;
        std::ostringstream l;
        l << "dmd: elevation grid " << spec.nx << " x " << spec.ny << " at " << o.grid_spacing << " m, "
          << o.grid_method;
        if (go.method == terrain::GridMethod::Tension)
            l << " T " << o.tension << (o.tension_edges_only ? " (edges only)" : "");
        l << ", " << samples.size() << " samples, " << to_fixed(secs, 3) << " s";
        if (have_truth_files) {
            const auto truth_fn = dmgen_terrain(o.truths[0]);
            const auto e = terrain::grid_error(ds.grids["elevation"], truth_fn, samples);
            res.grid["error"] = e.to_json();
            l << "; error vs the analytic terrain: RMS " << to_fixed(e.rms_hull, 3) << " m, max "
              << to_fixed(e.max_hull, 3) << " m inside the samples' hull; RMS " << to_fixed(e.rms_all, 3)
              << " m, max " << to_fixed(e.max_all, 3) << " m over the grid";
            // Where the ground is above and below the truth's still-water level.
            double max_land = 0, max_sea = 0;
            std::size_t land_cells = 0, sea_truth = 0, sea_marked = 0, land_marked_sea = 0;
            const auto& g = ds.grids["elevation"];
            for (std::size_t j = 0; j < spec.ny; ++j)
                for (std::size_t i = 0; i < spec.nx; ++i) {
                    const double t = truth_fn(spec.xc(i), spec.yc(j)), d = std::abs(g.at(i, j) - t);
                    const bool marked = !sea.empty() && sea[j * spec.nx + i];
                    if (t < o.still_water_level) {
                        ++sea_truth;
                        max_sea = std::max(max_sea, d);
                        sea_marked += marked;
                    } else {
                        ++land_cells;
                        max_land = std::max(max_land, d);
                        land_marked_sea += marked;
                    }
                }
            res.grid["error"]["land"] = {{"cells", land_cells}, {"max", max_land}, {"marked_sea", land_marked_sea}};
            res.grid["error"]["sea"] = {{"cells", sea_truth}, {"max", max_sea}, {"marked_sea", sea_marked}};
        }
        res.lines.push_back(l.str());
        std::ostringstream ls;
        ls << "dmd: elevation source: " << counts.from_data << " cells from data, " << counts.extrapolated
           << " extrapolated (no sample within 2 cells, nor on both sides within " << o.extrapolation_distance
           << " m)";
        if (coast)
            ls << ", " << counts.sea << " sea at the still-water level " << o.still_water_level
               << " m (coastline " << coast->name << ", " << coast->features.size() << " elements; no depth)";
        else if (o.coastline)
            ls << "; no coastline (code 5106) on the sheets";
        res.lines.push_back(ls.str());
        ds.grids["elevation_source"] = std::move(source);
    }

    // Building grids: zero where there are no buildings, so that every
    // writer needing them (particles) gets them.
    Stopwatch tb;
    ShapeLayer none;
    none.name = "buildings";
    none.geometry = GeometryType::Polygon;
    const ShapeLayer& bl = ds.shapes.count("buildings") ? ds.shapes.at("buildings") : none;
    auto bg = terrain::grid_buildings(bl, spec, o.buildings);
    res.buildings = bg.to_json();
    res.buildings["seconds"] = tb.seconds();
    std::ostringstream l;
    l << "dmd: building grid: " << bg.drawn << " of " << bg.buildings << " buildings drawn (" << bg.skipped_sheds
      << " sheds skipped), " << bg.cells << " cells; height from data " << bg.from_height << ", floors "
      << bg.from_floors << ", type table " << bg.from_type;
    if (have_truth_files) {
        // Cells whose centre is inside a true footprint (within the truth sheets):
        // how many hold the truth's height (floors x floor height in dmgen).
        std::vector<SheetRect> trects;
        std::map<std::int64_t, const nlohmann::json*> byid;
        for (const auto& t : o.truths) {
            const auto& s = t.at("sheet");
            trects.push_back({s.at("west").get<double>(), s.at("south").get<double>(), s.at("east").get<double>(),
                              s.at("north").get<double>()});
            for (const auto& b : t.at("buildings")) byid.emplace(b.at("id").get<std::int64_t>(), &b);
        }
        std::size_t cells = 0, right = 0;
        double maxerr = 0;
        for (const auto& [id, b] : byid) {
            Ring ring;
            for (const auto& p : b->at("ring")) ring.push_back(Node{p.at(0).get<double>(), p.at(1).get<double>()});
            ring.push_back(ring.front());
            const std::string type = b->at("type").get<std::string>();
            const double want = (type.rfind("shed_", 0) == 0 && o.buildings.sheds == terrain::ShedMode::Skip)
                                    ? 0.0
                                    : b->at("height").get<double>();
            double bx0 = ring[0].x, bx1 = bx0, by0 = ring[0].y, by1 = by0;
            for (const auto& n : ring) {
                bx0 = std::min(bx0, n.x); bx1 = std::max(bx1, n.x);
                by0 = std::min(by0, n.y); by1 = std::max(by1, n.y);
            }
            const auto i0 = std::max<long>(0, long(std::floor((bx0 - spec.x0) / spec.dx)));
            const auto i1 = std::min<long>(long(spec.nx) - 1, long(std::ceil((bx1 - spec.x0) / spec.dx)));
            const auto j0 = std::max<long>(0, long(std::floor((by0 - spec.y0) / spec.dy)));
            const auto j1 = std::min<long>(long(spec.ny) - 1, long(std::ceil((by1 - spec.y0) / spec.dy)));
            for (long j = j0; j <= j1; ++j)
                for (long i = i0; i <= i1; ++i) {
                    const double x = spec.xc(std::size_t(i)), y = spec.yc(std::size_t(j));
                    const bool in_sheet = std::any_of(trects.begin(), trects.end(), [&](const SheetRect& r) {
                        return x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1;
                    });
                    if (!in_sheet || !contains({ring}, x, y)) continue;
                    ++cells;
                    const double got = bg.height.at(std::size_t(i), std::size_t(j));
                    maxerr = std::max(maxerr, std::abs(got - want));
                    if (std::abs(got - want) < 1e-3) ++right;
                }
        }
        res.buildings["truth"] = {{"cells", cells}, {"cells_with_truth_height", right}, {"max_error", maxerr}};
        l << "; vs truth: " << right << " of " << cells << " footprint cells at the true height (max error "
          << to_fixed(maxerr, 2) << " m)";
    }
    ds.grids["building_height"] = std::move(bg.height);
    ds.grids["building_id"] = std::move(bg.id);
    res.lines.push_back(l.str());
    return res;
}

}  // namespace cmd::dm
