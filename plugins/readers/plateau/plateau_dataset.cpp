// PLATEAU -> CMD: projection (PROJ through cmd::CrsTransform), building
// footprints and heights, TIN rasterisation, water bodies.
#include "plateau_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/terrain/building_grid.hpp"

namespace cmd::plateau {

namespace es = cmd::elevation_source;

namespace {

// Horizontal extent of a polygon in plan (lat/lon), for telling faces from walls.
double plan_area_deg2(const std::vector<Point3>& r) {
    double a = 0;
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) a += r[j].lon * r[i].lat - r[i].lon * r[j].lat;
    return std::abs(a) / 2;
}

}  // namespace

bool lod1_z_range(const Building& b, double& zmin, double& zmax) {
    zmin = INFINITY, zmax = -INFINITY;
    for (const auto& p : b.lod1_surfaces)
        for (const auto& q : p.exterior)
            if (std::isfinite(q.h)) zmin = std::min(zmin, q.h), zmax = std::max(zmax, q.h);
    return zmax >= zmin;
}

std::vector<const Polygon*> footprint_of(const Building& b, FootprintSource how, std::string* from) {
    std::vector<const Polygon*> out;
    const auto all = [&](const std::vector<Polygon>& v, const char* name) {
        for (const auto& p : v) out.push_back(&p);
        if (!out.empty()) *from = name;
        return !out.empty();
    };
    from->clear();
    if (how != FootprintSource::Lod1) {
        if (all(b.lod0_footprint, "lod0FootPrint") || all(b.lod0_roof_edge, "lod0RoofEdge")) return out;
        if (how == FootprintSource::Lod0) return out;
    }
    // The solid's bottom: the faces whose every corner lies at its lowest z
    // (within 1 cm) and that have an area in plan.
    double zmin, zmax;
    if (!lod1_z_range(b, zmin, zmax)) return out;
    for (const auto& p : b.lod1_surfaces) {
        bool bottom = p.exterior.size() >= 3;
        for (const auto& q : p.exterior) bottom = bottom && std::abs(q.h - zmin) <= 0.01;
        if (bottom && plan_area_deg2(p.exterior) > 1e-14) out.push_back(&p);
    }
    if (!out.empty()) *from = "lod1Solid";
    return out;
}

std::string water_layer_of(const WaterBody& w) {
    if (w.risk.find("Tsunami") != std::string::npos) return "tsunami_inundation";
    if (w.risk.find("RiverFlooding") != std::string::npos) return "river_flood_inundation";
    if (w.risk.find("HighTide") != std::string::npos) return "storm_surge_inundation";
    if (w.risk.find("InlandFlooding") != std::string::npos) return "inland_flood_inundation";
    return "water_bodies";
}

Result to_dataset(const std::vector<File>& files, const Options& o) {
    if (o.crs_epsg <= 0) throw OptionError("plateau: no target CRS");
    Result res;
    Dataset& ds = res.data;
    ds.meta.crs_epsg = o.crs_epsg;
    auto& J = res.report;
    std::map<int, std::unique_ptr<CrsTransform>> transforms;
    std::vector<std::string> notes;
    const auto transform_of = [&](const File& f) -> const CrsTransform& {
        int src = o.source_epsg;
        if (!src) {
            src = epsg_of_srs_name(f.srs_name);
            std::string low;
            for (char c : f.srs_name) low += char(std::tolower(static_cast<unsigned char>(c)));
            if (low.find("jgd2024") != std::string::npos) {
                src = 6668;
                const std::string n = "plateau: " + f.path + " is labelled JGD2024 (" + f.srs_name +
                                      "): its horizontal coordinates are JGD2011's, read as EPSG:6668";
                if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
            }
            if (!src)
                throw InputError(f.path + ": the CityModel's envelope names no EPSG CRS (srsName '" + f.srs_name +
                                 "'); give --plateau.source-crs");
        }
        const int h = horizontal_crs(src);
        if (!h) throw InputError(f.path + ": EPSG:" + std::to_string(src) + " (srsName '" + f.srs_name + "') is not a CRS PROJ knows");
        auto& t = transforms[h];
        if (!t) t = std::make_unique<CrsTransform>(h, o.crs_epsg);
        return *t;
    };
    const auto project = [&](const CrsTransform& t, const std::vector<Point3>& pts, const std::string& where) {
        std::vector<double> xs, ys;
        xs.reserve(pts.size());
        ys.reserve(pts.size());
        for (const auto& p : pts) xs.push_back(p.lon), ys.push_back(p.lat);
        t.forward(xs, ys);
        Ring r;
        r.reserve(pts.size());
        for (std::size_t k = 0; k < pts.size(); ++k) {
            if (std::isnan(xs[k])) throw InputError(where + ": cannot be projected to EPSG:" + std::to_string(o.crs_epsg));
            r.push_back({xs[k], ys[k], pts[k].h});
        }
        return r;
    };

    // --- Buildings -----------------------------------------------------------
    std::size_t n_buildings = 0, n_parts = 0, features = 0, no_footprint = 0, links = 0;
    std::map<std::string, std::size_t> height_from, footprint_from;
    for (const auto& f : files) {
        const CrsTransform* t = f.buildings.empty() ? nullptr : &transform_of(f);
        // Index of each Building record, for the parts' inherited attributes.
        std::map<std::string, const Building*> parent;
        for (const auto& b : f.buildings)
            if (!b.is_part) parent[b.gml_id] = &b, ++n_buildings;
            else ++n_parts;
        for (const auto& b : f.buildings) {
            links += b.unresolved_links;
            // A building split into parts is drawn by its parts when they have geometry.
            if (!b.is_part && b.parts > 0) {
                bool parts_have = false;
                for (const auto& q : f.buildings)
                    if (q.is_part && q.building_gml_id == b.gml_id &&
                        (!q.lod0_footprint.empty() || !q.lod0_roof_edge.empty() || !q.lod1_surfaces.empty()))
                        parts_have = true;
                if (parts_have) continue;
            }
            if (b.is_part) {
                const Building* p = parent[b.building_gml_id];
                if (p && (!p->lod0_footprint.empty() || !p->lod0_roof_edge.empty() || !p->lod1_surfaces.empty()))
                    continue;  // the Building itself has geometry: drawn once, by it
            }
            std::string from;
            const auto polys = footprint_of(b, o.footprint, &from);
            if (polys.empty()) {
                ++no_footprint;
                continue;
            }
            ++footprint_from[from];
            double zmin = NAN, zmax = NAN;
            const bool has_lod1 = lod1_z_range(b, zmin, zmax);
            AttributeValue height = std::monostate{};
            std::string hsrc;
            if (b.measured_height) {
                height = *b.measured_height;
                hsrc = "measured";
            } else if (has_lod1 && zmax - zmin > 0) {
                height = zmax - zmin;
                hsrc = "lod1";
            } else if (b.storeys_above && *b.storeys_above > 0) {
                height = double(*b.storeys_above) * o.storey_height;
                hsrc = "storeys";
            }
            ++height_from[hsrc.empty() ? "none" : hsrc];
            const Building* p = b.is_part ? parent[b.building_gml_id] : nullptr;
            const auto text_or_null = [](const std::string& s) -> AttributeValue {
                if (s.empty()) return std::monostate{};
                return s;
            };
            for (const Polygon* poly : polys) {
                Feature out;
                out.cls = "building";
                const std::string where = f.path + ": line " + std::to_string(b.line) + ": bldg " + b.gml_id;
                out.parts.push_back(project(*t, poly->exterior, where));
                for (const auto& h : poly->holes) out.parts.push_back(project(*t, h, where));
                // Outer ring counter-clockwise, holes clockwise.
                for (std::size_t r = 0; r < out.parts.size(); ++r)
                    if ((signed_area(out.parts[r]) > 0) != (r == 0)) std::reverse(out.parts[r].begin(), out.parts[r].end());
                auto& A = out.attributes;
                A["building_id"] = std::int64_t(++features);
                A["gml_id"] = b.gml_id;
                A["building_gml_id"] = b.building_gml_id;
                A["height"] = height;
                A["height_source"] = text_or_null(hsrc);
                A["measured_height"] = b.measured_height ? AttributeValue(*b.measured_height) : AttributeValue{};
                A["floors"] = b.storeys_above ? AttributeValue(std::int64_t(*b.storeys_above)) : AttributeValue{};
                A["floors_below"] = b.storeys_below ? AttributeValue(std::int64_t(*b.storeys_below)) : AttributeValue{};
                A["type"] = std::monostate{};  // the DM type table does not apply
                A["footprint"] = from;
                A["lod1_z_min"] = has_lod1 ? AttributeValue(zmin) : AttributeValue{};
                A["lod1_z_max"] = has_lod1 ? AttributeValue(zmax) : AttributeValue{};
                A["name"] = text_or_null(b.name.empty() && p ? p->name : b.name);
                A["usage"] = text_or_null(b.usage.empty() && p ? p->usage : b.usage);
                A["class"] = text_or_null(b.cls.empty() && p ? p->cls : b.cls);
                A["function"] = text_or_null(b.function.empty() && p ? p->function : b.function);
                A["year_of_construction"] = text_or_null(b.year_of_construction);
                A["source_file"] = f.path;
                for (const auto& [k, v] : b.attributes) A[k] = v;
                if (p)  // a part inherits its building's attributes it has not itself (uro:buildingID, ...)
                    for (const auto& [k, v] : p->attributes) A.emplace(k, v);
                ds.shape("buildings", GeometryType::Polygon).features.push_back(std::move(out));
            }
        }
    }
    if (auto it = ds.shapes.find("buildings"); it != ds.shapes.end()) {
        harmonize_attribute_types(it->second);
        // Every feature has every key (null where absent), so that writers see one schema.
        std::map<std::string, bool> keys;
        for (const auto& f : it->second.features)
            for (const auto& [k, v] : f.attributes) keys[k] = true;
        for (auto& f : it->second.features)
            for (const auto& [k, v] : keys) f.attributes.emplace(k, std::monostate{});
    }
    J["buildings"] = {{"buildings", n_buildings}, {"parts", n_parts}, {"features", features},
                      {"without_footprint", no_footprint}, {"height_from", height_from},
                      {"footprint_from", footprint_from}, {"unresolved_xlinks", links}};
    if (n_buildings) {
        std::string hs, fs_;
        for (const auto& [k, n] : height_from) hs += (hs.empty() ? "" : ", ") + k + " " + with_commas(n);
        for (const auto& [k, n] : footprint_from) fs_ += (fs_.empty() ? "" : ", ") + k + " " + with_commas(n);
        res.lines.push_back("plateau: " + with_commas(n_buildings) + " buildings (" + with_commas(n_parts) +
                            " parts) -> " + with_commas(features) + " footprints (" + fs_ + "); height: " + hs);
        if (no_footprint)
            res.lines.push_back("plateau: warning: " + with_commas(no_footprint) +
                                " buildings or parts without a LOD0 footprint or LOD1 solid were left out");
    }

    // --- Terrain: TIN relief -> elevation grid --------------------------------
    struct Tri {
        double x[3], y[3], z[3];
    };
    std::vector<Tri> tris;
    std::size_t n_reliefs = 0;
    for (const auto& f : files) {
        if (f.reliefs.empty()) continue;
        const CrsTransform& t = transform_of(f);
        for (const auto& r : f.reliefs) {
            ++n_reliefs;
            std::vector<Point3> pts;
            pts.reserve(r.triangles.size() * 3);
            for (const auto& tr : r.triangles) pts.insert(pts.end(), tr.p, tr.p + 3);
            const Ring xy = project(t, pts, f.path + ": line " + std::to_string(r.line) + ": dem " + r.gml_id);
            for (std::size_t k = 0; k + 2 < xy.size(); k += 3) {
                Tri q;
                for (int c = 0; c < 3; ++c) q.x[c] = xy[k + c].x, q.y[c] = xy[k + c].y, q.z[c] = xy[k + c].z;
                tris.push_back(q);
            }
        }
    }
    double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
    const auto grow = [&](double x, double y) {
        bx0 = std::min(bx0, x), by0 = std::min(by0, y), bx1 = std::max(bx1, x), by1 = std::max(by1, y);
    };
    if (!tris.empty()) {
        for (const auto& q : tris)
            for (int c = 0; c < 3; ++c) grow(q.x[c], q.y[c]);
        const GridSpec spec = o.extent ? aligned_grid_spec((*o.extent)[0], (*o.extent)[1], (*o.extent)[2], (*o.extent)[3], o.grid_spacing, false)
                                       : aligned_grid_spec(bx0, by0, bx1, by1, o.grid_spacing, false);
        if (spec.size() > 400'000'000) throw OptionError("plateau: the terrain grid would have " + with_commas(spec.size()) + " cells; give a larger grid-spacing or an extent");
        GridLayer elev("elevation", spec, -9999.0f), code(es::kLayer, spec, float(es::NoData));
        elev.units = "m";
        code.units = "1";
        std::size_t cells = 0, degenerate = 0;
        for (const auto& q : tris) {
            // Barycentric coordinates of each cell centre in the bounding box of
            // the triangle; a centre on a shared edge goes to the first triangle.
            const double det = (q.y[1] - q.y[2]) * (q.x[0] - q.x[2]) + (q.x[2] - q.x[1]) * (q.y[0] - q.y[2]);
            if (std::abs(det) < 1e-12) {
                ++degenerate;
                continue;
            }
            const double x0 = std::min({q.x[0], q.x[1], q.x[2]}), x1 = std::max({q.x[0], q.x[1], q.x[2]});
            const double y0 = std::min({q.y[0], q.y[1], q.y[2]}), y1 = std::max({q.y[0], q.y[1], q.y[2]});
            const long i0 = std::max(0L, long(std::floor((x0 - spec.x0) / spec.dx - 0.5)));
            const long i1 = std::min(long(spec.nx) - 1, long(std::ceil((x1 - spec.x0) / spec.dx - 0.5)));
            const long j0 = std::max(0L, long(std::floor((y0 - spec.y0) / spec.dy - 0.5)));
            const long j1 = std::min(long(spec.ny) - 1, long(std::ceil((y1 - spec.y0) / spec.dy - 0.5)));
            const double eps = 1e-9;
            for (long j = j0; j <= j1; ++j)
                for (long i = i0; i <= i1; ++i) {
                    const std::size_t k = std::size_t(j) * spec.nx + std::size_t(i);
                    if (code.values[k] != es::NoData) continue;
                    const double x = spec.xc(std::size_t(i)), y = spec.yc(std::size_t(j));
                    const double l0 = ((q.y[1] - q.y[2]) * (x - q.x[2]) + (q.x[2] - q.x[1]) * (y - q.y[2])) / det;
                    const double l1 = ((q.y[2] - q.y[0]) * (x - q.x[2]) + (q.x[0] - q.x[2]) * (y - q.y[2])) / det;
                    const double l2 = 1 - l0 - l1;
                    if (l0 < -eps || l1 < -eps || l2 < -eps) continue;
                    elev.values[k] = float(l0 * q.z[0] + l1 * q.z[1] + l2 * q.z[2]);
                    code.values[k] = float(es::Data);
                    ++cells;
                }
        }
        J["terrain"] = {{"reliefs", n_reliefs}, {"triangles", tris.size()}, {"degenerate", degenerate},
                        {"nx", spec.nx}, {"ny", spec.ny}, {"spacing", o.grid_spacing}, {"x0", spec.x0},
                        {"y0", spec.y0}, {"cells_on_triangles", cells}, {"cells_without", spec.size() - cells}};
        res.lines.push_back("plateau: terrain: " + std::to_string(n_reliefs) + " TIN relief(s), " +
                            with_commas(tris.size()) + " triangles -> elevation grid " + std::to_string(spec.nx) + " x " +
                            std::to_string(spec.ny) + " at " + to_text(o.grid_spacing) + " m: " + with_commas(cells) +
                            " cells on triangles, " + with_commas(spec.size() - cells) + " outside (no data)");
        ds.grids["elevation"] = std::move(elev);
        ds.grids[es::kLayer] = std::move(code);
    } else if (o.flat_ground) {
        auto it = ds.shapes.find("buildings");
        if (!o.extent && (it == ds.shapes.end() || it->second.features.empty()))
            throw OptionError("plateau: option flat-ground: no buildings to put it under (give an extent)");
        if (!o.extent)
            for (const auto& f : it->second.features)
                for (const auto& r : f.parts)
                    for (const auto& n : r) grow(n.x, n.y);
        const GridSpec spec = o.extent ? aligned_grid_spec((*o.extent)[0], (*o.extent)[1], (*o.extent)[2], (*o.extent)[3], o.grid_spacing, false)
                                       : aligned_grid_spec(bx0 - o.margin, by0 - o.margin, bx1 + o.margin, by1 + o.margin, o.grid_spacing, false);
        GridLayer elev("elevation", spec, float(*o.flat_ground)), code(es::kLayer, spec, float(es::Extrapolated));
        elev.units = "m";
        code.units = "1";
        ds.grids["elevation"] = std::move(elev);
        ds.grids[es::kLayer] = std::move(code);
        J["flat_ground"] = {{"z", *o.flat_ground}, {"nx", spec.nx}, {"ny", spec.ny}, {"spacing", o.grid_spacing}};
        res.lines.push_back("plateau: flat ground at " + to_text(*o.flat_ground) + " m (assumed, elevation_source 2): grid " +
                            std::to_string(spec.nx) + " x " + std::to_string(spec.ny) + " at " + to_text(o.grid_spacing) + " m");
    }

    // --- Water bodies (inundation assumptions) -------------------------------
    std::map<std::string, std::size_t> water_count, water_polys;
    std::size_t body = 0;
    for (const auto& f : files) {
        if (f.water_bodies.empty()) continue;
        const CrsTransform& t = transform_of(f);
        for (const auto& w : f.water_bodies) {
            const std::string layer = water_layer_of(w);
            ++water_count[layer];
            ++body;
            for (const auto& poly : w.surfaces) {
                Feature out;
                out.cls = layer;
                const std::string where = f.path + ": line " + std::to_string(w.line) + ": wtr " + w.gml_id;
                out.parts.push_back(project(t, poly.exterior, where));
                for (const auto& h : poly.holes) out.parts.push_back(project(t, h, where));
                double zs = 0;
                std::size_t nz = 0;
                const std::size_t m = poly.exterior.size() > 1 && poly.exterior.front().lat == poly.exterior.back().lat &&
                                              poly.exterior.front().lon == poly.exterior.back().lon
                                          ? poly.exterior.size() - 1
                                          : poly.exterior.size();
                for (std::size_t k = 0; k < m; ++k)
                    if (std::isfinite(poly.exterior[k].h)) zs += poly.exterior[k].h, ++nz;
                auto& A = out.attributes;
                A["water_body_id"] = std::int64_t(body);
                A["gml_id"] = w.gml_id;
                A["name"] = w.name;
                A["class"] = w.cls;
                A["function"] = w.function;
                A["water_level"] = nz ? AttributeValue(zs / double(nz)) : AttributeValue{};
                A["source_file"] = f.path;
                for (const auto& [k, v] : w.attributes) A[k] = v;
                ++water_polys[layer];
                ds.shape(layer, GeometryType::Polygon).features.push_back(std::move(out));
            }
        }
    }
    for (const auto& [layer, n] : water_count) {
        harmonize_attribute_types(ds.shapes.at(layer));
        res.lines.push_back("plateau: " + layer + ": " + with_commas(n) + " water bodies, " + with_commas(water_polys[layer]) +
                            " polygons (z: the assumed water level)");
    }
    J["water_bodies"] = {{"bodies", water_count}, {"polygons", water_polys}};

    std::map<std::string, std::size_t> skipped;
    for (const auto& f : files)
        for (const auto& [k, n] : f.skipped) skipped[k] += n;
    J["skipped_objects"] = skipped;
    if (!skipped.empty()) {
        std::string s;
        for (const auto& [k, n] : skipped) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(n);
        res.lines.push_back("plateau: not read: " + s);
    }
    if (links)
        res.lines.push_back("plateau: warning: " + with_commas(links) +
                            " LOD0/LOD1 surfaces given by xlink:href were not followed");

    if (ds.grids.count("elevation")) {
        terrain::BuildingHeightOptions bo;
        bo.floor_height = o.storey_height;
        nlohmann::json bg;
        add_building_grids(ds, bo, &bg);
        J["building_grids"] = bg;
    }
    J["notes"] = notes;
    for (const auto& n : notes) res.lines.push_back(n);
    return res;
}

}  // namespace cmd::plateau
