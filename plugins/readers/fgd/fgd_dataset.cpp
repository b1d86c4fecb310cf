// FGD -> CMD: projection (PROJ through cmd::CrsTransform), mosaic and
// resampling of the DEM tiles, building outlines and coastlines.
#include "fgd_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace cmd::fgd {

namespace es = cmd::elevation_source;

std::pair<int, float> classify(PointType t, float z, double sea_level) {
    const bool has = !is_no_value(z);
    switch (t) {
        case PointType::Ground:
        case PointType::Surface:
        case PointType::Other: return has ? std::pair{es::Data, z} : std::pair{es::NoData, kNoValue};
        case PointType::Sea: return {es::WaterLevel, has ? z : float(sea_level)};
        case PointType::InlandWater: return has ? std::pair{es::WaterLevel, z} : std::pair{es::NoData, kNoValue};
        case PointType::SeaBed:
        case PointType::InlandBed: return has ? std::pair{es::Bathymetry, z} : std::pair{es::NoData, kNoValue};
        case PointType::NoData: break;
    }
    return {es::NoData, kNoValue};
}

double nominal_spacing(const std::string& type) {
    // "1mメッシュ", "5mメッシュ（標高）", "10mメッシュ（火山標高）", ...
    std::size_t i = 0;
    while (i < type.size() && std::isdigit(static_cast<unsigned char>(type[i]))) ++i;
    if (i == 0 || i >= type.size() || type[i] != 'm') return 0;
    return std::stod(type.substr(0, i));
}

namespace {

// Tiles of one resolution whose points lie on one lattice, mosaicked into
// one raster in latitude/longitude (row 0 the northern one).
struct Mosaic {
    int epsg = 0;
    double dlat = 0, dlon = 0, lat_n = 0, lon_w = 0, lat_s = 0, lon_e = 0;
    std::size_t mx = 0, my = 0;
    std::vector<float> z;
    std::vector<std::uint8_t> code;
    std::vector<const DemTile*> tiles;
    std::size_t tile_points = 0;
};

bool near_integer(double v) { return std::abs(v - std::round(v)) < 1e-3; }

struct Transforms {
    int target;
    std::map<int, std::unique_ptr<CrsTransform>> by_source;
    const CrsTransform& to_target(int epsg) {
        auto& t = by_source[epsg];
        if (!t) t = std::make_unique<CrsTransform>(epsg, target);
        return *t;
    }
};

}  // namespace

Result to_dataset(const std::vector<File>& files, const Options& o) {
    if (o.crs_epsg <= 0) throw OptionError("fgd: no target CRS");
    Result res;
    Dataset& ds = res.data;
    ds.meta.crs_epsg = o.crs_epsg;
    Transforms tr{o.crs_epsg, {}};
    auto& J = res.report;
    std::vector<std::string> notes;
    const auto note = [&](const std::string& n) {
        if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
    };

    // --- DEM tiles ---------------------------------------------------------
    struct TileRef {
        const DemTile* t;
        const File* f;
        int epsg;
    };
    std::vector<TileRef> tiles;
    J["tiles"] = nlohmann::json::array();
    std::size_t type_total[kPointTypes] = {};
    for (const auto& f : files)
        for (const auto& t : f.dems) {
            const SrsInfo si = srs_info(t.srs, f.path + ": line " + std::to_string(t.line) + ": DEM " + t.mesh);
            if (!si.note.empty()) note("fgd: " + f.path + " is " + si.note);
            tiles.push_back({&t, &f, si.epsg});
            std::size_t counts[kPointTypes] = {};
            for (auto k : t.type_of) ++counts[int(k)];
            nlohmann::json types = nlohmann::json::object();
            for (int k = 0; k < kPointTypes; ++k)
                if (counts[k]) types[point_type_name(PointType(k))] = counts[k], type_total[k] += counts[k];
            J["tiles"].push_back({{"file", f.path}, {"mesh", t.mesh}, {"type", t.type}, {"srs", t.srs},
                                  {"nx", t.nx}, {"ny", t.ny}, {"start", {t.start_x, t.start_y}},
                                  {"tuples", t.tuples}, {"points", types},
                                  {"envelope", {t.lat0, t.lon0, t.lat1, t.lon1}}});
        }
    // Finest first: where tiles of several resolutions overlap, the finest with data wins.
    std::stable_sort(tiles.begin(), tiles.end(), [](const TileRef& a, const TileRef& b) {
        return a.t->dlat() * a.t->dlon() < b.t->dlat() * b.t->dlon() * (1 - 1e-9);
    });
    std::vector<Mosaic> mosaics;
    for (const auto& r : tiles) {
        const DemTile& t = *r.t;
        Mosaic* m = nullptr;
        for (auto& g : mosaics) {
            if (g.epsg != r.epsg || std::abs(g.dlat - t.dlat()) > 1e-9 * g.dlat || std::abs(g.dlon - t.dlon()) > 1e-9 * g.dlon)
                continue;
            if (!near_integer((t.lon0 - g.lon_w) / g.dlon) || !near_integer((t.lat1 - g.lat_n) / g.dlat)) continue;
            // Keep the mosaic dense: its box may hold at most 4 times the points of its tiles.
            const double w = std::max(g.lon_e, t.lon1) - std::min(g.lon_w, t.lon0);
            const double h = std::max(g.lat_n, t.lat1) - std::min(g.lat_s, t.lat0);
            if (w / g.dlon * h / g.dlat > 4.0 * double(g.tile_points + t.nx * t.ny) + 1) continue;
            m = &g;
            break;
        }
        if (!m) {
            mosaics.emplace_back();
            m = &mosaics.back();
            m->epsg = r.epsg;
            m->dlat = t.dlat();
            m->dlon = t.dlon();
            m->lat_n = t.lat1, m->lat_s = t.lat0, m->lon_w = t.lon0, m->lon_e = t.lon1;
        }
        m->lat_n = std::max(m->lat_n, t.lat1), m->lat_s = std::min(m->lat_s, t.lat0);
        m->lon_w = std::min(m->lon_w, t.lon0), m->lon_e = std::max(m->lon_e, t.lon1);
        m->tiles.push_back(&t);
        m->tile_points += t.nx * t.ny;
    }
    std::size_t duplicate_points = 0;
    for (auto& m : mosaics) {
        m.mx = std::size_t(std::llround((m.lon_e - m.lon_w) / m.dlon));
        m.my = std::size_t(std::llround((m.lat_n - m.lat_s) / m.dlat));
        m.z.assign(m.mx * m.my, kNoValue);
        m.code.assign(m.mx * m.my, std::uint8_t(es::NoData));
        for (const DemTile* t : m.tiles) {
            const auto c0 = std::size_t(std::llround((t->lon0 - m.lon_w) / m.dlon));
            const auto r0 = std::size_t(std::llround((m.lat_n - t->lat1) / m.dlat));
            for (std::size_t row = 0; row < t->ny; ++row)
                for (std::size_t col = 0; col < t->nx; ++col) {
                    const std::size_t k = row * t->nx + col;
                    const auto [c, v] = classify(t->type_of[k], t->z[k], o.sea_level);
                    const std::size_t q = (r0 + row) * m.mx + c0 + col;
                    if (c == es::NoData) continue;
                    if (m.code[q] != es::NoData) {  // a mesh given twice: the first keeps it
                        ++duplicate_points;
                        continue;
                    }
                    m.code[q] = std::uint8_t(c);
                    m.z[q] = v;
                }
        }
    }

    if (!mosaics.empty()) {
        // The target grid: the projected outline of the tiles' latitude/longitude
        // box, sampled along its edges; `inside` the rectangle within it (the
        // edges' innermost points), `box` the rectangle around it.
        double lat0 = INFINITY, lat1 = -INFINITY, lon0 = INFINITY, lon1 = -INFINITY;
        for (const auto& r : tiles)
            lat0 = std::min(lat0, r.t->lat0), lat1 = std::max(lat1, r.t->lat1), lon0 = std::min(lon0, r.t->lon0),
            lon1 = std::max(lon1, r.t->lon1);
        const int k = 64;
        std::vector<double> xs, ys;  // west, east, south, north edges, k + 1 points each
        for (const double lon : {lon0, lon1})
            for (int s = 0; s <= k; ++s) xs.push_back(lon), ys.push_back(lat0 + (lat1 - lat0) * s / k);
        for (const double lat : {lat0, lat1})
            for (int s = 0; s <= k; ++s) xs.push_back(lon0 + (lon1 - lon0) * s / k), ys.push_back(lat);
        tr.to_target(tiles.front().epsg).forward(xs, ys);
        double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
        double in_x0 = -INFINITY, in_x1 = INFINITY, in_y0 = -INFINITY, in_y1 = INFINITY;
        for (std::size_t q = 0; q < xs.size(); ++q) {
            if (std::isnan(xs[q]))
                throw InputError(tiles.front().f->path + ": DEM " + tiles.front().t->mesh + " cannot be projected to EPSG:" +
                                 std::to_string(o.crs_epsg));
            xmin = std::min(xmin, xs[q]), xmax = std::max(xmax, xs[q]);
            ymin = std::min(ymin, ys[q]), ymax = std::max(ymax, ys[q]);
            const std::size_t edge = q / std::size_t(k + 1);
            if (edge == 0) in_x0 = std::max(in_x0, xs[q]);
            if (edge == 1) in_x1 = std::min(in_x1, xs[q]);
            if (edge == 2) in_y0 = std::max(in_y0, ys[q]);
            if (edge == 3) in_y1 = std::min(in_y1, ys[q]);
        }
        double spacing = o.grid_spacing;
        if (!(spacing > 0)) spacing = nominal_spacing(tiles.front().t->type);
        if (!(spacing > 0))  // unknown type: the finest tile's cell size, rounded to a metre
            spacing = std::max(1.0, std::round(tiles.front().t->dlat() * 111320.0));
        GridSpec spec;
        if (o.extent) {
            const auto& e = *o.extent;
            spec = aligned_grid_spec(e[0], e[1], e[2], e[3], spacing, false);
        } else {
            try {
                spec = o.extent_box ? aligned_grid_spec(xmin, ymin, xmax, ymax, spacing, false)
                                    : aligned_grid_spec(in_x0, in_y0, in_x1, in_y1, spacing, true);
            } catch (const InputError&) {
                throw OptionError("fgd: option grid-spacing: " + to_text(spacing) + " m is larger than the DEM (" +
                                  to_fixed(xmax - xmin, 0) + " x " + to_fixed(ymax - ymin, 0) + " m)");
            }
        }
        if (spec.size() > 400'000'000) throw OptionError("fgd: the grid would have " + with_commas(spec.size()) + " cells; give a larger grid-spacing or an extent");
        GridLayer elev("elevation", spec, kNoValue), code(es::kLayer, spec, float(es::NoData));
        elev.nodata = kNoValue;
        elev.units = "m";
        code.units = "1";
        // Every cell centre in each source CRS (usually one).
        std::map<int, std::pair<std::vector<double>, std::vector<double>>> geo;
        for (const auto& m : mosaics) {
            if (geo.count(m.epsg)) continue;
            auto& [lon, lat] = geo[m.epsg];
            lon.resize(spec.size());
            lat.resize(spec.size());
            for (std::size_t j = 0; j < spec.ny; ++j)
                for (std::size_t i = 0; i < spec.nx; ++i) lon[j * spec.nx + i] = spec.xc(i), lat[j * spec.nx + i] = spec.yc(j);
            tr.to_target(m.epsg).inverse(lon, lat);
        }
        std::size_t by_code[5] = {};
        for (std::size_t k = 0; k < spec.size(); ++k) {
            for (const auto& m : mosaics) {
                const auto& [lon, lat] = geo[m.epsg];
                if (std::isnan(lon[k])) continue;
                const double fx = (lon[k] - m.lon_w) / m.dlon, fy = (m.lat_n - lat[k]) / m.dlat;
                if (!(fx >= 0 && fy >= 0 && fx < double(m.mx) && fy < double(m.my))) continue;
                const std::size_t cx = std::size_t(fx), cy = std::size_t(fy);
                const int c = m.code[cy * m.mx + cx];
                if (c == es::NoData) continue;
                float v = m.z[cy * m.mx + cx];
                if (o.resampling == Resampling::Bilinear) {
                    const auto z = bilinear_renormalised(
                        fx, fy, long(m.mx), long(m.my),
                        [&](long i, long j) { return m.code[std::size_t(j) * m.mx + std::size_t(i)] != es::NoData; },
                        [&](long i, long j) { return m.z[std::size_t(j) * m.mx + std::size_t(i)]; });
                    if (z) v = float(*z);
                }
                elev.values[k] = v;
                code.values[k] = float(c);
                break;
            }
            ++by_code[int(code.values[k])];
        }
        nlohmann::json cells = nlohmann::json::object();
        for (int c = 0; c < 5; ++c) cells[es::name(c)] = by_code[c];
        J["grid"] = {{"nx", spec.nx}, {"ny", spec.ny}, {"spacing", spacing}, {"x0", spec.x0}, {"y0", spec.y0},
                     {"resampling", o.resampling == Resampling::Bilinear ? "bilinear" : "nearest"},
                     {"cells", cells}, {"mosaics", mosaics.size()}, {"duplicate_points", duplicate_points},
                     {"projected_box", {xmin, ymin, xmax, ymax}}, {"projected_inside", {in_x0, in_y0, in_x1, in_y1}},
                     {"extent", o.extent ? "option" : o.extent_box ? "box" : "inside"}};
        std::string types;
        for (int k = 0; k < kPointTypes; ++k)
            if (type_total[k]) types += std::string(types.empty() ? "" : ", ") + point_type_name(PointType(k)) + " " + with_commas(type_total[k]);
        res.lines.push_back("fgd: " + std::to_string(tiles.size()) + " DEM tile(s) (" + tiles.front().t->type +
                            (tiles.size() == 1 ? ", mesh " + tiles.front().t->mesh : std::string()) + "): " + types);
        res.lines.push_back("fgd: elevation grid " + std::to_string(spec.nx) + " x " + std::to_string(spec.ny) + " at " +
                            to_text(spacing) + " m (" + J["grid"]["resampling"].get<std::string>() + ") in " +
                            crs_name(o.crs_epsg) + ": " + with_commas(by_code[es::Data]) + " cells from data, " +
                            with_commas(by_code[es::WaterLevel]) + " water level, " + with_commas(by_code[es::Bathymetry]) +
                            " bed, " + with_commas(by_code[es::NoData]) + " no data");
        if (duplicate_points)
            res.lines.push_back("fgd: warning: " + with_commas(duplicate_points) +
                                " DEM points given by more than one tile; the first file's kept");
        ds.grids["elevation"] = std::move(elev);
        ds.grids[es::kLayer] = std::move(code);
    }

    // --- Building outlines and coastlines ------------------------------------
    std::map<std::string, std::size_t> by_type;
    std::size_t n_buildings = 0, n_coast = 0;
    for (const auto& f : files)
        for (const auto& feat : f.features) {
            const std::string where = f.path + ": line " + std::to_string(feat.line) + ": " + feat.element + " " + feat.fid;
            if (feat.srs.empty()) throw InputError(where + ": no srsName on its geometry");
            const SrsInfo si = srs_info(feat.srs, where);
            if (!si.note.empty()) note("fgd: " + f.path + " is " + si.note);
            const CrsTransform& t = tr.to_target(si.epsg);
            cmd::Feature out;
            for (std::size_t r = 0; r < feat.rings.size(); ++r) {
                std::vector<double> xs, ys;
                for (const auto& [lat, lon] : feat.rings[r]) xs.push_back(lon), ys.push_back(lat);
                t.forward(xs, ys);
                Ring ring;
                for (std::size_t q = 0; q < xs.size(); ++q) {
                    if (std::isnan(xs[q])) throw InputError(where + ": cannot be projected to EPSG:" + std::to_string(o.crs_epsg));
                    ring.push_back({xs[q], ys[q]});
                }
                out.parts.push_back(std::move(ring));
            }
            out.attributes["fid"] = feat.fid;
            out.attributes["gml_id"] = feat.gml_id;
            out.attributes["source_file"] = f.path;
            if (feat.org_gi_level >= 0) out.attributes["org_gi_level"] = std::int64_t(feat.org_gi_level);
            if (!feat.dev_date.empty()) out.attributes["dev_date"] = feat.dev_date;
            if (!feat.name.empty()) out.attributes["name"] = feat.name;
            out.attributes["gsi_type"] = feat.type;
            if (feat.element == "BldA") {
                // Outer ring counter-clockwise, holes clockwise (as the DM reader).
                for (std::size_t r = 0; r < out.parts.size(); ++r) {
                    const bool ccw = signed_area(out.parts[r]) > 0;
                    if (ccw == feat.hole[r]) std::reverse(out.parts[r].begin(), out.parts[r].end());
                }
                // Exterior first, then the holes.
                std::stable_partition(out.parts.begin(), out.parts.end(), [](const Ring& r) { return signed_area(r) > 0; });
                static const std::map<std::string, std::string> kinds = {{"普通建物", "ordinary"},
                                                                           {"堅ろう建物", "solid"},
                                                                           {"普通無壁舎", "shed_ordinary"},
                                                                           {"堅ろう無壁舎", "shed_solid"}};
                auto k = kinds.find(feat.type);
                if (k != kinds.end()) out.attributes["type"] = k->second;
                else out.attributes["type"] = std::monostate{};
                out.attributes["height"] = std::monostate{};  // GSI outlines carry no heights
                out.attributes["floors"] = std::monostate{};
                out.attributes["building_id"] = std::int64_t(++n_buildings);
                out.cls = "building";
                ++by_type[feat.type];
                ds.shape("buildings", GeometryType::Polygon).features.push_back(std::move(out));
            } else {
                out.cls = "coastline";
                ++n_coast;
                ds.shape("coastline", GeometryType::Polyline).features.push_back(std::move(out));
            }
        }
    if (n_buildings || n_coast) {
        std::string types;
        for (const auto& [k, n] : by_type) types += (types.empty() ? "" : ", ") + k + " " + std::to_string(n);
        res.lines.push_back("fgd: " + with_commas(n_buildings) + " building outline(s)" +
                            (types.empty() ? "" : " (" + types + ")") + " without heights, " + with_commas(n_coast) +
                            " coastline(s)");
    }
    J["buildings"] = {{"features", n_buildings}, {"by_type", by_type}};
    J["coastlines"] = n_coast;
    std::map<std::string, std::size_t> skipped;
    for (const auto& f : files)
        for (const auto& [k, n] : f.skipped) skipped[k] += n;
    J["skipped_elements"] = skipped;
    if (!skipped.empty()) {
        std::string s;
        for (const auto& [k, n] : skipped) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(n);
        res.lines.push_back("fgd: not read: " + s);
    }

    // Building grids on the DEM's cells (the core's gridder; zero without buildings).
    if (ds.grids.count("elevation")) {
        nlohmann::json bg;
        add_building_grids(ds, o.buildings, &bg);
        J["building_grids"] = bg;
    }
    J["notes"] = notes;
    for (const auto& n : notes) res.lines.push_back(n);
    return res;
}

}  // namespace cmd::fgd
