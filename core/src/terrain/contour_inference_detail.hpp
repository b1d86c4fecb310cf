#pragma once
// What the parts of ContourElevationInference share (SPEC 6, paper 2.(1)a);
// not installed. The parts:
//   contour_inference.cpp       the driver (run), dz, write-back, the public API
//   contour_preparation.cpp     contours to lines: duplicates, joins, indexes
//   contour_paper_rules.cpp     the paper's steps (a), (b), (c), with the guard
//   contour_extended_rules.cpp  beyond the paper: candidate pairs, nesting, adjacency
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "cmdhub/terrain/contour_inference.hpp"

namespace cmd::terrain::inference {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct P {
    double x, y;
};
// A point with z (step (a)'s input).
struct PointAt {
    double x, y, z;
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

inline double dist2(P a, P b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// Closest point to p on segment a-b.
inline P closest_on_segment(P p, P a, P b) {
    const double ux = b.x - a.x, uy = b.y - a.y, l2 = ux * ux + uy * uy;
    double t = l2 > 0 ? ((p.x - a.x) * ux + (p.y - a.y) * uy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    return {a.x + t * ux, a.y + t * uy};
}

// Parameter t along p0-p1 where it crosses q0-q1 (proper or touching), or -1.
inline double crossing_t(P p0, P p1, P q0, P q1) {
    const double rx = p1.x - p0.x, ry = p1.y - p0.y, sx = q1.x - q0.x, sy = q1.y - q0.y;
    const double den = rx * sy - ry * sx;
    if (den == 0) return -1;  // parallel: a collinear touch is not a crossing we can order
    const double qpx = q0.x - p0.x, qpy = q0.y - p0.y;
    const double t = (qpx * sy - qpy * sx) / den, u = (qpx * ry - qpy * rx) / den;
    if (t < 0 || t > 1 || u < 0 || u > 1) return -1;
    return t;
}

inline BPoint bp(P p) { return BPoint(p.x, p.y); }

inline bool near_multiple(double z, double step, double tol, double* k = nullptr) {
    const double m = std::round(z / step);
    if (k) *k = m;
    return std::abs(z - m * step) <= tol;
}

inline Kind kind_of(const Feature& f, bool* depression) {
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
inline double stored_z(const Feature& f) {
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
    // Preparation (contour_preparation.cpp): contours as lines, duplicates
    // dropped, pieces joined at their ends; the segment indexes.
    void prepare();
    void build_all_index();
    void build_labelled_index();
    // The driver (contour_inference.cpp).
    void choose_dz();
    bool level_fits_kind(const Line& l, double z) const;
    std::size_t apply(std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad,
                      std::size_t* counter);
    void write_back();
    // The paper's rules (contour_paper_rules.cpp): (a) points, (b)-(c) crossings.
    std::vector<double> level_candidates_for_point(const Line& l, double zp, bool on_line) const;
    void step_a();
    std::size_t pass_bc(bool upward, std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad);
    bool nearest_labelled(std::uint32_t i, bool lower, std::uint32_t& j, P& pi, P& pj, double& d) const;
    bool crossings(P a, P b, std::uint32_t skip_a, std::uint32_t skip_b,
                   std::vector<std::pair<double, std::uint32_t>>& hits) const;
    // The extended rules (contour_extended_rules.cpp): points' candidate
    // pairs, ring nesting, adjacency. (Upward crossings are pass_bc(true).)
    void constrain_by_ambiguous_points(const std::map<std::uint32_t, std::vector<std::vector<double>>>& ambiguous,
                                       const std::map<std::uint32_t, std::vector<PointAt>>& ambiguous_at);
    std::size_t pass_adjacency(std::map<std::uint32_t, double>& proposals, std::set<std::uint32_t>& bad);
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

}  // namespace cmd::terrain::inference
