// PLATEAU CityGML streamed with cmd::XmlStream (libxml2's xmlTextReader):
// one pass, nothing of LOD2/LOD3 or textures kept, one line per problem.
#include "plateau_format.hpp"

#include <cctype>
#include <charconv>
#include <cmath>

#include "cmdhub/error.hpp"
#include "cmdhub/xml_stream.hpp"

namespace cmd::plateau {

namespace {

enum class Ns { Core, Bldg, Dem, Wtr, Gml, Gen, Uro, Xlink, Other };

Ns ns_of(std::string_view u) {
    const auto starts = [&](std::string_view p) { return u.substr(0, p.size()) == p; };
    if (starts("http://www.opengis.net/gml")) return Ns::Gml;
    if (starts("http://www.opengis.net/citygml/building/")) return Ns::Bldg;
    if (starts("http://www.opengis.net/citygml/relief/")) return Ns::Dem;
    if (starts("http://www.opengis.net/citygml/waterbody/")) return Ns::Wtr;
    if (starts("http://www.opengis.net/citygml/generics/")) return Ns::Gen;
    if (u == "http://www.opengis.net/citygml/2.0" || u == "http://www.opengis.net/citygml/1.0") return Ns::Core;
    if (starts("https://www.geospatial.jp/iur/uro/") || starts("http://www.geospatial.jp/iur/uro/")) return Ns::Uro;
    return Ns::Other;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

bool to_double(std::string_view s, double& v) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}
bool to_int(std::string_view s, long long& v) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct Frame {
    Ns ns;
    std::string_view name;  // libxml2's dictionary string: valid while the reader lives
    bool had_child = false;
    bool uom = false;  // carries a uom attribute (a measure)
};

enum class Target { None, Footprint, RoofEdge, Lod1, Water0, Water1, Water2 };

struct Parser {
    Parser(XmlStream& x_, File& out_) : x(x_), out(out_) {}
    XmlStream& x;
    File& out;
    std::vector<Frame> st;
    std::string text;
    bool want_text = false;  // the open element's characters are needed at its end
    // Namespace URIs are dictionary strings too: classified once per pointer.
    std::vector<std::pair<const char*, Ns>> ns_cache;
    Ns classify(std::string_view u) {
        for (const auto& [p, n] : ns_cache)
            if (p == u.data()) return n;
        const Ns n = ns_of(u);
        if (ns_cache.size() < 64) ns_cache.emplace_back(u.data(), n);
        return n;
    }
    // Open objects.
    std::vector<std::size_t> bldg;  // indices into out.buildings, innermost last
    std::vector<std::size_t> bldg_depth;
    long relief = -1, water = -1;
    std::size_t relief_depth = 0, water_depth = 0, skip_depth = 0;
    std::vector<Polygon> water_lod[3];
    // Geometry being read.
    Target target = Target::None;
    std::size_t target_depth = 0;
    bool in_polygon = false, ring_interior = false, in_triangle = false;
    Polygon poly;
    std::vector<Point3>* ring = nullptr;
    int dim = 3;
    int poly_line = 0;
    // Attributes.
    std::size_t uro_depth = 0;  // depth of the uro subtree's top element (0: none)
    std::string gen_name;
    char gen_kind = 0;  // 's' text, 'i' integer, 'd' real
    std::map<std::string, int> seen;  // attribute names of the open object, for _2, _3 numbering

    Attributes* attrs() {
        if (!bldg.empty()) return &out.buildings[bldg.back()].attributes;
        if (water >= 0) return &out.water_bodies[std::size_t(water)].attributes;
        return nullptr;
    }
    std::size_t object_depth() const {
        std::size_t d = 0;
        if (!bldg_depth.empty()) d = bldg_depth.back();
        if (water >= 0) d = std::max(d, water_depth);
        return d;
    }
    void put(std::string key, AttributeValue v) {
        Attributes* a = attrs();
        if (!a) return;
        const int n = ++seen[key];
        if (n > 1) {
            key += '_';
            key += std::to_string(n);
        }
        a->emplace_back(std::move(key), std::move(v));
    }

    std::vector<Polygon>* target_vector() {
        switch (target) {
            case Target::Footprint: return &out.buildings[bldg.back()].lod0_footprint;
            case Target::RoofEdge: return &out.buildings[bldg.back()].lod0_roof_edge;
            case Target::Lod1: return &out.buildings[bldg.back()].lod1_surfaces;
            case Target::Water0: return &water_lod[0];
            case Target::Water1: return &water_lod[1];
            case Target::Water2: return &water_lod[2];
            case Target::None: break;
        }
        return nullptr;
    }

    void characters(std::string_view t) { if (want_text && !skip_depth) text.append(t); }

    void start() {
        const Ns ns = classify(x.ns());
        const std::string_view name = x.local_name();
        if (st.empty()) {
            if (ns != Ns::Core || name != "CityModel")
                x.fail("not CityGML: the root element is {" + std::string(x.ns()) + "}" + std::string(name) +
                       ", not {http://www.opengis.net/citygml/2.0}CityModel");
        } else {
            st.back().had_child = true;
        }
        st.push_back({ns, name, false, false});
        text.clear();
        want_text = false;
        const std::size_t d = st.size();
        if (skip_depth) return;
        // Characters wanted: coordinates being kept, the objects' own properties,
        // their uro and gen attributes, a relief's name.
        want_text = (ns == Ns::Gml && (name == "posList" || name == "pos") && in_polygon) ||
                    (object_depth() && d == object_depth() + 1) || uro_depth || (ns == Ns::Gen && name == "value") ||
                    (relief >= 0 && d == relief_depth + 1);
        if (d == 2 || d == 3) {  // the model's envelope
            if (ns == Ns::Gml && name == "Envelope" && out.srs_name.empty() && st[d - 2].name == "boundedBy") {
                out.srs_name = x.attribute("srsName");
                long long k;
                if (to_int(x.attribute("srsDimension"), k) && (k == 2 || k == 3)) out.srs_dimension = int(k);
            }
        }
        // A city object: the child of core:cityObjectMember.
        if (d >= 2 && st[d - 2].ns == Ns::Core && st[d - 2].name == "cityObjectMember") {
            if (ns == Ns::Bldg && name == "Building") {
                open_building(false);
            } else if (ns == Ns::Dem && name == "ReliefFeature") {
                // its components are handled below
            } else if (ns == Ns::Wtr && name == "WaterBody") {
                WaterBody w;
                w.gml_id = x.attribute("id");
                w.line = x.line();
                out.water_bodies.push_back(std::move(w));
                water = long(out.water_bodies.size() - 1);
                water_depth = d;
                seen.clear();
                for (auto& v : water_lod) v.clear();
            } else {
                ++out.skipped[std::string(name)];
                skip_depth = d;
            }
            return;
        }
        if (ns == Ns::Bldg && name == "BuildingPart" && !bldg.empty()) {
            open_building(true);
            return;
        }
        if (ns == Ns::Dem && d >= 2 && st[d - 2].name == "reliefComponent") {
            if (name == "TINRelief") {
                Relief r;
                r.gml_id = x.attribute("id");
                r.line = x.line();
                out.reliefs.push_back(std::move(r));
                relief = long(out.reliefs.size() - 1);
                relief_depth = d;
            } else {
                ++out.skipped["dem:" + std::string(name)];
                skip_depth = d;
            }
            return;
        }
        // Geometry properties of the innermost object.
        if (target == Target::None) {
            if (!bldg.empty() && d == bldg_depth.back() + 1 && ns == Ns::Bldg) {
                if (name == "lod0FootPrint") target = Target::Footprint;
                else if (name == "lod0RoofEdge") target = Target::RoofEdge;
                else if (name == "lod1Solid" || name == "lod1MultiSurface") target = Target::Lod1;
                if (target != Target::None) target_depth = d;
            } else if (water >= 0 && d == water_depth + 1 && ns == Ns::Wtr) {
                if (name == "lod0MultiSurface") target = Target::Water0;
                else if (name == "lod1MultiSurface") target = Target::Water1;
                else if (name == "lod2MultiSurface") target = Target::Water2;
                if (target != Target::None) target_depth = d;
            }
        }
        if (ns == Ns::Gml) {
            const bool want = target != Target::None || relief >= 0;
            if (want && (name == "Polygon" || name == "Triangle")) {
                poly = Polygon{};
                in_polygon = true;
                in_triangle = name == "Triangle";
                poly_line = x.line();
                ring = nullptr;
            } else if (in_polygon && (name == "exterior" || name == "interior")) {
                ring_interior = name == "interior";
            } else if (in_polygon && name == "LinearRing") {
                if (ring_interior) {
                    poly.holes.emplace_back();
                    ring = &poly.holes.back();
                } else {
                    ring = &poly.exterior;
                }
            } else if (name == "posList") {
                long long k;
                dim = to_int(x.attribute("srsDimension"), k) && (k == 2 || k == 3) ? int(k) : out.srs_dimension;
            }
            if (target != Target::None && (name == "surfaceMember" || name == "curveMember") && !x.attribute("href").empty()) {
                if (!bldg.empty()) ++out.buildings[bldg.back()].unresolved_links;
            }
        }
        if (ns == Ns::Uro && !uro_depth && object_depth() && d == object_depth() + 1) uro_depth = d;
        if (ns == Ns::Uro && uro_depth) st.back().uom = !x.attribute("uom").empty();
        if (ns == Ns::Gen && name.size() > 9 && name.substr(name.size() - 9) == "Attribute" && object_depth()) {
            gen_name = x.attribute("name");
            gen_kind = name == "intAttribute" ? 'i' : (name == "doubleAttribute" || name == "measureAttribute") ? 'd' : 's';
        }
    }

    void open_building(bool part) {
        Building b;
        b.gml_id = x.attribute("id");
        b.is_part = part;
        b.building_gml_id = part ? out.buildings[bldg.front()].building_gml_id : b.gml_id;
        b.line = x.line();
        if (part) ++out.buildings[bldg.front()].parts;
        out.buildings.push_back(std::move(b));
        bldg.push_back(out.buildings.size() - 1);
        bldg_depth.push_back(st.size());
        if (!part) seen.clear();
        else seen_stack.push_back(std::move(seen)), seen.clear();
    }
    std::vector<std::map<std::string, int>> seen_stack;

    void coordinates(int line) {
        if (!ring) x.fail_at(line, "gml:posList outside a gml:LinearRing");
        std::size_t i = 0, count = 0;
        const std::string_view s = text;
        double v[3] = {0, 0, 0};
        int k = 0;
        while (i < s.size()) {
            while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
            if (i >= s.size()) break;
            std::size_t j = i;
            while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
            if (!to_double(s.substr(i, j - i), v[k]))
                x.fail_at(line, "gml:posList: '" + std::string(s.substr(i, std::min<std::size_t>(j - i, 40))) +
                                    "' is not a number");
            ++count;
            if (++k == dim) {
                if (!(v[0] >= -90 && v[0] <= 90 && v[1] >= -180 && v[1] <= 360))
                    x.fail_at(line, "gml:posList: point " + std::to_string(count / std::size_t(dim)) + " (" +
                                        std::to_string(v[0]) + " " + std::to_string(v[1]) +
                                        ") is not latitude longitude in degrees");
                ring->push_back({v[0], v[1], dim == 3 ? v[2] : std::nan("")});
                k = 0;
            }
            i = j;
        }
        if (k != 0)
            x.fail_at(line, "gml:posList has " + std::to_string(count) + " numbers, not a multiple of " +
                                std::to_string(dim) + " (srsDimension)");
    }

    void end() {
        const Frame f = st.back();
        const std::size_t d = st.size();
        const int line = x.line();
        if (skip_depth) {
            if (d == skip_depth) skip_depth = 0;
            st.pop_back();
            text.clear();
            return;
        }
        if (f.ns == Ns::Gml) {
            if ((f.name == "posList" || f.name == "pos") && in_polygon) coordinates(line);
            else if (f.name == "LinearRing") ring = nullptr;
            else if (in_polygon && (f.name == "Polygon" || f.name == "Triangle")) finish_polygon();
            else if (f.name == "name" && d == object_depth() + 1) {
                if (!bldg.empty()) out.buildings[bldg.back()].name = std::string(trim(text));
                else if (water >= 0) out.water_bodies[std::size_t(water)].name = std::string(trim(text));
            } else if (f.name == "name" && relief >= 0 && d == relief_depth + 1) {
                out.reliefs[std::size_t(relief)].name = std::string(trim(text));
            }
        }
        if (!bldg.empty() && f.ns == Ns::Bldg && d == bldg_depth.back() + 1) {
            Building& b = out.buildings[bldg.back()];
            const std::string_view t = trim(text);
            double v;
            long long n;
            if (f.name == "measuredHeight") {
                if (!to_double(t, v)) x.fail_at(line, "bldg:measuredHeight '" + std::string(t.substr(0, 40)) + "' is not a number");
                if (v > 0 && v < 10000) b.measured_height = v;  // -9999 and 0: unknown
            } else if (f.name == "storeysAboveGround" || f.name == "storeysBelowGround") {
                if (!to_int(t, n)) x.fail_at(line, "bldg:" + std::string(f.name) + " '" + std::string(t.substr(0, 40)) + "' is not a whole number");
                if (n >= 0 && n < 10000) (f.name == "storeysAboveGround" ? b.storeys_above : b.storeys_below) = n;
            } else if (f.name == "usage") b.usage = std::string(t);
            else if (f.name == "class") b.cls = std::string(t);
            else if (f.name == "function") b.function = std::string(t);
            else if (f.name == "yearOfConstruction") b.year_of_construction = std::string(t);
        }
        if (water >= 0 && f.ns == Ns::Wtr && d == water_depth + 1) {
            if (f.name == "class") out.water_bodies[std::size_t(water)].cls = std::string(trim(text));
            if (f.name == "function") out.water_bodies[std::size_t(water)].function = std::string(trim(text));
        }
        if (f.ns == Ns::Uro && uro_depth) {
            if (!f.had_child) {
                // The class: the nearest uro ancestor whose name starts upper case.
                std::string cls;
                for (std::size_t k = d - 1; k-- > uro_depth - 1;)
                    if (st[k].ns == Ns::Uro && std::isupper(static_cast<unsigned char>(st[k].name[0]))) {
                        cls = st[k].name;
                        break;
                    }
                std::string key = "uro_";
                if (!cls.empty()) key.append(cls).append("_");
                key.append(f.name);
                const std::string_view t = trim(text);
                double v;
                if (f.uom && to_double(t, v)) put(key, v);
                else put(key, std::string(t));
                if (water >= 0 && !cls.empty() && cls.find("RiskAttribute") != std::string::npos &&
                    out.water_bodies[std::size_t(water)].risk.empty())
                    out.water_bodies[std::size_t(water)].risk = cls;
            }
            if (d == uro_depth) uro_depth = 0;
        }
        if (f.ns == Ns::Gen && f.name == "value" && !gen_name.empty()) {
            const std::string_view t = trim(text);
            double v;
            long long n;
            if (gen_kind == 'i' && to_int(t, n)) put("gen_" + gen_name, std::int64_t(n));
            else if (gen_kind == 'd' && to_double(t, v)) put("gen_" + gen_name, v);
            else put("gen_" + gen_name, std::string(t));
            gen_name.clear();
        }
        if (target != Target::None && d == target_depth) target = Target::None;
        if (!bldg.empty() && d == bldg_depth.back()) {
            bldg.pop_back();
            bldg_depth.pop_back();
            if (!seen_stack.empty() && out.buildings.size() && f.name == "BuildingPart") {
                seen = std::move(seen_stack.back());
                seen_stack.pop_back();
            }
        }
        if (relief >= 0 && d == relief_depth) {
            if (out.reliefs[std::size_t(relief)].triangles.empty())
                x.fail_at(out.reliefs[std::size_t(relief)].line, "dem:TINRelief " + out.reliefs[std::size_t(relief)].gml_id + ": no triangles");
            relief = -1;
        }
        if (water >= 0 && d == water_depth) {
            WaterBody& w = out.water_bodies[std::size_t(water)];
            for (int k : {1, 0, 2})
                if (w.surfaces.empty() && !water_lod[k].empty()) w.surfaces = std::move(water_lod[k]);
            if (w.surfaces.empty()) x.fail_at(w.line, "wtr:WaterBody " + w.gml_id + ": no LOD0-2 multi-surface with coordinates");
            water = -1;
        }
        st.pop_back();
        text.clear();
    }

    void finish_polygon() {
        in_polygon = false;
        const auto distinct = [](const std::vector<Point3>& r) {
            std::size_t n = r.size();
            if (n > 1 && r.front().lat == r.back().lat && r.front().lon == r.back().lon) --n;
            return n;
        };
        if (distinct(poly.exterior) < 3)
            x.fail_at(poly_line, std::string(in_triangle ? "gml:Triangle" : "gml:Polygon") + " with " +
                                     std::to_string(poly.exterior.size()) + " points in its exterior ring; a ring needs 3");
        if (in_triangle) {
            if (distinct(poly.exterior) != 3)
                x.fail_at(poly_line, "gml:Triangle with " + std::to_string(distinct(poly.exterior)) + " corners");
            if (relief >= 0) {
                Triangle t{{poly.exterior[0], poly.exterior[1], poly.exterior[2]}};
                out.reliefs[std::size_t(relief)].triangles.push_back(t);
                return;
            }
        }
        if (auto* v = target_vector()) v->push_back(std::move(poly));
    }
};

File run(XmlStream x, const std::string& path) {
    File out;
    out.path = path;
    out.encoding = x.encoding();
    Parser p(x, out);
    const bool any = stream_document(x, p);
    if (!any) throw InputError(path + ": no XML element");
    return out;
}

}  // namespace

std::string nothing_to_read(const File& f) {
    if (!(f.buildings.empty() && f.reliefs.empty() && f.water_bodies.empty())) return {};
    std::string others;
    for (const auto& [k, n] : f.skipped) others += (others.empty() ? "" : ", ") + k + " (" + std::to_string(n) + ")";
    return f.path + ": no bldg:Building, dem:TINRelief or wtr:WaterBody" + (others.empty() ? "" : "; it has " + others) +
           " (the plateau reader takes buildings, terrain and water bodies)";
}

File parse_file(const std::string& path) { return run(XmlStream::open_file(path), path); }
File parse(std::string_view bytes, const std::string& name) { return run(XmlStream::open_memory(bytes, name), name); }

int epsg_of_srs_name(const std::string& srs) {
    // ".../EPSG/0/6697", "urn:ogc:def:crs:EPSG::6697", "EPSG:6697": the digits after the last ':' or '/'.
    std::string low;
    for (char c : srs) low += char(std::tolower(static_cast<unsigned char>(c)));
    if (low.find("epsg") == std::string::npos) return 0;
    const auto p = srs.find_last_of(":/");
    if (p == std::string::npos) return 0;
    long long n;
    return to_int(std::string_view(srs).substr(p + 1), n) && n > 0 && n < 1000000 ? int(n) : 0;
}

}  // namespace cmd::plateau
