// Parsed DM sheets -> CMD Dataset. See dm_dataset.hpp and SPEC 5.
#include "dm_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "cmdhub/error.hpp"

namespace cmd::dm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A sheet's rectangle in CMD axes (x = east, y = north), metres.
struct Rect {
    double x0, y0, x1, y1;
};

bool on_boundary(const Rect& r, const Node& p, double tol) {
    if (p.x < r.x0 - tol || p.x > r.x1 + tol || p.y < r.y0 - tol || p.y > r.y1 + tol) return false;
    return std::abs(p.x - r.x0) <= tol || std::abs(p.x - r.x1) <= tol || std::abs(p.y - r.y0) <= tol ||
           std::abs(p.y - r.y1) <= tol;
}

double dist(const Node& a, const Node& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// One sheet's frame: origin and unit, DM-FORMAT 1.6:
// north = SW_X + fracX + x * unit, east = SW_Y + fracY + y * unit.
struct Frame {
    double north0, east0, unit;
    Node node(const RawPoint& p) const {
        Node n;
        n.x = east0 + static_cast<double>(p.y) * unit;
        n.y = north0 + static_cast<double>(p.x) * unit;
        if (p.z) n.z = static_cast<double>(*p.z) * unit;
        return n;
    }
};

// A line piece waiting to be joined across sheet edges.
struct Piece {
    Ring pts;
    Feature f;
    int sheet = 0;
};

struct Chain {
    Ring pts;
    std::vector<int> members;
    bool closed = false;
};

// Joins pieces whose end points coincide on an edge shared by two of the
// sheets read together. `compatible` says whether two pieces may be joined.
template <class Compatible>
std::vector<Chain> join_pieces(const std::vector<Piece>& pieces, const std::vector<Rect>& rects, double tol,
                               Compatible compatible) {
    const auto on_shared_edge = [&](const Node& p, int sheet) {
        if (!on_boundary(rects[static_cast<std::size_t>(sheet)], p, tol)) return false;
        for (std::size_t r = 0; r < rects.size(); ++r)
            if (static_cast<int>(r) != sheet && on_boundary(rects[r], p, tol)) return true;
        return false;
    };
    using Key = std::pair<std::int64_t, std::int64_t>;
    const auto key = [&](const Node& p) {
        return Key{static_cast<std::int64_t>(std::floor(p.x / tol)), static_cast<std::int64_t>(std::floor(p.y / tol))};
    };
    // End points on shared edges, by tolerance cell: (piece, 0 = front / 1 = back).
    std::map<Key, std::vector<std::pair<int, int>>> ends;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const Piece& pc = pieces[i];
        if (pc.pts.size() < 2) continue;
        for (int e = 0; e < 2; ++e) {
            const Node& p = e == 0 ? pc.pts.front() : pc.pts.back();
            if (on_shared_edge(p, pc.sheet)) ends[key(p)].push_back({static_cast<int>(i), e});
        }
    }
    std::vector<char> used(pieces.size(), 0);
    const auto find = [&](const Node& p, int from) -> std::pair<int, int> {
        const Key k = key(p);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                auto it = ends.find({k.first + dx, k.second + dy});
                if (it == ends.end()) continue;
                for (auto [j, e] : it->second) {
                    if (used[static_cast<std::size_t>(j)]) continue;
                    const Piece& q = pieces[static_cast<std::size_t>(j)];
                    const Node& qe = e == 0 ? q.pts.front() : q.pts.back();
                    if (dist(qe, p) <= tol && compatible(pieces[static_cast<std::size_t>(from)], q)) return {j, e};
                }
            }
        return {-1, 0};
    };

    std::vector<Chain> chains;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (used[i]) continue;
        used[i] = 1;
        Chain c;
        c.pts = pieces[i].pts;
        c.members.push_back(static_cast<int>(i));
        const auto is_closed = [&] { return c.pts.size() > 2 && dist(c.pts.front(), c.pts.back()) <= tol; };
        int tail = static_cast<int>(i), head = static_cast<int>(i);
        // Extend at the back, then at the front.
        while (!is_closed() && on_shared_edge(c.pts.back(), pieces[static_cast<std::size_t>(tail)].sheet)) {
            auto [j, e] = find(c.pts.back(), tail);
            if (j < 0) break;
            used[static_cast<std::size_t>(j)] = 1;
            Ring q = pieces[static_cast<std::size_t>(j)].pts;
            if (e == 1) std::reverse(q.begin(), q.end());
            c.pts.insert(c.pts.end(), q.begin() + 1, q.end());
            c.members.push_back(j);
            tail = j;
        }
        while (!is_closed() && on_shared_edge(c.pts.front(), pieces[static_cast<std::size_t>(head)].sheet)) {
            auto [j, e] = find(c.pts.front(), head);
            if (j < 0) break;
            used[static_cast<std::size_t>(j)] = 1;
            Ring q = pieces[static_cast<std::size_t>(j)].pts;
            if (e == 0) std::reverse(q.begin(), q.end());
            c.pts.insert(c.pts.begin(), q.begin(), q.end() - 1);
            c.members.insert(c.members.begin(), j);
            head = j;
        }
        c.closed = is_closed();
        if (c.closed) c.pts.back() = c.pts.front();
        chains.push_back(std::move(c));
    }
    return chains;
}

// Perimeter coordinate of a point on the rectangle's boundary, counter-clockwise
// from the south-west corner.
double perimeter_t(const Rect& r, const Node& p) {
    const double w = r.x1 - r.x0, h = r.y1 - r.y0;
    const double d[4] = {std::abs(p.y - r.y0), std::abs(p.x - r.x1), std::abs(p.y - r.y1), std::abs(p.x - r.x0)};
    const int side = static_cast<int>(std::min_element(d, d + 4) - d);
    switch (side) {
        case 0: return std::clamp(p.x - r.x0, 0.0, w);
        case 1: return w + std::clamp(p.y - r.y0, 0.0, h);
        case 2: return w + h + std::clamp(r.x1 - p.x, 0.0, w);
        default: return 2 * w + h + std::clamp(r.y1 - p.y, 0.0, h);
    }
}

// Closes an outline clipped at the rectangle's edge along the edge: of the
// two ways round the boundary, the one enclosing the smaller area (a building
// is small next to a sheet).
Ring close_along_edge(const Ring& open, const Rect& r) {
    const double w = r.x1 - r.x0, h = r.y1 - r.y0, per = 2 * (w + h);
    const Node corners[4] = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
    const double tc[4] = {0, w, w + h, 2 * w + h};
    const double te = perimeter_t(r, open.back()), ts = perimeter_t(r, open.front());
    const auto walk = [&](bool ccw) {
        Ring ring = open;
        // Corners passed going from the end point to the start point.
        const double span = ccw ? std::fmod(ts - te + per, per) : std::fmod(te - ts + per, per);
        std::vector<std::pair<double, int>> passed;
        for (int k = 0; k < 4; ++k) {
            const double along = ccw ? std::fmod(tc[k] - te + per, per) : std::fmod(te - tc[k] + per, per);
            if (along > 1e-9 && along < span - 1e-9) passed.push_back({along, k});
        }
        std::sort(passed.begin(), passed.end());
        for (auto& [a, k] : passed) {
            Node c = corners[k];
            c.z = open.back().z;
            ring.push_back(c);
        }
        ring.push_back(open.front());
        return ring;
    };
    Ring a = walk(true), b = walk(false);
    return std::abs(signed_area(a)) <= std::abs(signed_area(b)) ? a : b;
}

// Counter-clockwise outer rings (RFC 7946 order, which GeoJSON writers keep).
void orient(Ring& ring, bool ccw) {
    if ((signed_area(ring) > 0) != ccw) std::reverse(ring.begin(), ring.end());
}

void close_ring(Ring& ring) {
    if (!ring.empty() && (ring.front().x != ring.back().x || ring.front().y != ring.back().y))
        ring.push_back(ring.front());
}

// E3 circle / E4 arc through three points (DM-FORMAT 1.5), densified so that
// no step exceeds `step` radians; the three given points stay vertices.
struct Arc {
    Ring pts;
    bool ok = false;
    double cx = 0, cy = 0, r = 0;
};
Arc densify(const Node& p1, const Node& p2, const Node& p3, bool full_circle, double step) {
    Arc a;
    const double ax = p1.x, ay = p1.y, bx = p2.x, by = p2.y, qx = p3.x, qy = p3.y;
    const double d = 2 * (ax * (by - qy) + bx * (qy - ay) + qx * (ay - by));
    const double scale = std::max({std::abs(bx - ax), std::abs(by - ay), std::abs(qx - ax), std::abs(qy - ay)});
    if (std::abs(d) <= 1e-12 * scale * scale || scale == 0) {
        a.pts = {p1, p2, p3};  // collinear: kept as the polyline through the points
        if (full_circle) a.pts.push_back(p1);
        return a;
    }
    // Circumcentre of the three points.
    const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by, q2 = qx * qx + qy * qy;
    a.cx = (a2 * (by - qy) + b2 * (qy - ay) + q2 * (ay - by)) / d;
    a.cy = (a2 * (qx - bx) + b2 * (ax - qx) + q2 * (bx - ax)) / d;
    a.r = std::hypot(ax - a.cx, ay - a.cy);
    a.ok = true;
    const auto ang = [&](const Node& p) { return std::atan2(p.y - a.cy, p.x - a.cx); };
    const auto ccw_from = [](double from, double to) {
        double v = std::fmod(to - from, 2 * kPi);
        return v < 0 ? v + 2 * kPi : v;
    };
    const double t1 = ang(p1), t2 = ang(p2), t3 = ang(p3);
    const bool ccw = ccw_from(t1, t2) < ccw_from(t1, t3);
    std::vector<std::pair<const Node*, const Node*>> legs = {{&p1, &p2}, {&p2, &p3}};
    if (full_circle) legs.push_back({&p3, &p1});
    a.pts.push_back(p1);
    for (auto [s, e] : legs) {
        const double ts = ang(*s), te = ang(*e);
        const double span = ccw ? ccw_from(ts, te) : -ccw_from(te, ts);
        const int n = std::max(1, static_cast<int>(std::ceil(std::abs(span) / step)));
        for (int k = 1; k < n; ++k) {
            const double t = ts + span * k / n;
            Node m;
            m.x = a.cx + a.r * std::cos(t);
            m.y = a.cy + a.r * std::sin(t);
            m.z = s->z;
            a.pts.push_back(m);
        }
        a.pts.push_back(*e);
    }
    return a;
}

std::string code_layer_name(int code) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "code_%04d", code);
    return buf;
}

const char* geometry_word(GeometryType g) {
    switch (g) {
        case GeometryType::Point: return "point";
        case GeometryType::Polyline: return "polyline";
        default: return "polygon";
    }
}

bool is_contour(int code) { return code >= 7101 && code <= 7108; }
bool is_building(int code) { return code >= 3001 && code <= 3004; }
// 7301-7309 基準点 (control points), 7311/7312 標高点 (spot heights), DM-FORMAT 2.2.
const char* elevation_point_class(int code) {
    if (code >= 7301 && code <= 7309) return "control_point";
    if (code >= 7311 && code <= 7319) return "spot_height";
    return nullptr;
}
// 図形区分 31 on a building: 中庭線, an inner ring (DM-FORMAT 1.5, unverified).
constexpr int kCourtyardFigure = 31;

}  // namespace

const char* building_type(int code) {
    switch (code) {
        case 3001: return "ordinary";
        case 3002: return "solid";
        case 3003: return "shed_ordinary";
        case 3004: return "shed_solid";
        default: return "";
    }
}

const char* contour_kind(int code) {
    switch (code) {
        case 7101: return "index";
        case 7102: return "main";
        case 7103: return "auxiliary";
        case 7104: return "special_auxiliary";
        case 7105: return "depression_index";
        case 7106: return "depression_main";
        case 7107: return "depression_auxiliary";
        case 7108: return "depression_special_auxiliary";
        default: return "";
    }
}

int plane_rectangular_epsg(int zone, bool jgd2000) {
    if (zone < 1 || zone > 19) return 0;
    return (jgd2000 ? 2442 : 6668) + zone;
}

int zone_of(const std::string& s) {
    if (s.size() < 2 || s[0] < '0' || s[0] > '9' || s[1] < '0' || s[1] > '9') return 0;
    const int z = (s[0] - '0') * 10 + (s[1] - '0');
    return z >= 1 && z <= 19 ? z : 0;
}

Dataset to_dataset(const std::vector<File>& files, const MapOptions& opt, MapStats& st) {
    Dataset ds;
    const double tol = opt.join_tolerance;
    const double step = std::max(opt.arc_step_deg, 0.01) * kPi / 180.0;

    // Sheets, their frames and rectangles, and the zone they share.
    std::vector<Rect> rects;
    std::vector<Frame> frames;
    std::vector<std::string> sheet_file;
    int zone = opt.zone;
    std::string zone_from;
    for (const File& f : files) {
        for (const Sheet& s : f.sheets) {
            const SheetHeader& h = s.header;
            Frame fr{static_cast<double>(h.sw_x) + h.frac_x, static_cast<double>(h.sw_y) + h.frac_y, h.unit_m};
            frames.push_back(fr);
            rects.push_back(Rect{fr.east0, fr.north0, static_cast<double>(h.ne_y) + h.frac_y,
                                 static_cast<double>(h.ne_x) + h.frac_x});
            sheet_file.push_back(f.path);
            if (opt.zone == 0) {
                int z = zone_of(h.sheet_id);
                if (z == 0) z = zone_of(std::filesystem::path(f.path).filename().string());
                if (z != 0 && zone != 0 && z != zone)
                    throw InputError(f.path + ": record " + std::to_string(h.record) + ": sheet " + h.sheet_id +
                                     " is in plane rectangular zone " + std::to_string(z) + ", but " + zone_from +
                                     " is in zone " + std::to_string(zone) + "; sheets of one Dataset share a zone");
                if (z != 0 && zone == 0) {
                    zone = z;
                    zone_from = f.path;
                }
            }
        }
    }
    st.zone = zone;
    ds.meta.crs_epsg = plane_rectangular_epsg(zone, opt.jgd2000);
    ds.meta.units = "m";

    std::vector<Feature> contours_done, points, annotations, buildings;
    std::vector<Piece> contour_pieces, building_pieces;
    std::vector<Piece> courtyards;
    std::map<int, std::map<GeometryType, std::vector<Feature>>> by_code;

    int sheet_index = 0;
    for (const File& f : files) {
        const std::string fname = std::filesystem::path(f.path).filename().string();
        for (const Sheet& s : f.sheets) {
            const Frame& fr = frames[static_cast<std::size_t>(sheet_index)];
            for (const Element& el : s.elements) {
                ++st.elements;
                if (el.type == 8) {
                    ++st.attribute_elements;
                    continue;
                }
                Feature base;
                auto& at = base.attributes;
                at["code"] = std::int64_t{el.code};
                at["figure_kind"] = std::int64_t{el.figure_kind};
                at["data_kind"] = std::int64_t{el.data_kind};
                at["attr_value"] = el.attr_value ? AttributeValue{*el.attr_value} : AttributeValue{};
                at["element_id"] = std::int64_t{el.element_id};
                at["hierarchy_level"] = std::int64_t{el.level};
                at["break_kind"] = std::int64_t{el.break_kind};
                at["element_type"] = std::int64_t{el.type};
                at["sheet"] = s.header.sheet_id;
                at["source_file"] = fname;
                at["record"] = std::int64_t{el.record};

                Ring nodes;
                nodes.reserve(el.points.size());
                for (const RawPoint& p : el.points) nodes.push_back(fr.node(p));

                // E3 / E4: kept with centre and radius, densified to a line.
                if (el.type == 3 || el.type == 4) {
                    Arc a = densify(nodes[0], nodes[1], nodes[2], el.type == 3, step);
                    nodes = std::move(a.pts);
                    at["shape"] = std::string(el.type == 3 ? "circle" : "arc");
                    at["center_x"] = a.ok ? AttributeValue{a.cx} : AttributeValue{};
                    at["center_y"] = a.ok ? AttributeValue{a.cy} : AttributeValue{};
                    at["radius"] = a.ok ? AttributeValue{a.r} : AttributeValue{};
                    ++(el.type == 3 ? st.circles : st.arcs);
                }

                if (el.type == 7) {
                    base.cls = "annotation";
                    at["text"] = el.text;
                    at["vertical"] = std::int64_t{el.vertical};
                    at["angle"] = std::int64_t{el.angle};
                    at["char_size"] = std::int64_t{el.char_size};
                    base.parts = {nodes};
                    annotations.push_back(std::move(base));
                    continue;
                }
                if (el.type == 5 && elevation_point_class(el.code)) {
                    for (Node n : nodes) {
                        Feature pf = base;
                        pf.cls = elevation_point_class(el.code);
                        if (!n.has_z() && el.attr_value) n.z = static_cast<double>(*el.attr_value) * fr.unit;
                        pf.attributes["z"] = n.has_z() ? AttributeValue{n.z} : AttributeValue{};
                        pf.parts = {{n}};
                        points.push_back(std::move(pf));
                    }
                    continue;
                }
                const bool line_like = el.type == 1 || el.type == 2 || el.type == 3 || el.type == 4;
                if (is_contour(el.code) && line_like) {
                    ++st.contours;
                    base.cls = "contour";
                    at["kind"] = std::string(contour_kind(el.code));
                    if (el.type == 1) close_ring(nodes);
                    // z from 属性数値 (DM-FORMAT 2.4); 0 is ambiguous and left unknown.
                    std::optional<double> z;
                    if (el.attr_value && *el.attr_value != 0) z = static_cast<double>(*el.attr_value) * fr.unit;
                    if (el.attr_value && *el.attr_value == 0) ++st.contours_zero_attr;
                    const bool vertex_z = !nodes.empty() && nodes.front().has_z();
                    // 3D records with one z along the whole line: that is the contour's z.
                    if (!z && vertex_z &&
                        std::all_of(nodes.begin(), nodes.end(), [&](const Node& n) { return n.z == nodes.front().z; }))
                        z = nodes.front().z;
                    if (opt.ignore_contour_z) {
                        z.reset();
                        for (Node& n : nodes) n.z = std::numeric_limits<double>::quiet_NaN();
                    } else if (z) {
                        for (Node& n : nodes)
                            if (!n.has_z()) n.z = *z;
                    }
                    at["z"] = z ? AttributeValue{*z} : AttributeValue{};
                    at["z_source"] = (z || (vertex_z && !opt.ignore_contour_z)) ? AttributeValue{std::string("sheet")}
                                                                                : AttributeValue{};
                    contour_pieces.push_back(Piece{std::move(nodes), std::move(base), sheet_index});
                    continue;
                }
                if (is_building(el.code) && (line_like)) {
                    base.cls = "building";
                    at["type"] = std::string(building_type(el.code));
                    at["height"] = AttributeValue{};
                    at["floors"] = AttributeValue{};
                    if (el.type == 1 || el.type == 3) close_ring(nodes);
                    const bool closed = nodes.size() > 3 && dist(nodes.front(), nodes.back()) <= tol;
                    if (closed) nodes.back() = nodes.front();
                    if (el.figure_kind == kCourtyardFigure && closed) {
                        courtyards.push_back(Piece{std::move(nodes), std::move(base), sheet_index});
                    } else if (closed) {
                        orient(nodes, true);
                        base.parts = {std::move(nodes)};
                        buildings.push_back(std::move(base));
                    } else {
                        ++st.building_fragments;
                        building_pieces.push_back(Piece{std::move(nodes), std::move(base), sheet_index});
                    }
                    continue;
                }
                // Everything else, by code and geometry.
                base.cls = code_layer_name(el.code);
                if (el.type == 1) {
                    close_ring(nodes);
                    orient(nodes, true);
                    base.parts = {std::move(nodes)};
                    by_code[el.code][GeometryType::Polygon].push_back(std::move(base));
                } else if (el.type == 5) {
                    for (const Node& n : nodes) {
                        Feature pf = base;
                        pf.parts = {{n}};
                        by_code[el.code][GeometryType::Point].push_back(std::move(pf));
                    }
                } else if (el.type == 6) {
                    // E6 方向: pairs (origin, direction point), one line per pair.
                    for (std::size_t k = 0; k + 1 < nodes.size(); k += 2) {
                        Feature pf = base;
                        pf.attributes["pair"] = static_cast<std::int64_t>(k / 2 + 1);
                        pf.parts = {{nodes[k], nodes[k + 1]}};
                        by_code[el.code][GeometryType::Polyline].push_back(std::move(pf));
                    }
                } else {
                    base.parts = {std::move(nodes)};
                    by_code[el.code][GeometryType::Polyline].push_back(std::move(base));
                }
            }
            ++sheet_index;
        }
    }

    // Contours cut at a shared sheet edge: joined when code and z agree.
    {
        auto chains = join_pieces(contour_pieces, rects, tol, [](const Piece& a, const Piece& b) {
            // z only: with --dmd.ignore-contour-z the stored value must not steer the join.
            return a.f.get_int("code") == b.f.get_int("code") && a.f.get_real("z") == b.f.get_real("z");
        });
        for (Chain& c : chains) {
            Feature f = contour_pieces[static_cast<std::size_t>(c.members.front())].f;
            if (c.members.size() > 1) {
                st.contour_fragments_joined += static_cast<std::int64_t>(c.members.size());
                std::string recs;
                for (int m : c.members) {
                    const Feature& pf = contour_pieces[static_cast<std::size_t>(m)].f;
                    if (!recs.empty()) recs += ",";
                    recs += *pf.get_text("source_file") + ":" + std::to_string(*pf.get_int("record"));
                }
                f.attributes["joined_records"] = recs;
            }
            f.attributes["joined_parts"] = static_cast<std::int64_t>(c.members.size());
            f.parts = {std::move(c.pts)};
            if (f.get_real("z")) ++st.contours_with_z;
            else ++st.contours_without_z;
            contours_done.push_back(std::move(f));
        }
    }

    // Building outlines clipped at a sheet edge: joined across shared edges,
    // then closed along the outer edge of the sheets they lie in.
    {
        auto chains = join_pieces(building_pieces, rects, tol, [](const Piece& a, const Piece& b) {
            return a.f.get_int("code") == b.f.get_int("code");
        });
        for (Chain& c : chains) {
            Feature f = building_pieces[static_cast<std::size_t>(c.members.front())].f;
            f.attributes["joined_parts"] = static_cast<std::int64_t>(c.members.size());
            if (c.members.size() > 1) ++st.buildings_joined;
            Ring ring = std::move(c.pts);
            std::int64_t clipped = 0;
            if (!c.closed) {
                Rect box{1e300, 1e300, -1e300, -1e300};
                for (int m : c.members) {
                    const Rect& r = rects[static_cast<std::size_t>(building_pieces[static_cast<std::size_t>(m)].sheet)];
                    box = Rect{std::min(box.x0, r.x0), std::min(box.y0, r.y0), std::max(box.x1, r.x1),
                               std::max(box.y1, r.y1)};
                }
                if (ring.size() >= 2 && on_boundary(box, ring.front(), tol) && on_boundary(box, ring.back(), tol)) {
                    ring = close_along_edge(ring, box);
                    ++st.buildings_closed_on_edge;
                    clipped = 1;
                } else {
                    close_ring(ring);  // an open outline away from any edge: closed straight, and counted
                    ++st.buildings_closed_straight;
                    clipped = 2;
                }
            }
            f.attributes["clipped"] = clipped;
            orient(ring, true);
            f.parts = {std::move(ring)};
            buildings.push_back(std::move(f));
        }
    }
    // Courtyards (図形区分 31) become holes of the building holding them.
    for (Piece& c : courtyards) {
        ++st.courtyards;
        const Node& p = c.pts.front();
        bool placed = false;
        for (Feature& b : buildings) {
            if (b.parts.size() >= 1 && contains({b.parts[0]}, p.x, p.y)) {
                orient(c.pts, false);
                b.parts.push_back(c.pts);
                placed = true;
                break;
            }
        }
        if (!placed) {
            // No building around it: kept as a building of its own, and counted.
            ++st.courtyards_unmatched;
            orient(c.pts, true);
            c.f.parts = {c.pts};
            c.f.attributes["clipped"] = std::int64_t{0};
            c.f.attributes["joined_parts"] = std::int64_t{1};
            buildings.push_back(std::move(c.f));
        }
    }
    std::int64_t next_id = 1;
    for (Feature& b : buildings) {
        b.attributes["building_id"] = next_id++;
        if (!b.attributes.count("clipped")) b.attributes["clipped"] = std::int64_t{0};
        if (!b.attributes.count("joined_parts")) b.attributes["joined_parts"] = std::int64_t{1};
    }
    st.buildings = static_cast<std::int64_t>(buildings.size());

    const auto put = [&](const std::string& name, GeometryType g, std::vector<Feature>&& fs) {
        if (fs.empty()) return;
        ShapeLayer& l = ds.shape(name, g);
        l.features = std::move(fs);
    };
    put("contours", GeometryType::Polyline, std::move(contours_done));
    put("elevation_points", GeometryType::Point, std::move(points));
    put("buildings", GeometryType::Polygon, std::move(buildings));
    put("annotations", GeometryType::Point, std::move(annotations));
    for (auto& [code, geoms] : by_code) {
        for (auto& [g, fs] : geoms) {
            // One geometry per layer: a code with several gets one layer each.
            const std::string name =
                geoms.size() == 1 ? code_layer_name(code) : code_layer_name(code) + "_" + geometry_word(g);
            put(name, g, std::move(fs));
        }
    }
    return ds;
}

}  // namespace cmd::dm
