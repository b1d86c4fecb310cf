// ContourElevationInference on constructed contour maps whose true levels are
// known by construction: the expected N follows from the paper's rules by
// hand, and no map may get a wrong label.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cmdhub/error.hpp"
#include "cmdhub/terrain/contour_inference.hpp"
#include "cmdhub/terrain/isolines.hpp"

using namespace cmd;
using namespace cmd::terrain;

namespace {

constexpr double kPi = 3.14159265358979323846;

Ring circle(double cx, double cy, double r, int n = 96, double a0 = 0, double a1 = 2 * kPi, bool close = true) {
    Ring ring;
    const bool full = close && a1 - a0 >= 2 * kPi - 1e-12;
    const int m = full ? n : n + 1;
    for (int k = 0; k < m; ++k) {
        const double a = a0 + (a1 - a0) * k / n;
        ring.push_back(Node{cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    if (full) ring.push_back(ring.front());
    return ring;
}

std::string kind_for(double z, bool depression = false) {
    const bool index = std::llround(z) % 10 == 0;
    return std::string(depression ? "depression_" : "") + (index ? "index" : "main");
}

void add_contour(ShapeLayer& l, std::vector<double>& truth, Ring r, double z, const std::string& kind) {
    Feature f;
    f.cls = "contour";
    f.parts.push_back(std::move(r));
    if (!kind.empty()) f.attributes["kind"] = kind;
    l.features.push_back(std::move(f));
    truth.push_back(z);
}

void add_point(ShapeLayer& pts, double x, double y, double z) {
    Feature f;
    f.cls = "spot_height";
    f.parts.push_back({Node{x, y, z}});
    f.attributes["z"] = z;
    pts.features.push_back(std::move(f));
}

std::size_t count_labelled(const ShapeLayer& l) {
    std::size_t n = 0;
    for (auto& f : l.features)
        if (f.get_real("z")) ++n;
    return n;
}

// Cone z = 100 - 0.1 r: rings of radius (100 - L) / 0.1 for L = 2..98.
struct Cone {
    ShapeLayer contours, points;
    std::vector<double> truth;
    Cone() {
        contours.name = "contours";
        points.name = "elevation_points";
        points.geometry = GeometryType::Point;
        for (int L = 2; L <= 98; L += 2) add_contour(contours, truth, circle(0, 0, (100 - L) / 0.1), L, kind_for(L));
        // z = 100 - 0.1 r at radius r; each point's nearest ring is the one named.
        add_point(points, (100 - 10.4) / 0.1, 0, 10.4);   // nearest ring 10 (index): {10, 12} -> 10
        add_point(points, 0, (100 - 50.6) / 0.1, 50.6);   // nearest ring 50 (index)
        add_point(points, -(100 - 1.2) / 0.1, 0, 1.2);    // nearest ring 2: {0, 2}, 0 is an index level -> 2
        add_point(points, 1, 1, 100.0);                   // summit: nearest ring 98 is 20 m away
    }
};

}  // namespace

TEST(ContourElevationInference, ConePaperModeLabelsExactlyTheBracketedRings) {
    Cone c;
    InferenceOptions o;
    o.mode = InferenceMode::Paper;
    o.dz = 2;
    auto r = infer_contour_elevations(c.contours, &c.points, o, &c.truth);
    // (a): rings 2, 10, 50; the summit is ambiguous (98 or 102; 100 is an index
    // level and ring 98 is main). (b)-(c): 10 -> 2 labels 4..8, 50 -> 10
    // labels 12..48. Rings 52..98 have no labelled ring above them.
    EXPECT_EQ(r.n0, 49u);
    EXPECT_EQ(r.n, 25u);
    EXPECT_NEAR(r.r_percent, 100.0 * 25 / 49, 1e-9);
    EXPECT_EQ(r.wrong, 0u);
    EXPECT_EQ(r.truth_compared, 25u);
    EXPECT_EQ(r.by_points, 3u);
    for (std::size_t k = 0; k < c.contours.features.size(); ++k) {
        const auto z = c.contours.features[k].get_real("z");
        if (c.truth[k] <= 50) {
            ASSERT_TRUE(z.has_value()) << "ring " << c.truth[k];
            EXPECT_EQ(*z, c.truth[k]);
            EXPECT_EQ(c.contours.features[k].get_text("z_source").value_or(""), "inferred");
        } else {
            EXPECT_FALSE(z.has_value()) << "ring " << c.truth[k];
        }
    }
    std::cout << "[ cone paper ] " << r.summary() << "\n";
}

TEST(ContourElevationInference, ConeExtendedModeUsesNestingAndHigherNeighbours) {
    Cone c;
    InferenceOptions o;
    o.mode = InferenceMode::Extended;
    o.dz = 2;
    o.rings_enclose_higher_ground = true;  // the cone's rings are all hill rings
    auto r = infer_contour_elevations(c.contours, &c.points, o, &c.truth);
    // Nesting: the summit point lies inside ring 98, which holds no other
    // ring, so that ring is the level just below 100. Then 50 -> 98 upward.
    EXPECT_EQ(r.n, 49u);
    EXPECT_EQ(r.by_nesting, 1u);
    EXPECT_EQ(r.wrong, 0u);
    EXPECT_EQ(r.truth_compared, 49u);
    std::cout << "[ cone extended ] " << r.summary() << "\n";
}

TEST(ContourElevationInference, PreparationDropsDuplicatesAndJoinsPieces) {
    // One ring at z = 10 cut into three arcs (one stored reversed, ends moved
    // by 4 mm), and a duplicate of ring 12 stored in the opposite direction.
    ShapeLayer l;
    std::vector<double> truth;
    auto a = circle(0, 0, 100, 30, 0, 2 * kPi / 3, false);
    auto b = circle(0, 0, 100, 30, 2 * kPi / 3, 4 * kPi / 3, false);
    auto d = circle(0, 0, 100, 30, 4 * kPi / 3, 2 * kPi, false);
    std::reverse(b.begin(), b.end());
    b.front().x += 0.004;
    add_contour(l, truth, a, 10, "index");
    add_contour(l, truth, b, 10, "index");
    add_contour(l, truth, d, 10, "index");
    auto r12 = circle(0, 0, 90);
    add_contour(l, truth, r12, 12, "main");
    std::reverse(r12.begin(), r12.end());
    add_contour(l, truth, r12, 12, "main");
    ShapeLayer pts;
    pts.geometry = GeometryType::Point;
    add_point(pts, 0, -80, 12.7);  // inside ring 12: {12, 14}, 12 main; ring 12 nearest
    add_point(pts, 0, 102, 9.8);   // outside ring 10: {8, 10}, ring 10 is index -> 10
    InferenceOptions o;
    o.dz = 2;
    auto r = infer_contour_elevations(l, &pts, o, &truth);
    EXPECT_EQ(r.duplicates_dropped, 1u);
    EXPECT_EQ(r.joins, 2u);
    EXPECT_EQ(r.contours, 2u);
    // 12.7 next to main ring 12 has candidates 12 and 14, both main: skipped.
    EXPECT_EQ(r.n, 1u);
    EXPECT_EQ(r.wrong, 0u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(l.features[k].get_real("z").value_or(-1), 10.0);
}

TEST(ContourElevationInference, GuardSkipsAPointBetweenTwoMainContours) {
    // Straight parallel contours 12 and 14 (main), a point of 13 between them.
    ShapeLayer l;
    std::vector<double> truth;
    add_contour(l, truth, {Node{0, 0}, Node{100, 0}}, 12, "main");
    add_contour(l, truth, {Node{0, 10}, Node{100, 10}}, 14, "main");
    ShapeLayer pts;
    pts.geometry = GeometryType::Point;
    add_point(pts, 50, 4, 13.0);
    for (auto mode : {InferenceMode::Paper, InferenceMode::Extended}) {
        ShapeLayer copy = l;
        InferenceOptions o;
        o.mode = mode;
        o.dz = 2;
        auto r = infer_contour_elevations(copy, &pts, o, &truth);
        EXPECT_EQ(r.n, 0u) << to_string(mode);
        EXPECT_EQ(r.points_ambiguous, 1u);
    }
}

TEST(ContourElevationInference, GuardLeavesConflictingPointsUnlabelled) {
    ShapeLayer l;
    std::vector<double> truth;
    add_contour(l, truth, {Node{0, 0}, Node{100, 0}}, 10, "index");
    add_contour(l, truth, {Node{0, 10}, Node{100, 10}}, 12, "main");
    add_contour(l, truth, {Node{0, 20}, Node{100, 20}}, 14, "main");
    ShapeLayer pts;
    pts.geometry = GeometryType::Point;
    add_point(pts, 10, -1, 10.0);  // on level 10, 1 m from ring 10, 11 m from the next
    add_point(pts, 90, 1, 20.0);   // a wrong point: claims 20 for the same contour
    InferenceOptions o;
    o.dz = 2;
    o.mode = InferenceMode::Extended;
    auto r = infer_contour_elevations(l, &pts, o, &truth);
    EXPECT_EQ(r.n, 0u);
    EXPECT_GE(r.conflicts, 1u);
}

TEST(ContourElevationInference, GuardSkipsACountBrokenByAMissingContour) {
    // Levels 10..18 as parallel lines but 14 is missing: from 18 down to 10
    // the segment crosses 2 contours where (n + 1) dz = 8 needs 3.
    ShapeLayer l;
    std::vector<double> truth;
    for (int z : {10, 12, 16, 18}) add_contour(l, truth, {Node{0, double(z) * 5}, Node{200, double(z) * 5}}, z, kind_for(z));
    ShapeLayer pts;
    pts.geometry = GeometryType::Point;
    add_point(pts, 100, 49, 9.8);   // next to 10 (index)
    add_point(pts, 100, 91, 18.2);  // next to 18: {18, 20}, 20 index -> 18
    for (auto mode : {InferenceMode::Paper, InferenceMode::Extended}) {
        ShapeLayer copy = l;
        InferenceOptions o;
        o.mode = mode;
        o.dz = 2;
        auto r = infer_contour_elevations(copy, &pts, o, &truth);
        EXPECT_EQ(r.wrong, 0u) << to_string(mode);
        EXPECT_EQ(r.n, 2u) << to_string(mode);  // only the two the points gave
    }
}

TEST(ContourElevationInference, ConeWithGapsNeverLabelsWrongly) {
    // Rings 20..40 lose a 60 degree sector (open arcs), so counts across the
    // gap come out short; across the arcs they still hold.
    for (auto mode : {InferenceMode::Paper, InferenceMode::Extended}) {
        Cone c;
        for (std::size_t k = 0; k < c.contours.features.size(); ++k)
            if (c.truth[k] >= 20 && c.truth[k] <= 40)
                c.contours.features[k].parts[0] = circle(0, 0, (100 - c.truth[k]) / 0.1, 80, kPi / 3, 2 * kPi, false);
        InferenceOptions o;
        o.mode = mode;
        o.dz = 2;
        o.rings_enclose_higher_ground = true;  // hill rings
        auto r = infer_contour_elevations(c.contours, &c.points, o, &c.truth);
        EXPECT_EQ(r.wrong, 0u) << to_string(mode);
        EXPECT_GE(r.n, 6u) << to_string(mode);  // 2..10 and 50 at least: 10 -> 2 crosses no gap
        std::cout << "[ cone with gaps " << to_string(mode) << " ] " << r.summary() << "\n";
    }
}

namespace {
// A hill and a valley on a tilted plane, contours traced by marching squares.
double hill_valley(double x, double y) {
    return 30 + 0.01 * x + 40 * std::exp(-((x - 600) * (x - 600) + (y - 700) * (y - 700)) / (2 * 180.0 * 180.0)) -
           25 * std::exp(-((x - 1400) * (x - 1400) + (y - 900) * (y - 900)) / (2 * 150.0 * 150.0));
}

struct TracedMap {
    ShapeLayer contours, points;
    std::vector<double> truth;
};

TracedMap traced_map(std::uint32_t seed, int npoints) {
    TracedMap m;
    m.points.geometry = GeometryType::Point;
    for (int L = 0; L <= 90; L += 2) {
        for (auto& r : trace_isolines(hill_valley, 0, 0, 10, 201, 161, L)) {
            bool depression = false;
            if (is_closed(r)) {
                double cx = 0, cy = 0;
                for (std::size_t k = 0; k + 1 < r.size(); ++k) { cx += r[k].x; cy += r[k].y; }
                cx /= double(r.size() - 1);
                cy /= double(r.size() - 1);
                depression = hill_valley(cx, cy) < L;
            }
            add_contour(m.contours, m.truth, std::move(r), L, kind_for(L, depression));
        }
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(20, 1980), uy(20, 1580);
    for (int k = 0; k < npoints; ++k) {
        const double x = ux(rng), y = uy(rng);
        add_point(m.points, x, y, std::round(hill_valley(x, y) * 10) / 10);
    }
    add_point(m.points, 600, 700, std::round(hill_valley(600, 700) * 10) / 10);    // the summit
    add_point(m.points, 1400, 900, std::round(hill_valley(1400, 900) * 10) / 10);  // the pit
    return m;
}
}  // namespace

TEST(ContourElevationInference, HillAndValleyZeroWrongLabelsInBothModes) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        std::size_t n_paper = 0;
        for (auto mode : {InferenceMode::Paper, InferenceMode::Extended}) {
            TracedMap m = traced_map(seed, 25);
            InferenceOptions o;
            o.mode = mode;
            o.dz = 2;
            auto r = infer_contour_elevations(m.contours, &m.points, o, &m.truth);
            EXPECT_EQ(r.wrong, 0u) << "seed " << seed << " " << to_string(mode);
            EXPECT_EQ(r.truth_compared, r.n);
            EXPECT_EQ(count_labelled(m.contours), r.n);  // no duplicates or joins in a traced map
            if (mode == InferenceMode::Paper) n_paper = r.n;
            else EXPECT_GE(r.n, n_paper);
            std::cout << "[ hill+valley seed " << seed << " " << to_string(mode) << " ] " << r.summary() << "\n";
        }
    }
}

TEST(ContourElevationInference, IntervalFromLabelledContoursOrMapLevelOrError) {
    ShapeLayer l;
    std::vector<double> truth;
    for (int z : {10, 12, 14, 16}) add_contour(l, truth, {Node{0, double(z)}, Node{100, double(z)}}, z, "main");
    l.features[0].attributes["z"] = 10.0;
    l.features[1].attributes["z"] = 12.0;
    l.features[3].attributes["z"] = 16.0;
    EXPECT_DOUBLE_EQ(estimate_contour_interval(l), 2.0);  // differences 2 and 4: 2 is the most common... tie broken low
    InferenceOptions o;
    ShapeLayer a = l;
    auto r = infer_contour_elevations(a, nullptr, o);
    EXPECT_EQ(r.dz_source, "contours");
    EXPECT_EQ(r.n0, 1u);
    // From 16 down to 12 the segment crosses 14: (1 + 1) 2 = 16 - 12.
    EXPECT_EQ(r.n, 1u);
    EXPECT_EQ(a.features[2].get_real("z").value_or(0), 14.0);
    EXPECT_EQ(a.features[0].get_text("z_source").value_or(""), "sheet");

    ShapeLayer bare;
    add_contour(bare, truth, {Node{0, 0}, Node{1, 0}}, 0, "main");
    ShapeLayer b1 = bare;
    try {
        infer_contour_elevations(b1, nullptr, o);
        ADD_FAILURE() << "no error without any dz";
    } catch (const InputError& e) {
        // The core names no plugin's option (issue 15): the reader adds its own.
        EXPECT_NE(std::string(e.what()).find("give the contour interval"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
    o.map_level_dz = 2.5;
    ShapeLayer b2 = bare;
    EXPECT_EQ(infer_contour_elevations(b2, nullptr, o).dz_source, "map level");
    o.dz = -1;
    EXPECT_THROW(infer_contour_elevations(b2, nullptr, o), OptionError);
    o.dz = std::nan("");
    EXPECT_THROW(infer_contour_elevations(b2, nullptr, o), OptionError);
    o.dz = 0.0;  // issue 15: a given 0 is refused, not taken for "not given"
    EXPECT_THROW(infer_contour_elevations(b2, nullptr, o), OptionError);
    o.dz.reset();
    EXPECT_EQ(infer_contour_elevations(b2, nullptr, o).dz_source, "map level");
    ShapeLayer empty;
    InferenceOptions o2;
    auto re = infer_contour_elevations(empty, nullptr, o2);
    EXPECT_EQ(re.n0, 0u);
    EXPECT_EQ(re.r_percent, 0.0);
    EXPECT_THROW(inference_mode_from_string("magic"), OptionError);
}

TEST(ContourElevationInference, NestingNeedsTheDepressionConvention) {
    // A pit with its bottom at 12.7 m: rings 14 (innermost) .. 22, the point
    // inside ring 14 has candidates 12 and 14, both main levels.
    ShapeLayer l;
    std::vector<double> truth;
    for (int k = 0; k < 5; ++k) add_contour(l, truth, circle(0, 0, 20.0 + 20 * k), 14.0 + 2 * k, kind_for(14.0 + 2 * k, true));
    ShapeLayer pts;
    pts.geometry = GeometryType::Point;
    add_point(pts, 0, 0, 12.7);
    InferenceOptions o;
    o.mode = InferenceMode::Extended;
    o.dz = 2;
    o.rings_enclose_higher_ground = true;
    // Marked depression_*: the ground inside is lower, so the ring is the level above the point.
    ShapeLayer a = l;
    auto r = infer_contour_elevations(a, &pts, o, &truth);
    EXPECT_EQ(r.by_nesting, 1u);
    EXPECT_EQ(a.features[0].get_real("z").value_or(-1), 14.0);
    EXPECT_EQ(r.wrong, 0u);
    // Drawn with ordinary rings and the convention turned off: nesting is not used.
    ShapeLayer b = l;
    for (auto& f : b.features) f.attributes["kind"] = std::string(*f.get_text("kind")).substr(11);
    o.rings_enclose_higher_ground = false;
    auto r2 = infer_contour_elevations(b, &pts, o, &truth);
    EXPECT_EQ(r2.by_nesting, 0u);
    EXPECT_EQ(r2.n, 0u);
}

TEST(ContourElevationInference, IntervalFromIndexContoursAloneIsAFifth) {
    // Only index contours carry z (10 m apart): the main interval is 2 m.
    ShapeLayer l;
    std::vector<double> truth;
    for (int z : {10, 20, 30}) {
        add_contour(l, truth, {Node{0, double(z)}, Node{100, double(z)}}, z, "index");
        l.features.back().attributes["z"] = double(z);
    }
    add_contour(l, truth, {Node{0, 12}, Node{100, 12}}, 12, "main");
    EXPECT_DOUBLE_EQ(estimate_contour_interval(l), 2.0);
}

TEST(ContourElevationInference, MainContoursMissingBetweenIndexContoursGiveNoLabel) {
    // As in the real excerpt 02JF711 (index contours only): 10 .. 40 m with
    // the main ones between them absent; 10 and 40 carry z.
    ShapeLayer l;
    std::vector<double> truth;
    for (int z : {10, 20, 30, 40}) add_contour(l, truth, {Node{0, double(z) * 3}, Node{300, double(z) * 3}}, z, "index");
    l.features[0].attributes["z"] = 10.0;
    l.features[3].attributes["z"] = 40.0;
    for (auto mode : {InferenceMode::Paper, InferenceMode::Extended}) {
        ShapeLayer a = l;
        InferenceOptions o;
        o.mode = mode;
        o.dz = 2;
        auto r = infer_contour_elevations(a, nullptr, o, &truth);
        EXPECT_EQ(r.n, 0u) << to_string(mode);  // (2 + 1) 2 != 30: skipped
        EXPECT_EQ(r.wrong, 0u);
    }
}

TEST(ContourElevationInference, AdjacencyRuleOnCompleteContoursLabelsMoreAndNeverWrongly) {
    std::size_t more = 0;
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        TracedMap m = traced_map(seed, 25), m2 = m;
        InferenceOptions o;
        o.mode = InferenceMode::Extended;
        o.dz = 2;
        auto base = infer_contour_elevations(m.contours, &m.points, o, &m.truth);
        o.adjacency = true;
        auto r = infer_contour_elevations(m2.contours, &m2.points, o, &m2.truth);
        EXPECT_EQ(r.wrong, 0u) << "seed " << seed;
        EXPECT_GE(r.n, base.n);
        more += r.n - base.n;
    }
    EXPECT_GT(more, 0u);
}
