// Several sources, one model: the rules are in cmdhub/merge.hpp.
#include "cmdhub/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <unordered_map>

#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace cmd {

namespace elevation_source {
int rank(int code) {
    switch (code) {
        case Data: return 4;
        case Bathymetry: return 3;
        case WaterLevel: return 2;
        case Extrapolated: return 1;
        default: return 0;
    }
}
const char* name(int code) {
    switch (code) {
        case Data: return "data";
        case Bathymetry: return "bathymetry";
        case WaterLevel: return "water_level";
        case Extrapolated: return "extrapolated";
        default: return "no_data";
    }
}
}  // namespace elevation_source

GridLayer resample(const GridLayer& src, const GridSpec& dst, Resampling how) {
    GridLayer out(src.name, dst, src.nodata);
    out.units = src.units;
    out.nodata = src.nodata;
    if (src.spec == dst) {
        out.values = src.values;
        return out;
    }
    const GridSpec& s = src.spec;
    const auto has = [&](long i, long j) {
        return i >= 0 && j >= 0 && i < long(s.nx) && j < long(s.ny) && !src.is_nodata(src.at(std::size_t(i), std::size_t(j)));
    };
    for (std::size_t j = 0; j < dst.ny; ++j) {
        const double fy = (dst.yc(j) - s.y0) / s.dy;
        for (std::size_t i = 0; i < dst.nx; ++i) {
            const double fx = (dst.xc(i) - s.x0) / s.dx;
            if (!(fx >= 0 && fy >= 0 && fx < double(s.nx) && fy < double(s.ny))) continue;
            const long ci = long(fx), cj = long(fy);  // the holding cell
            if (!has(ci, cj)) continue;
            if (how == Resampling::Nearest) {
                out.at(i, j) = src.at(std::size_t(ci), std::size_t(cj));
                continue;
            }
            const auto z = bilinear_renormalised(fx, fy, long(s.nx), long(s.ny), has,
                                                 [&](long a, long b) { return src.at(std::size_t(a), std::size_t(b)); });
            out.at(i, j) = z ? float(*z) : src.at(std::size_t(ci), std::size_t(cj));
        }
    }
    return out;
}

GridSpec aligned_grid_spec(double xmin, double ymin, double xmax, double ymax, double spacing, bool inside) {
    if (!(spacing > 0) || !std::isfinite(spacing)) throw OptionError("grid spacing must be a positive number of metres");
    if (!(xmax > xmin && ymax > ymin) || !std::isfinite(xmin + xmax + ymin + ymax))
        throw InputError("the extent to grid is empty");
    // A tolerance of 1e-9 cell keeps an extent that is already a multiple as it is.
    const double e = 1e-9;
    const auto down = [&](double v) { return std::floor(v / spacing + e) * spacing; };
    const auto up = [&](double v) { return std::ceil(v / spacing - e) * spacing; };
    const double x0 = inside ? up(xmin) : down(xmin), y0 = inside ? up(ymin) : down(ymin);
    const double x1 = inside ? down(xmax) : up(xmax), y1 = inside ? down(ymax) : up(ymax);
    if (!(x1 > x0 && y1 > y0))
        throw InputError("the extent " + to_fixed(xmax - xmin, 3) + " x " + to_fixed(ymax - ymin, 3) +
                         " m holds no whole cell of " + to_text(spacing) + " m");
    GridSpec g;
    g.x0 = x0 + 0.0;  // no -0
    g.y0 = y0 + 0.0;
    g.dx = g.dy = spacing;
    g.nx = static_cast<std::size_t>(std::llround((x1 - x0) / spacing));
    g.ny = static_cast<std::size_t>(std::llround((y1 - y0) / spacing));
    return g;
}

GridLayer elevation_codes(const Dataset& ds) {
    const GridLayer& e = ds.grids.at("elevation");
    auto it = ds.grids.find(elevation_source::kLayer);
    if (it != ds.grids.end() && it->second.spec == e.spec) return it->second;
    GridLayer c(elevation_source::kLayer, e.spec, float(elevation_source::NoData));
    c.units = "1";
    for (std::size_t k = 0; k < e.values.size(); ++k)
        c.values[k] = float(e.is_nodata(e.values[k]) ? elevation_source::NoData : elevation_source::Data);
    return c;
}

bool add_building_grids(Dataset& ds, const terrain::BuildingHeightOptions& o, nlohmann::json* report) {
    auto e = ds.grids.find("elevation");
    if (e == ds.grids.end()) return false;
    static const ShapeLayer none = [] {
        ShapeLayer l;
        l.name = "buildings";
        l.geometry = GeometryType::Polygon;
        return l;
    }();
    auto b = ds.shapes.find("buildings");
    const ShapeLayer& layer = b == ds.shapes.end() ? none : b->second;
    terrain::BuildingGrids g = terrain::grid_buildings(layer, e->second.spec, o);
    if (report) *report = g.to_json();
    ds.grids["building_height"] = std::move(g.height);
    ds.grids["building_id"] = std::move(g.id);
    return true;
}

std::vector<std::string> harmonize_attribute_types(ShapeLayer& layer) {
    std::map<std::string, unsigned> seen;  // bit 1: number, bit 2: text
    for (const auto& f : layer.features)
        for (const auto& [k, v] : f.attributes) {
            const auto t = type_of(v);
            if (t == AttributeType::Integer || t == AttributeType::Real) seen[k] |= 1u;
            if (t == AttributeType::Text) seen[k] |= 2u;
        }
    std::vector<std::string> changed;
    for (const auto& [k, bits] : seen) {
        if (bits != 3u) continue;
        changed.push_back(k);
        for (auto& f : layer.features) {
            auto it = f.attributes.find(k);
            if (it == f.attributes.end()) continue;
            if (auto* i = std::get_if<std::int64_t>(&it->second)) it->second = std::to_string(*i);
            else if (auto* d = std::get_if<double>(&it->second)) it->second = to_text(*d, 17);
        }
    }
    return changed;
}

Node interior_point(const std::vector<Ring>& polygon) {
    Node c;
    if (polygon.empty() || polygon[0].empty()) return c;
    const Ring& r = polygon[0];
    double a = 0, cx = 0, cy = 0;
    const std::size_t n = r.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const double w = r[j].x * r[i].y - r[i].x * r[j].y;
        a += w;
        cx += (r[j].x + r[i].x) * w;
        cy += (r[j].y + r[i].y) * w;
    }
    if (std::abs(a) > 0) {
        c.x = cx / (3 * a);
        c.y = cy / (3 * a);
    } else {
        c.x = r[0].x;
        c.y = r[0].y;
    }
    if (contains(polygon, c.x, c.y)) return c;
    // The scan line through the centroid's y: the middle of its widest inside span.
    std::vector<double> xs;
    for (const auto& ring : polygon)
        for (std::size_t i = 0, m = ring.size(), j = m - 1; i < m; j = i++) {
            const Node &p = ring[i], &q = ring[j];
            if ((p.y > c.y) != (q.y > c.y)) xs.push_back(p.x + (c.y - p.y) * (q.x - p.x) / (q.y - p.y));
        }
    std::sort(xs.begin(), xs.end());
    double best = -1;
    for (std::size_t s = 0; s + 1 < xs.size(); s += 2)
        if (xs[s + 1] - xs[s] > best) best = xs[s + 1] - xs[s], c.x = 0.5 * (xs[s] + xs[s + 1]);
    if (best < 0) c.x = r[0].x, c.y = r[0].y;
    return c;
}

namespace {

struct Box {
    double x0, y0, x1, y1;
};
Box box_of(const Feature& f) {
    Box b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    if (!f.parts.empty())
        for (const auto& n : f.parts[0]) {
            b.x0 = std::min(b.x0, n.x), b.y0 = std::min(b.y0, n.y);
            b.x1 = std::max(b.x1, n.x), b.y1 = std::max(b.y1, n.y);
        }
    return b;
}
bool has_data_height(const Feature& f) {
    const auto h = f.get_real("height");
    return h && *h > 0 && std::isfinite(*h);
}

// The kept buildings in buckets of 50 m, for the overlap test.
class BuildingIndex {
public:
    void add(std::size_t id, const Box& b) {
        for (long j = cell(b.y0); j <= cell(b.y1); ++j)
            for (long i = cell(b.x0); i <= cell(b.x1); ++i) buckets_[key(i, j)].push_back(id);
    }
    template <class F>
    void near(const Box& b, F&& f) const {
        std::set<std::size_t> done;
        for (long j = cell(b.y0); j <= cell(b.y1); ++j)
            for (long i = cell(b.x0); i <= cell(b.x1); ++i) {
                auto it = buckets_.find(key(i, j));
                if (it == buckets_.end()) continue;
                for (auto id : it->second)
                    if (done.insert(id).second) f(id);
            }
    }

private:
    static long cell(double v) { return long(std::floor(v / 50.0)); }
    static long long key(long i, long j) { return (static_cast<long long>(i) << 32) ^ static_cast<unsigned>(j); }
    std::unordered_map<long long, std::vector<std::size_t>> buckets_;
};

}  // namespace

MergeResult merge_sources(std::vector<Source> sources, const MergeOptions& o) {
    namespace es = elevation_source;
    MergeResult res;
    Dataset& out = res.data;
    auto& J = res.report;
    if (sources.empty()) throw InputError("merge: no sources");

    // CRS: one for all.
    int crs = 0;
    std::string crs_from;
    for (const auto& s : sources) {
        if (s.data.meta.crs_epsg == 0)
            throw InputError("merge: " + s.label + " has no CRS, so it cannot be placed with the other sources "
                             "(give its reader a target CRS)");
        if (crs == 0) {
            crs = s.data.meta.crs_epsg;
            crs_from = s.label;
        } else if (s.data.meta.crs_epsg != crs) {
            throw InputError("merge: " + s.label + " is in EPSG:" + std::to_string(s.data.meta.crs_epsg) + ", " +
                             crs_from + " in EPSG:" + std::to_string(crs) +
                             "; give every reader the same target CRS (cmdconvert --crs EPSG:N)");
        }
    }
    out.meta.crs_epsg = crs;
    out.meta.units = sources.front().data.meta.units;
    for (const auto& s : sources) {
        out.meta.provenance.insert(out.meta.provenance.end(), s.data.meta.provenance.begin(),
                                   s.data.meta.provenance.end());
        for (const auto& [k, v] : s.data.meta.extra) out.meta.extra.emplace(k, v);
    }
    {
        std::string labels;
        for (const auto& s : sources) labels += (labels.empty() ? "" : "; ") + s.label;
        out.meta.extra["merge.sources"] = labels;
    }

    // The model grid.
    std::optional<GridSpec> spec;
    std::string spec_from;
    for (const auto& s : sources)
        if (auto it = s.data.grids.find("elevation"); it != s.data.grids.end() && !spec) {
            spec = it->second.spec;
            spec_from = s.label;
        }
    if (o.grid_spacing > 0 || o.extent) {
        double x0, y0, x1, y1;
        if (o.extent) {
            if (o.extent->size() != 4) throw OptionError("merge: option extent: give xmin,ymin,xmax,ymax");
            x0 = (*o.extent)[0], y0 = (*o.extent)[1], x1 = (*o.extent)[2], y1 = (*o.extent)[3];
        } else {
            x0 = y0 = std::numeric_limits<double>::infinity();
            x1 = y1 = -std::numeric_limits<double>::infinity();
            for (const auto& s : sources)
                if (auto it = s.data.grids.find("elevation"); it != s.data.grids.end()) {
                    const auto& g = it->second.spec;
                    x0 = std::min(x0, g.x0), y0 = std::min(y0, g.y0), x1 = std::max(x1, g.x1()), y1 = std::max(y1, g.y1());
                }
            if (!spec) throw InputError("merge: option grid-spacing: no source has an elevation grid to cover");
        }
        const double d = o.grid_spacing > 0 ? o.grid_spacing : (spec ? spec->dx : 0);
        if (!(d > 0)) throw OptionError("merge: option extent: give grid-spacing too (no source has an elevation grid)");
        spec = aligned_grid_spec(x0, y0, x1, y1, d, false);
        spec_from = o.extent ? "option extent" : "the union of the sources' elevation grids";
    }

    // Elevation by rank.
    if (spec) {
        GridLayer elev("elevation", *spec, -9999.0f), code(es::kLayer, *spec, float(es::NoData));
        elev.units = "m";
        code.units = "1";
        std::vector<std::size_t> cells_of(5, 0);
        J["sources"] = nlohmann::json::array();
        for (std::size_t si = 0; si < sources.size(); ++si) {
            const auto& s = sources[si];
            nlohmann::json js = {{"label", s.label}};
            auto it = s.data.grids.find("elevation");
            if (it == s.data.grids.end()) {
                js["elevation"] = false;
                J["sources"].push_back(js);
                continue;
            }
            const GridLayer e = resample(it->second, *spec, Resampling::Bilinear);
            const GridLayer c = resample(elevation_codes(s.data), *spec, Resampling::Nearest);
            std::size_t taken = 0, above_level = 0;
            std::vector<std::size_t> over(5, 0), as(5, 0);
            for (std::size_t k = 0; k < spec->size(); ++k) {
                const int cc = c.is_nodata(c.values[k]) ? es::NoData : int(c.values[k]);
                if (es::rank(cc) == 0 || e.is_nodata(e.values[k])) continue;
                const int cur = int(code.values[k]);
                if (es::rank(cc) <= es::rank(cur)) continue;
                if (cc == es::Bathymetry && cur == es::WaterLevel && e.values[k] > elev.values[k]) ++above_level;
                ++over[std::size_t(std::clamp(cur, 0, 4))];
                ++as[std::size_t(cc)];
                ++taken;
                elev.values[k] = e.values[k];
                code.values[k] = float(cc);
            }
            js["elevation"] = true;
            js["cells_taken"] = taken;
            for (int k = 0; k < 5; ++k) js["over"][es::name(k)] = over[std::size_t(k)];
            for (int k = 1; k < 5; ++k) js["as"][es::name(k)] = as[std::size_t(k)];
            js["bathymetry_above_water_level"] = above_level;
            J["sources"].push_back(js);
            // "merge: gdal (b.tif): 395 cells (bathymetry 395) where there was no data 395"
            std::string line = "merge: " + s.label + ": " + with_commas(taken) + " cells";
            std::string by, before;
            for (int k = 1; k < 5; ++k)
                if (as[std::size_t(k)]) by += (by.empty() ? "" : ", ") + std::string(es::name(k)) + " " + with_commas(as[std::size_t(k)]);
            for (int k = 0; k < 5; ++k)
                if (over[std::size_t(k)])
                    before += (before.empty() ? "" : ", ") + std::string(k == 0 ? "no data" : es::name(k)) + " " +
                              with_commas(over[std::size_t(k)]);
            if (!by.empty()) line += " (" + by + ")";
            if (si > 0 && !before.empty()) line += " where there was " + before;
            res.lines.push_back(line);
            if (above_level > 0)
                res.lines.push_back("merge: warning: " + s.label + ": " + with_commas(above_level) +
                                    " bathymetry cells lie above the water level they replaced");
        }
        for (auto v : code.values) ++cells_of[std::size_t(std::clamp(int(v), 0, 4))];
        for (int k = 0; k < 5; ++k) J["cells"][es::name(k)] = cells_of[std::size_t(k)];
        J["grid"] = {{"from", spec_from}, {"nx", spec->nx}, {"ny", spec->ny}, {"dx", spec->dx}, {"dy", spec->dy},
                     {"x0", spec->x0}, {"y0", spec->y0}};
        res.lines.insert(res.lines.begin(), "merge: " + std::to_string(sources.size()) + " sources; grid " +
                                                std::to_string(spec->nx) + " x " + std::to_string(spec->ny) + " at " +
                                                to_text(spec->dx) + " m from " + spec_from + "; EPSG:" +
                                                std::to_string(crs));
        const std::size_t n = spec->size();
        const auto pct = [&](std::size_t c) { return to_fixed(100.0 * double(c) / double(n), 2); };
        if (cells_of[es::NoData])
            res.lines.push_back("merge: warning: " + with_commas(cells_of[es::NoData]) + " of " + with_commas(n) + " cells (" +
                                pct(cells_of[es::NoData]) + " %) have no elevation: no source covers them");
        if (cells_of[es::WaterLevel])
            res.lines.push_back("merge: warning: " + with_commas(cells_of[es::WaterLevel]) + " of " + with_commas(n) +
                                " cells (" + pct(cells_of[es::WaterLevel]) +
                                " %) are water of known level but unknown depth (elevation_source 3): give a "
                                "bathymetry source");
        if (cells_of[es::Extrapolated])
            res.lines.push_back("merge: warning: " + with_commas(cells_of[es::Extrapolated]) + " of " + with_commas(n) +
                                " cells (" + pct(cells_of[es::Extrapolated]) +
                                " %) are extrapolated beyond the data (elevation_source 2)");
        out.grids["elevation"] = std::move(elev);
        out.grids[es::kLayer] = std::move(code);
    } else {
        res.lines.push_back("merge: " + std::to_string(sources.size()) +
                            " sources; no elevation grid in any, so no model grid");
    }

    // Buildings: one layer, one id space, overlaps resolved.
    {
        ShapeLayer& B = out.shape("buildings", GeometryType::Polygon);
        std::vector<char> dropped;
        std::vector<std::size_t> src_of;
        std::vector<Box> boxes;
        std::vector<Node> inner;
        BuildingIndex index;
        nlohmann::json jb = nlohmann::json::array();
        std::size_t replaced = 0, skipped = 0;
        for (std::size_t si = 0; si < sources.size(); ++si) {
            auto it = sources[si].data.shapes.find("buildings");
            if (it == sources[si].data.shapes.end()) continue;
            std::size_t in = 0, kept = 0, lost = 0;
            const std::size_t first_of_source = B.features.size();
            for (auto& f : it->second.features) {
                ++in;
                if (f.parts.empty() || f.parts[0].size() < 3) continue;
                const Box b = box_of(f);
                const Node p = interior_point(f.parts);
                bool keep = true;
                std::vector<std::size_t> beaten;
                index.near(b, [&](std::size_t g) {
                    if (!keep || dropped[g] || g >= first_of_source) return;
                    const Feature& G = B.features[g];
                    const Box& gb = boxes[g];
                    if (b.x1 < gb.x0 || gb.x1 < b.x0 || b.y1 < gb.y0 || gb.y1 < b.y0) return;
                    if (!contains(G.parts, p.x, p.y) && !contains(f.parts, inner[g].x, inner[g].y)) return;
                    if (has_data_height(f) && !has_data_height(G)) beaten.push_back(g);
                    else keep = false;
                });
                if (!keep) {
                    ++lost;
                    ++skipped;
                    continue;
                }
                for (auto g : beaten) {
                    dropped[g] = 1;
                    ++replaced;
                }
                if (auto old = f.attributes.find("building_id"); old != f.attributes.end()) {
                    f.attributes["source_building_id"] = old->second;
                }
                f.attributes["source"] = sources[si].label;
                f.cls = f.cls.empty() ? "building" : f.cls;
                index.add(B.features.size(), b);
                boxes.push_back(b);
                inner.push_back(p);
                dropped.push_back(0);
                src_of.push_back(si);
                B.features.push_back(std::move(f));
                ++kept;
            }
            jb.push_back({{"label", sources[si].label}, {"features", in}, {"kept", kept}, {"dropped_overlapping", lost}});
        }
        // Compact and renumber.
        std::vector<Feature> keep;
        std::vector<std::size_t> final_per_source(sources.size(), 0);
        for (std::size_t k = 0; k < B.features.size(); ++k) {
            if (dropped[k]) continue;
            ++final_per_source[src_of[k]];
            keep.push_back(std::move(B.features[k]));
        }
        for (std::size_t k = 0; k < keep.size(); ++k) keep[k].attributes["building_id"] = std::int64_t(k + 1);
        B.features = std::move(keep);
        harmonize_attribute_types(B);
        std::size_t js = 0;
        std::string parts;
        for (std::size_t si = 0; si < sources.size(); ++si) {
            if (!sources[si].data.shapes.count("buildings")) continue;
            jb[js++]["final"] = final_per_source[si];
            parts += (parts.empty() ? "" : ", ") + with_commas(final_per_source[si]) + " from " + sources[si].label;
        }
        J["buildings"] = {{"sources", jb},
                          {"features", B.features.size()},
                          {"dropped_overlapping", skipped + replaced}};
        if (!parts.empty())
            res.lines.push_back("merge: buildings: " + with_commas(B.features.size()) + " (" + parts + "); " +
                                with_commas(skipped + replaced) +
                                " dropped where footprints of two sources overlap (a measured height wins, else the "
                                "first source)");
        if (B.features.empty() && !spec) out.shapes.erase("buildings");
    }

    // Every other layer.
    nlohmann::json renamed = nlohmann::json::array();
    for (std::size_t si = 0; si < sources.size(); ++si) {
        auto& s = sources[si];
        for (auto& [name, L] : s.data.shapes) {
            if (name == "buildings") continue;
            auto it = out.shapes.find(name);
            for (auto& f : L.features) f.attributes["source"] = s.label;
            if (it == out.shapes.end()) {
                out.shapes[name] = std::move(L);
            } else if (it->second.geometry == L.geometry) {
                for (auto& f : L.features) it->second.features.push_back(std::move(f));
                harmonize_attribute_types(it->second);
            } else {
                const std::string n2 = name + "_" + std::to_string(si + 1);
                L.name = n2;
                out.shapes[n2] = std::move(L);
                renamed.push_back({{"layer", name}, {"as", n2}, {"source", s.label}});
            }
        }
        for (auto& [name, G] : s.data.grids) {
            if (name == "elevation" || name == es::kLayer || name == "building_height" || name == "building_id")
                continue;
            if (!out.grids.count(name)) {
                out.grids[name] = std::move(G);
            } else {
                const std::string n2 = name + "_" + std::to_string(si + 1);
                G.name = n2;
                out.grids[n2] = std::move(G);
                renamed.push_back({{"layer", name}, {"as", n2}, {"source", s.label}});
            }
        }
    }
    for (const auto& r : renamed)
        res.lines.push_back("merge: layer " + r["layer"].get<std::string>() + " of " + r["source"].get<std::string>() +
                            " kept as " + r["as"].get<std::string>() + " (an earlier source has one of that name)");
    J["renamed"] = renamed;

    // Building grids, once, on the model's cells.
    if (spec) {
        nlohmann::json bg;
        add_building_grids(out, o.buildings, &bg);
        J["building_grids"] = bg;
        res.lines.push_back("merge: building grid: " + std::to_string(bg["drawn"].get<std::size_t>()) + " of " +
                            std::to_string(bg["buildings"].get<std::size_t>()) + " buildings drawn on " +
                            with_commas(bg["cells"].get<std::size_t>()) + " cells (height from data " +
                            std::to_string(bg["height_from_data"].get<std::size_t>()) + ", floors " +
                            std::to_string(bg["height_from_floors"].get<std::size_t>()) + ", type table " +
                            std::to_string(bg["height_from_type"].get<std::size_t>()) + ")");
    }
    return res;
}

void MergeSettings::declare_options(OptionSet& o) {
    o.add("grid-spacing", "cell size of the model grid, m; 0: the first source's elevation grid as it is (else "
                          "cells of this size over the union of the sources' elevation grids)",
          grid_spacing_, 0.0);
    o.add("extent", "model grid extent xmin,ymin,xmax,ymax (m, x east, y north); default: the first source's grid",
          extent_, "");
    o.add("floor-height", "m per floor for the building grid (buildings with floors but no height; the default type "
                          "heights are floors of it: ordinary 2, solid 3, sheds 1)",
          floor_height_, 3.0);
    o.add("type-heights", "building height by type where a building has neither height nor floors: a file of "
                          "'type = height' lines or inline 'ordinary=6,solid=12'",
          type_heights_, "");
    o.add("sheds", "wall-less buildings (shed_ordinary, shed_solid): solid (drawn) or skip", sheds_, "solid");
}

MergeOptions MergeSettings::options() const {
    MergeOptions m;
    if (!(grid_spacing_ >= 0) || !std::isfinite(grid_spacing_))
        throw OptionError("merge: option grid-spacing: must be > 0 m (or 0 for the first source's grid)");
    m.grid_spacing = grid_spacing_;
    if (!extent_.empty()) {
        const auto v = parse_real_list(extent_, "merge: option extent");
        if (v.size() != 4 || !(v[2] > v[0] && v[3] > v[1]))
            throw OptionError("merge: option extent: '" + extent_ + "' is not xmin,ymin,xmax,ymax with xmax > xmin, ymax > ymin");
        m.extent = v;
    }
    m.buildings = terrain::building_height_options(floor_height_, type_heights_, sheds_, "merge");
    return m;
}

}  // namespace cmd
