// ContourElevationInference: paper 2.(1)a steps (a)-(c), SPEC 6.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include "cmdhub/terrain/contour_inference.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"

namespace cmd::terrain {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

InferenceMode inference_mode_from_string(const std::string& s) {
    if (s == "paper") return InferenceMode::Paper;
    if (s == "extended") return InferenceMode::Extended;
    throw OptionError("inference: unknown mode '" + s + "' (valid: paper, extended)");
}
const char* to_string(InferenceMode m) { return m == InferenceMode::Paper ? "paper" : "extended"; }

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct P {
    double x, y;
};
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BSeg = bg::model::segment<BPoint>;
using BBox = bg::model::box<BPoint>;
struct SegValue {
    BSeg seg;
    std::uint32_t line, index;
};
struct SegIndexable {
    using result_type = const BSeg&;
    const BSeg& operator()(const SegValue& v) const { return v.seg; }
};
struct SegEqual {
    bool operator()(const SegValue& a, const SegValue& b) const { return a.line == b.line && a.index == b.index; }
};
using SegTree = bgi::rtree<SegValue, bgi::rstar<16>, SegIndexable, SegEqual>;

// Level classes from the `kind` attribute (cmd_schema/layers.md).
enum class Kind { Unknown, Main, Index, Auxiliary };

struct Line {
    std::vector<P> pts;
    std::vector<std::size_t> features;
    Kind kind = Kind::Unknown;
    bool depression = false;
    bool closed = false;
    double z = kNaN;
    bool from_sheet = false;
    bool contested = false;    // rules disagreed: never label
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    std::vector<double> cand;  // extended: candidate levels from points (empty = any)
    bool labelled() const { return !std::isnan(z); }
    bool counted() const { return kind != Kind::Auxiliary; }
};

double dist2(P a, P b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// Closest point to p on segment a-b.
P closest_on_segment(P p, P a, P b) {
    const double ux = b.x - a.x, uy = b.y - a.y, l2 = ux * ux + uy * uy;
    double t = l2 > 0 ? ((p.x - a.x) * ux + (p.y - a.y) * uy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    return {a.x + t * ux, a.y + t * uy};
}

// Parameter t along p0-p1 where it crosses q0-q1 (proper or touching), or -1.
double crossing_t(P p0, P p1, P q0, P q1) {
    const double rx = p1.x - p0.x, ry = p1.y - p0.y, sx = q1.x - q0.x, sy = q1.y - q0.y;
    const double den = rx * sy - ry * sx;
    if (den == 0) return -1;  // parallel: a collinear touch is not a crossing we can order
    const double qpx = q0.x - p0.x, qpy = q0.y - p0.y;
    const double t = (qpx * sy - qpy * sx) / den, u = (qpx * ry - qpy * rx) / den;
    if (t < 0 || t > 1 || u < 0 || u > 1) return -1;
    return t;
}

BPoint bp(P p) { return BPoint(p.x, p.y); }

bool near_multiple(double z, double step, double tol, double* k = nullptr) {
    const double m = std::round(z / step);
    if (k) *k = m;
    return std::abs(z - m * step) <= tol;
}

Kind kind_of(const Feature& f, bool* depression) {
    auto k = f.get_text("kind");
    *depression = false;
    if (!k) return Kind::Unknown;
    std::string s = *k;
    if (s.rfind("depression_", 0) == 0) { *depression = true; s = s.substr(11); }
    if (s == "index") return Kind::Index;
    if (s == "main") return Kind::Main;
    if (s == "auxiliary" || s == "special_auxiliary") return Kind::Auxiliary;
    return Kind::Unknown;
}

// z stored with a contour: attribute `z`, else a common node z.
double stored_z(const Feature& f) {
    if (auto z = f.get_real("z"); z && std::isfinite(*z)) return *z;
    double z = kNaN;
    for (const auto& part : f.parts)
        for (const auto& n : part) {
            if (!n.has_z()) return kNaN;
            if (std::isnan(z)) z = n.z;
            else if (n.z != z) return kNaN;
        }
    return z;
}

class ContourElevationInference {
public:
    ContourElevationInference(ShapeLayer& layer, const ShapeLayer* points, const InferenceOptions& o,
                              const std::vector<double>* truth)
        : layer_(layer), points_(points), o_(o), truth_(truth) {}

    InferenceResult run();

private:
    void prepare();
    void choose_dz();
    void build_all_index();
    void build_labelled_index();
    bool level_fits_kind(const Line& l, double z) const;
    std::vector<double> level_candidates_for_point(const Line& l, double zp, bool on_line) const;
    void step_a();
    void resolve_nesting();
    std::size_t pass_bc(bool upward, std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad);
    bool nearest_labelled(std::uint32_t i, bool lower, std::uint32_t& j, P& pi, P& pj, double& d) const;
    bool crossings(P a, P b, std::uint32_t skip_a, std::uint32_t skip_b,
                   std::vector<std::pair<double, std::uint32_t>>& hits) const;
    std::size_t pass_adjacency(std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad);
    std::size_t apply(std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad,
                      std::size_t* counter);
    void write_back();
    double bbox_dist(const Line& a, const Line& b) const {
        const double dx = std::max({0.0, a.xmin - b.xmax, b.xmin - a.xmax});
        const double dy = std::max({0.0, a.ymin - b.ymax, b.ymin - a.ymax});
        return std::hypot(dx, dy);
    }

    ShapeLayer& layer_;
    const ShapeLayer* points_;
    InferenceOptions o_;
    const std::vector<double>* truth_;
    InferenceResult r_;
    std::vector<Line> lines_;
    std::vector<std::int64_t> feature_line_;  // feature -> line (-1: not a contour we use)
    bool has_kinds_ = false, has_index_ = false;
    double dz_ = 0;
    SegTree all_, lab_;
    // Dirty tracking for (b): best distance found at the last attempt, per direction.
    std::vector<double> best_down_, best_up_;
    std::vector<char> done_down_, done_up_;
    std::vector<std::uint32_t> fresh_;  // labelled in the last pass
};

void ContourElevationInference::prepare() {
    r_.features = layer_.features.size();
    feature_line_.assign(layer_.features.size(), -1);
    struct Piece {
        std::vector<P> pts;
        std::size_t feature;
        Kind kind;
        bool depression;
        double z;
    };
    std::vector<Piece> pieces;
    std::map<std::vector<std::int64_t>, std::size_t> seen;  // canonical vertex key -> piece
    std::vector<std::int64_t> dup_of(layer_.features.size(), -1);
    for (std::size_t f = 0; f < layer_.features.size(); ++f) {
        const Feature& feat = layer_.features[f];
        if (feat.parts.empty() || feat.parts[0].size() < 2) continue;
        Piece pc;
        pc.feature = f;
        pc.kind = kind_of(feat, &pc.depression);
        if (pc.kind != Kind::Unknown) has_kinds_ = true;
        if (pc.kind == Kind::Index) has_index_ = true;
        pc.z = stored_z(feat);
        // A multi-part contour feature is taken part by part as one chain.
        for (const auto& part : feat.parts)
            for (const auto& n : part)
                if (pc.pts.empty() || pc.pts.back().x != n.x || pc.pts.back().y != n.y) pc.pts.push_back({n.x, n.y});
        if (pc.pts.size() < 2) continue;
        // Duplicates, either direction: key on the vertices rounded to 1 mm.
        std::vector<std::int64_t> k1, k2;
        for (auto& p : pc.pts) { k1.push_back(std::llround(p.x * 1000)); k1.push_back(std::llround(p.y * 1000)); }
        for (auto it = pc.pts.rbegin(); it != pc.pts.rend(); ++it) {
            k2.push_back(std::llround(it->x * 1000)); k2.push_back(std::llround(it->y * 1000));
        }
        const auto& key = std::min(k1, k2);
        if (auto it = seen.find(key); it != seen.end()) {
            dup_of[f] = std::int64_t(pieces[it->second].feature);
            ++r_.duplicates_dropped;
            continue;
        }
        seen.emplace(key, pieces.size());
        pieces.push_back(std::move(pc));
    }

    // Join at end points: cluster the ends within the tolerance (a hash grid
    // of cell = tolerance); a cluster of exactly two ends joins them. Three or
    // more ends at one place are ambiguous and stay apart.
    const double tol = std::max(o_.join_tolerance, 1e-9);
    const std::size_t ne = pieces.size() * 2;
    std::vector<std::size_t> parent(ne);
    std::iota(parent.begin(), parent.end(), 0);
    std::function<std::size_t(std::size_t)> find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    auto end_pt = [&](std::size_t e) { return e % 2 ? pieces[e / 2].pts.back() : pieces[e / 2].pts.front(); };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
    auto cell_key = [&](std::int64_t cx, std::int64_t cy) { return cx * 73856093LL ^ cy * 19349663LL; };
    for (std::size_t e = 0; e < ne; ++e) {
        P p = end_pt(e);
        cells[cell_key(std::int64_t(std::floor(p.x / tol)), std::int64_t(std::floor(p.y / tol)))].push_back(e);
    }
    for (std::size_t e = 0; e < ne; ++e) {
        P p = end_pt(e);
        const auto cx = std::int64_t(std::floor(p.x / tol)), cy = std::int64_t(std::floor(p.y / tol));
        for (int ox = -1; ox <= 1; ++ox)
            for (int oy = -1; oy <= 1; ++oy) {
                auto it = cells.find(cell_key(cx + ox, cy + oy));
                if (it == cells.end()) continue;
                for (std::size_t e2 : it->second)
                    if (e2 != e && dist2(p, end_pt(e2)) <= tol * tol) parent[find(e)] = find(e2);
            }
    }
    std::unordered_map<std::size_t, std::vector<std::size_t>> clusters;
    for (std::size_t e = 0; e < ne; ++e) clusters[find(e)].push_back(e);
    std::vector<std::int64_t> mate(ne, -1);  // the end joined to this end
    for (auto& [root, ends] : clusters) {
        if (ends.size() != 2) continue;
        const Piece &a = pieces[ends[0] / 2], &b = pieces[ends[1] / 2];
        // Join only what can be one contour: same kind, no conflicting stored z.
        if (a.kind != b.kind || a.depression != b.depression) continue;
        if (!std::isnan(a.z) && !std::isnan(b.z) && a.z != b.z) continue;
        mate[ends[0]] = std::int64_t(ends[1]);
        mate[ends[1]] = std::int64_t(ends[0]);
    }
    // Walk the chains of pieces.
    std::vector<char> used(pieces.size(), 0);
    auto make_line = [&](std::size_t start_piece, bool start_reversed) {
        Line L;
        std::size_t pc = start_piece;
        bool rev = start_reversed;
        L.kind = pieces[pc].kind;
        L.depression = pieces[pc].depression;
        while (true) {
            used[pc] = 1;
            const auto& pts = pieces[pc].pts;
            const std::size_t first = L.pts.empty() ? 0 : 1;  // shared end point once
            if (!rev) for (std::size_t k = first; k < pts.size(); ++k) L.pts.push_back(pts[k]);
            else for (std::size_t k = first; k < pts.size(); ++k) L.pts.push_back(pts[pts.size() - 1 - k]);
            L.features.push_back(pieces[pc].feature);
            if (!std::isnan(pieces[pc].z)) L.z = pieces[pc].z;
            const std::size_t exit_end = 2 * pc + (rev ? 0 : 1);
            const std::int64_t m = mate[exit_end];
            if (m < 0) break;
            const std::size_t npc = std::size_t(m) / 2;
            if (npc == pc && std::size_t(m) != exit_end) { L.closed = true; break; }  // its own other end
            if (used[npc]) { L.closed = true; break; }  // back at the start
            if (pc != npc) ++r_.joins;
            pc = npc;
            rev = (std::size_t(m) % 2) == 1;  // entered at its back end: walk it backwards
        }
        if (dist2(L.pts.front(), L.pts.back()) <= tol * tol) L.closed = true;
        if (L.closed && dist2(L.pts.front(), L.pts.back()) > 0) L.pts.push_back(L.pts.front());
        L.from_sheet = !std::isnan(L.z);
        L.xmin = L.xmax = L.pts[0].x;
        L.ymin = L.ymax = L.pts[0].y;
        for (auto& p : L.pts) {
            L.xmin = std::min(L.xmin, p.x); L.xmax = std::max(L.xmax, p.x);
            L.ymin = std::min(L.ymin, p.y); L.ymax = std::max(L.ymax, p.y);
        }
        for (std::size_t f : L.features) feature_line_[f] = std::int64_t(lines_.size());
        lines_.push_back(std::move(L));
    };
    // Chains with a free end first (start there), then cycles.
    for (std::size_t pc = 0; pc < pieces.size(); ++pc) {
        if (used[pc]) continue;
        if (mate[2 * pc] < 0) make_line(pc, false);
        else if (mate[2 * pc + 1] < 0) make_line(pc, true);
    }
    for (std::size_t pc = 0; pc < pieces.size(); ++pc)
        if (!used[pc]) make_line(pc, false);
    for (std::size_t f = 0; f < dup_of.size(); ++f)
        if (dup_of[f] >= 0) {
            const auto l = feature_line_[std::size_t(dup_of[f])];
            feature_line_[f] = l;
            if (l >= 0 && std::isnan(lines_[std::size_t(l)].z)) {
                // A duplicate that carries z labels its twin.
                const double z = stored_z(layer_.features[f]);
                if (!std::isnan(z)) { lines_[std::size_t(l)].z = z; lines_[std::size_t(l)].from_sheet = true; }
            }
        }
    r_.contours = lines_.size();
    for (auto& l : lines_)
        if (!l.from_sheet) ++r_.n0;
}

void ContourElevationInference::choose_dz() {
    if (o_.dz != 0) {
        if (!(o_.dz > 0) || !std::isfinite(o_.dz))
            throw OptionError("inference: dz must be a positive number of metres (got " + std::to_string(o_.dz) + ")");
        dz_ = o_.dz;
        r_.dz_source = "option";
    } else if (double e = estimate_contour_interval(layer_, o_.index_every); e > 0) {
        dz_ = e;
        r_.dz_source = "contours";
    } else if (o_.map_level_dz > 0) {
        dz_ = o_.map_level_dz;
        r_.dz_source = "map level";
    } else if (r_.n0 > 0) {
        throw InputError("inference: the contour interval dz is unknown (no contours carry z and the map level "
                         "gives none); give it with --dmd.dz");
    }
    r_.dz = dz_;
}

void ContourElevationInference::build_all_index() {
    std::vector<SegValue> v;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        if (!lines_[i].counted()) continue;
        for (std::uint32_t k = 0; k + 1 < lines_[i].pts.size(); ++k)
            v.push_back({BSeg(bp(lines_[i].pts[k]), bp(lines_[i].pts[k + 1])), i, k});
    }
    all_ = SegTree(v);  // packing construction
}

void ContourElevationInference::build_labelled_index() {
    std::vector<SegValue> v;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        if (!lines_[i].counted() || !lines_[i].labelled()) continue;
        for (std::uint32_t k = 0; k + 1 < lines_[i].pts.size(); ++k)
            v.push_back({BSeg(bp(lines_[i].pts[k]), bp(lines_[i].pts[k + 1])), i, k});
    }
    lab_ = SegTree(v);
}

// Index contours lie on multiples of index_every x dz, main ones off them.
// Only used when the layer carries kinds at all.
bool ContourElevationInference::level_fits_kind(const Line& l, double z) const {
    double k;
    if (!near_multiple(z, dz_, 1e-6 * dz_, &k)) return false;
    if (!has_kinds_ || !has_index_ || o_.index_every <= 1) return true;
    const bool on_index = std::llround(k) % o_.index_every == 0;
    if (l.kind == Kind::Index) return on_index;
    if (l.kind == Kind::Main) return !on_index;
    return true;
}

// The nearest contour to a point p lies next to p with no contour between
// (else that one would be nearer), so the terrain from p to it stays inside
// one interval: its level is the multiple of dz just below or just above z_p,
// or, when z_p is itself a level, that level or one dz either side (p may be
// a summit near no line of its own level). Only a point that lies on the
// contour (much nearer to it than to any other) takes the contour's level as
// its own.
std::vector<double> ContourElevationInference::level_candidates_for_point(const Line& l, double zp, bool on_line) const {
    std::vector<double> c;
    double k;
    if (near_multiple(zp, dz_, o_.level_tolerance, &k)) {
        if (on_line) c = {k * dz_};
        else c = {(k - 1) * dz_, k * dz_, (k + 1) * dz_};
    } else {
        c = {std::floor(zp / dz_) * dz_, std::ceil(zp / dz_) * dz_};
    }
    std::vector<double> out;
    for (double z : c)
        if (level_fits_kind(l, z)) out.push_back(z);
    return out;
}

void ContourElevationInference::step_a() {
    if (!points_) return;
    std::map<std::uint32_t, std::set<double>> proposed;
    std::map<std::uint32_t, std::vector<std::vector<double>>> ambiguous;
    struct At { double x, y, z; };
    std::map<std::uint32_t, std::vector<At>> ambiguous_at;
    for (const Feature& f : points_->features) {
        if (f.parts.empty() || f.parts[0].empty()) continue;
        const Node& n = f.parts[0][0];
        double zp = n.z;
        if (std::isnan(zp)) zp = f.get_real("z").value_or(kNaN);
        if (!std::isfinite(zp)) continue;
        // Two nearest segments: if the second belongs to another line at the
        // same distance, the nearest contour is ambiguous.
        std::vector<SegValue> near;
        const BPoint q(n.x, n.y);
        all_.query(bgi::nearest(q, 4), std::back_inserter(near));
        if (near.empty()) continue;
        std::map<std::uint32_t, double> by_line;
        for (auto& s : near) {
            const double d = bg::distance(q, s.seg);
            auto [it, fresh] = by_line.emplace(s.line, d);
            if (!fresh) it->second = std::min(it->second, d);
        }
        double best = std::numeric_limits<double>::infinity(), second = best;
        std::uint32_t bl = 0;
        for (auto& [line, d] : by_line)
            if (d < best) { second = best; best = d; bl = line; }
            else if (d < second) second = d;
        if (second - best <= 1e-6 * (1 + best)) continue;
        if (!std::isfinite(second)) {
            // Fewer than two lines among the 4 nearest segments: measure the next line properly.
            std::vector<SegValue> other;
            all_.query(bgi::nearest(q, 1) && bgi::satisfies([&](const SegValue& v) { return v.line != bl; }),
                       std::back_inserter(other));
            if (!other.empty()) second = bg::distance(q, other[0].seg);
        }
        Line& l = lines_[bl];
        const bool on_line = best <= o_.on_line_fraction * second;
        auto cand = level_candidates_for_point(l, zp, on_line);
        if (cand.size() == 1) proposed[bl].insert(cand[0]);
        else if (cand.size() >= 2) {
            ++r_.points_ambiguous;
            ambiguous[bl].push_back(cand);
            ambiguous_at[bl].push_back({n.x, n.y, zp});
        }
    }
    for (auto& [li, zs] : proposed) {
        Line& l = lines_[li];
        if (zs.size() != 1) { l.contested = true; ++r_.conflicts; continue; }
        const double z = *zs.begin();
        if (l.labelled()) {
            if (std::abs(l.z - z) > 1e-6 * dz_) { l.contested = !l.from_sheet; ++r_.conflicts; }
            continue;
        }
        l.z = z;
        ++r_.by_points;
        r_.points_used += 1;
        fresh_.push_back(li);
    }
    if (o_.mode != InferenceMode::Extended) return;
    // Extended: keep the two candidates as a constraint for later rules;
    // several points on one line intersect their sets.
    for (auto& [li, sets] : ambiguous) {
        Line& l = lines_[li];
        if (l.labelled() || l.contested) continue;
        std::vector<double> c = sets[0];
        for (auto& s : sets) {
            std::vector<double> keep;
            for (double z : c)
                if (std::find(s.begin(), s.end(), z) != s.end()) keep.push_back(z);
            c = keep;
        }
        if (c.empty()) { l.contested = true; ++r_.conflicts; continue; }
        l.cand = c;
        // Nesting: a point inside a closed ring with no other contour inside
        // lies on the ring's summit (or pit, for a depression contour), so the
        // ring is the level just below (above) the point. Only where the data
        // marks depressions (it carries kinds).
        if (!o_.rings_enclose_higher_ground || !has_kinds_ || !l.closed) continue;
        std::vector<P> ring = l.pts;
        auto inside = [&](P p) {
            bool in = false;
            for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++)
                if ((ring[a].y > p.y) != (ring[b].y > p.y) &&
                    p.x < (ring[b].x - ring[a].x) * (p.y - ring[a].y) / (ring[b].y - ring[a].y) + ring[a].x)
                    in = !in;
            return in;
        };
        bool all_in = true;
        double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
        for (const At& p : ambiguous_at[li]) {
            all_in = all_in && inside({p.x, p.y});
            zmin = std::min(zmin, p.z);
            zmax = std::max(zmax, p.z);
        }
        if (!all_in) continue;
        bool innermost = true;
        for (std::uint32_t m = 0; m < lines_.size() && innermost; ++m) {
            if (m == li || !lines_[m].counted()) continue;
            const Line& o = lines_[m];
            if (o.xmin < l.xmin || o.xmax > l.xmax || o.ymin < l.ymin || o.ymax > l.ymax) continue;
            if (inside(o.pts[0])) innermost = false;
        }
        if (!innermost) continue;
        // Inside a hill ring the ground is above the ring: keep the levels
        // below the points (above them for a depression contour).
        std::vector<double> side;
        for (double z : c)
            if (l.depression ? z > zmax + 1e-9 : z < zmin - 1e-9) side.push_back(z);
        if (side.size() != 1) continue;
        const double z = side[0];
        l.z = z;
        l.cand.clear();
        ++r_.by_nesting;
        fresh_.push_back(li);
    }
}

// The closest approach of l_i to the labelled contours on one side, found
// from l_i's vertices (a point query is much cheaper than a segment one):
// every 8th vertex first, then every vertex around the best of those. The
// pair may miss the exact closest pair by part of a segment, or a partner
// that is nearest only along a few vertices; neither matters for (c), whose
// count check holds along any segment between two labelled contours.
bool ContourElevationInference::nearest_labelled(std::uint32_t i, bool lower, std::uint32_t& j, P& pi, P& pj,
                                                 double& d) const {
    const Line& li = lines_[i];
    const double zi = li.z, eps = 1e-6 * dz_;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    bool found = false, none = false;
    std::vector<SegValue> out;
    const std::size_t nv = li.closed ? li.pts.size() - 1 : li.pts.size();
    auto probe = [&](std::size_t k) {
        out.clear();
        const BPoint q(li.pts[k].x, li.pts[k].y);
        lab_.query(bgi::nearest(q, 1) && bgi::satisfies([&](const SegValue& v) {
                       const double z = lines_[v.line].z;
                       return lower ? z < zi - eps : z > zi + eps;
                   }),
                   std::back_inserter(out));
        if (out.empty()) { none = true; return; }  // none in that direction at all
        const auto& v = out[0];
        const Line& lj = lines_[v.line];
        const P to = closest_on_segment(li.pts[k], lj.pts[v.index], lj.pts[v.index + 1]);
        const double dd = dist2(li.pts[k], to);
        if (dd < best) { best = dd; best_k = k; j = v.line; pi = li.pts[k]; pj = to; found = true; }
    };
    constexpr std::size_t stride = 8;
    for (std::size_t k = 0; k < nv && !none; k += stride) probe(k);
    if (none) return false;
    if (nv > stride) {
        const std::size_t c = best_k;
        for (std::size_t o = 1; o < stride; ++o) {
            if (c >= o) probe(c - o);
            else if (li.closed) probe(c + nv - o);
            if (c + o < nv) probe(c + o);
            else if (li.closed) probe(c + o - nv);
        }
    }
    d = std::sqrt(best);
    return found;
}

// Counted contours crossing a-b, ordered from a, excluding the contours at
// its ends (where they touch them at the ends). False when the segment is
// not clean: it meets its own end contours elsewhere, touches another contour
// at an end, or one contour crosses it twice.
bool ContourElevationInference::crossings(P a, P b, std::uint32_t skip_a, std::uint32_t skip_b,
                                          std::vector<std::pair<double, std::uint32_t>>& hits) const {
    hits.clear();
    std::vector<SegValue> out;
    const BSeg q(bp(a), bp(b));
    all_.query(bgi::intersects(q), std::back_inserter(out));
    const double len = std::sqrt(dist2(a, b));
    const double end_tol = len > 0 ? 1e-7 * std::max(1.0, len) / len + 1e-9 : 1;  // in t
    std::map<std::uint32_t, double> first_t;
    for (auto& v : out) {
        const Line& l = lines_[v.line];
        const double t = crossing_t(a, b, l.pts[v.index], l.pts[v.index + 1]);
        if (t < 0) {
            // Parallel overlap with our own end contours is harmless; with another it is not clean.
            if (v.line == skip_a || v.line == skip_b) continue;
            return false;
        }
        const bool at_a = t <= end_tol, at_b = t >= 1 - end_tol;
        if (v.line == skip_a && at_a) continue;
        if (v.line == skip_b && at_b) continue;
        if (v.line == skip_a || v.line == skip_b) return false;
        if (at_a || at_b) return false;
        auto [it, fresh] = first_t.emplace(v.line, t);
        // The same contour met again: fine only at a shared vertex (same t).
        if (!fresh && std::abs(it->second - t) > end_tol) return false;
    }
    for (auto& [line, t] : first_t) hits.push_back({t, line});
    std::sort(hits.begin(), hits.end());
    return true;
}

// Steps (b) and (c): from each labelled contour to its nearest labelled
// contour below (upward: above, extended mode), label the n contours that
// the closest-pair segment crosses when (n + 1) dz equals the difference.
std::size_t ContourElevationInference::pass_bc(bool upward, std::map<std::uint32_t, double>& proposals,
                                               std::set<std::uint32_t>& bad) {
    std::size_t attempts = 0;
    auto& best = upward ? best_up_ : best_down_;
    auto& done = upward ? done_up_ : done_down_;
    std::vector<std::pair<double, std::uint32_t>> hits;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        Line& li = lines_[i];
        if (!li.counted() || !li.labelled()) continue;
        if (done[i]) {
            // Only a contour labelled since the last attempt, nearer than the
            // last partner and on the searched side, can change the outcome.
            bool stale = false;
            for (std::uint32_t m : fresh_) {
                const Line& lm = lines_[m];
                if (m == i || !lm.counted()) continue;
                if (upward ? lm.z <= li.z : lm.z >= li.z) continue;
                if (bbox_dist(li, lm) <= best[i]) { stale = true; break; }
            }
            if (!stale) continue;
        }
        done[i] = 1;
        ++attempts;
        std::uint32_t j;
        P pi, pj;
        double d;
        if (!nearest_labelled(i, !upward, j, pi, pj, d)) { best[i] = std::numeric_limits<double>::infinity(); continue; }
        best[i] = d;
        if (d <= 0) continue;
        if (!crossings(pi, pj, i, j, hits)) continue;
        const double diff = std::abs(li.z - lines_[j].z);
        const double n_expected = diff / dz_ - 1;
        if (std::abs(n_expected - double(hits.size())) > 1e-6) continue;
        // The guard: every crossed contour must accept its level.
        bool ok = true;
        for (std::size_t k = 0; k < hits.size() && ok; ++k) {
            const Line& c = lines_[hits[k].second];
            const double z = upward ? li.z + double(k + 1) * dz_ : li.z - double(k + 1) * dz_;
            if (c.contested || !level_fits_kind(c, z)) ok = false;
            else if (c.labelled() && std::abs(c.z - z) > 1e-6 * dz_) ok = false;
            else if (!c.cand.empty() &&
                     std::none_of(c.cand.begin(), c.cand.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                ok = false;
        }
        if (!ok) { ++r_.conflicts; continue; }
        for (std::size_t k = 0; k < hits.size(); ++k) {
            const std::uint32_t c = hits[k].second;
            if (lines_[c].labelled()) continue;
            const double z = upward ? li.z + double(k + 1) * dz_ : li.z - double(k + 1) * dz_;
            auto [it, fresh] = proposals.emplace(c, z);
            if (!fresh && std::abs(it->second - z) > 1e-6 * dz_) bad.insert(c);
        }
    }
    return attempts;
}

// Extended: a contour with no other contour between it and a labelled one is
// on the same level or one dz away; several such neighbours, the kind's
// regularity (index contours on every fifth level) and the candidates a point
// gave intersect to one level or none.
std::size_t ContourElevationInference::pass_adjacency(std::map<std::uint32_t, double>& proposals,
                                                      std::set<std::uint32_t>& bad) {
    std::size_t labelled = 0;
    std::vector<std::pair<double, std::uint32_t>> hits;
    std::vector<SegValue> out;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        Line& c = lines_[i];
        if (!c.counted() || c.labelled() || c.contested || proposals.count(i)) continue;
        // Witnesses from up to 16 vertices spread along the contour.
        std::vector<double> cand;
        bool any = false;
        int witnesses = 0;
        const std::size_t nv = c.pts.size(), step = std::max<std::size_t>(1, nv / 16);
        std::set<std::uint32_t> partners, blocked;
        for (std::size_t k = 0; k < nv; k += step) {
            out.clear();
            const BPoint q(c.pts[k].x, c.pts[k].y);
            lab_.query(bgi::nearest(q, 1), std::back_inserter(out));
            if (out.empty()) break;
            const Line& l = lines_[out[0].line];
            const P to = closest_on_segment(c.pts[k], l.pts[out[0].index], l.pts[out[0].index + 1]);
            if (dist2(to, c.pts[k]) <= 0) continue;
            if (!crossings(c.pts[k], to, i, out[0].line, hits) || !hits.empty()) {
                blocked.insert(out[0].line);
                continue;
            }
            ++witnesses;
            partners.insert(out[0].line);
            std::vector<double> w = {l.z - dz_, l.z, l.z + dz_};
            if (!any) { cand = w; any = true; }
            else {
                std::vector<double> keep;
                for (double z : cand)
                    if (std::any_of(w.begin(), w.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                        keep.push_back(z);
                cand = keep;
            }
        }
        // Two witnesses at least: one closest approach through a gap in a
        // broken contour must not decide alone.
        if (!any || witnesses < 2) continue;
        // A partner seen sometimes with contours between and sometimes without
        // hints at a gap: skip rather than risk it.
        bool mixed = false;
        for (auto p : partners) mixed = mixed || blocked.count(p);
        if (mixed) continue;
        std::vector<double> keep;
        for (double z : cand) {
            if (!level_fits_kind(c, z)) continue;
            if (!c.cand.empty() &&
                std::none_of(c.cand.begin(), c.cand.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                continue;
            keep.push_back(z);
        }
        if (keep.size() != 1) continue;
        proposals.emplace(i, keep[0]);
        ++labelled;
        (void)bad;
    }
    return labelled;
}

std::size_t ContourElevationInference::apply(std::map<std::uint32_t, double>& proposals,
                                             std::set<std::uint32_t>& bad, std::size_t* counter) {
    std::size_t n = 0;
    for (auto& [c, z] : proposals) {
        Line& l = lines_[c];
        if (l.labelled()) continue;
        if (bad.count(c)) {
            if (!l.contested) { l.contested = true; ++r_.conflicts; }
            continue;
        }
        l.z = z;
        l.cand.clear();
        fresh_.push_back(c);
        ++*counter;
        ++n;
    }
    proposals.clear();
    bad.clear();
    return n;
}

void ContourElevationInference::write_back() {
    for (std::size_t f = 0; f < layer_.features.size(); ++f) {
        Feature& feat = layer_.features[f];
        const auto li = feature_line_[f];
        const bool own_z = !std::isnan(stored_z(feat));
        if (own_z) {
            if (!feat.attributes.count("z") || std::holds_alternative<std::monostate>(feat.attributes["z"]))
                feat.attributes["z"] = stored_z(feat);
            if (!feat.get_text("z_source")) feat.attributes["z_source"] = std::string("sheet");
            continue;
        }
        if (li >= 0 && lines_[std::size_t(li)].labelled()) {
            feat.attributes["z"] = lines_[std::size_t(li)].z;
            feat.attributes["z_source"] = std::string("inferred");
            if (truth_ && f < truth_->size() && std::isfinite((*truth_)[f])) {
                ++r_.truth_compared;
                if (std::abs((*truth_)[f] - lines_[std::size_t(li)].z) > 1e-6) ++r_.wrong;
            }
        } else {
            feat.attributes.try_emplace("z", std::monostate{});
            feat.attributes.try_emplace("z_source", std::monostate{});
        }
    }
    r_.truth_known = truth_ != nullptr;
    for (auto& l : lines_)
        if (!l.from_sheet && l.labelled()) ++r_.n;
    r_.r_percent = r_.n0 ? 100.0 * double(r_.n) / double(r_.n0) : 0.0;
}

InferenceResult ContourElevationInference::run() {
    Stopwatch clock;
    prepare();
    choose_dz();
    if (r_.n0 == 0 || dz_ <= 0) {
        write_back();
        r_.seconds = clock.seconds();
        return r_;
    }
    build_all_index();
    for (std::uint32_t i = 0; i < lines_.size(); ++i)
        if (lines_[i].labelled()) fresh_.push_back(i);
    step_a();
    best_down_.assign(lines_.size(), 0);
    best_up_.assign(lines_.size(), 0);
    done_down_.assign(lines_.size(), 0);
    done_up_.assign(lines_.size(), 0);
    std::map<std::uint32_t, double> proposals;
    std::set<std::uint32_t> bad;
    // Repeat (b)-(c) until nothing changes (the paper does one pass).
    while (true) {
        ++r_.iterations;
        build_labelled_index();
        // fresh_ (labelled since the last pass) is read by pass_bc's dirty test.
        pass_bc(false, proposals, bad);
        if (o_.mode == InferenceMode::Extended) pass_bc(true, proposals, bad);
        fresh_.clear();
        std::size_t changed = apply(proposals, bad, &r_.by_crossings);
        if (changed == 0 && o_.mode == InferenceMode::Extended && o_.adjacency) {
            // Slower, local rule only when the crossings give nothing more.
            pass_adjacency(proposals, bad);
            changed = apply(proposals, bad, &r_.by_index);
        }
        if (changed == 0) break;
    }
    write_back();
    r_.seconds = clock.seconds();
    return r_;
}

}  // namespace

InferenceResult infer_contour_elevations(ShapeLayer& contours, const ShapeLayer* points,
                                         const InferenceOptions& options, const std::vector<double>* truth) {
    return ContourElevationInference(contours, points, options, truth).run();
}

double estimate_contour_interval(const ShapeLayer& contours, int index_every) {
    std::set<std::int64_t> levels;  // cm
    bool only_index = true;
    for (const auto& f : contours.features) {
        bool dep;
        const Kind k = kind_of(f, &dep);
        if (k == Kind::Auxiliary) continue;
        const double z = stored_z(f);
        if (!std::isfinite(z)) continue;
        levels.insert(std::llround(z * 100));
        if (k != Kind::Index) only_index = false;
    }
    if (levels.size() < 2) return 0;
    std::map<std::int64_t, std::size_t> count;
    for (auto it = std::next(levels.begin()); it != levels.end(); ++it) ++count[*it - *std::prev(it)];
    std::int64_t best = 0;
    std::size_t bc = 0;
    for (auto& [d, c] : count)
        if (c > bc) { bc = c; best = d; }
    // Only index contours carry z: their spacing is index_every intervals.
    if (only_index && index_every > 1) return double(best) / 100.0 / index_every;
    return double(best) / 100.0;
}

nlohmann::json InferenceResult::to_json() const {
    nlohmann::json j = {{"features", features}, {"duplicates_dropped", duplicates_dropped}, {"joins", joins},
                        {"contours", contours}, {"N0", n0}, {"N", n}, {"R_percent", r_percent}, {"dz", dz},
                        {"dz_source", dz_source}, {"iterations", iterations}, {"by_points", by_points},
                        {"by_crossings", by_crossings}, {"by_index", by_index}, {"by_nesting", by_nesting},
                        {"conflicts", conflicts}, {"points_ambiguous", points_ambiguous}, {"seconds", seconds}};
    if (truth_known) {
        j["truth_compared"] = truth_compared;
        j["wrong_labels"] = wrong;
    }
    return j;
}

std::string InferenceResult::summary() const {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "contour inference: N0 " << n0 << ", N " << n << ", R " << r_percent << " %, dz ";
    s.precision(2);
    s << dz << " m (" << dz_source << ")";
    if (truth_known) s << ", wrong labels " << wrong << " of " << truth_compared;
    return s.str();
}

}  // namespace cmd::terrain
