// BuildingGridder: cells whose centre is inside a footprint, holes left out,
// the highest of overlapping buildings, heights from data, floors or type.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cmdhub/error.hpp"
#include "cmdhub/terrain/building_grid.hpp"

using namespace cmd;
using namespace cmd::terrain;

namespace {

Ring rect(double x0, double y0, double x1, double y1) {
    return {Node{x0, y0}, Node{x1, y0}, Node{x1, y1}, Node{x0, y1}, Node{x0, y0}};
}

Feature building(std::int64_t id, std::vector<Ring> parts, const std::string& type = "ordinary") {
    Feature f;
    f.cls = "building";
    f.parts = std::move(parts);
    f.attributes["building_id"] = id;
    f.attributes["type"] = type;
    return f;
}

GridSpec unit_grid(std::size_t nx, std::size_t ny) {
    GridSpec g;
    g.nx = nx;
    g.ny = ny;
    return g;
}

}  // namespace

TEST(BuildingGridder, RectangleWithHoleCountsCellCentres) {
    ShapeLayer b;
    b.geometry = GeometryType::Polygon;
    // Centres at k + 0.5: x in (10.2, 30.2) -> 20 columns, y in (10.2, 20.2) -> 10 rows;
    // the hole (15.2, 20.2) x (12.2, 15.2) takes 5 x 3.
    auto f = building(7, {rect(10.2, 10.2, 30.2, 20.2), rect(15.2, 12.2, 20.2, 15.2)});
    f.attributes["floors"] = std::int64_t(3);
    b.features.push_back(f);
    auto g = grid_buildings(b, unit_grid(40, 30));
    EXPECT_EQ(g.cells, 200u - 15u);
    EXPECT_EQ(g.height.name, "building_height");
    EXPECT_EQ(g.id.name, "building_id");
    EXPECT_FLOAT_EQ(g.height.at(12, 12), 9.0f);  // 3 floors x 3 m
    EXPECT_FLOAT_EQ(g.id.at(12, 12), 7.0f);
    EXPECT_FLOAT_EQ(g.height.at(17, 13), 0.0f);  // in the hole
    EXPECT_FLOAT_EQ(g.id.at(17, 13), 0.0f);
    EXPECT_FLOAT_EQ(g.height.at(30, 15), 0.0f);  // centre 30.5 is outside
    EXPECT_EQ(g.from_floors, 1u);
}

TEST(BuildingGridder, OverlappingFootprintsTakeTheHighest) {
    ShapeLayer b;
    auto low = building(1, {rect(0.1, 0.1, 10.1, 10.1)});
    low.attributes["height"] = 4.0;
    auto high = building(2, {rect(5.1, 5.1, 15.1, 15.1)});
    high.attributes["height"] = 12.0;
    b.features.push_back(high);  // order must not matter
    b.features.push_back(low);
    auto g = grid_buildings(b, unit_grid(20, 20));
    EXPECT_FLOAT_EQ(g.height.at(7, 7), 12.0f);
    EXPECT_FLOAT_EQ(g.id.at(7, 7), 2.0f);
    EXPECT_FLOAT_EQ(g.height.at(2, 2), 4.0f);
    EXPECT_FLOAT_EQ(g.id.at(2, 2), 1.0f);
    EXPECT_EQ(g.cells, 100u + 100u - 25u);
}

TEST(BuildingGridder, HeightFromDataFloorsOrTypeTableAndSheds) {
    BuildingHeightOptions o;
    Feature f = building(1, {rect(0, 0, 1, 1)}, "solid");
    EXPECT_DOUBLE_EQ(building_height(f, o), 9.0);  // table
    f.attributes["floors"] = std::int64_t(5);
    o.floor_height = 3.5;
    EXPECT_DOUBLE_EQ(building_height(f, o), 17.5);
    f.attributes["height"] = 21.0;
    EXPECT_DOUBLE_EQ(building_height(f, o), 21.0);
    Feature odd = building(2, {rect(0, 0, 1, 1)}, "temple");
    EXPECT_DOUBLE_EQ(building_height(odd, o), o.unknown_type_height);
    Feature shed = building(3, {rect(0, 0, 1, 1)}, "shed_ordinary");
    EXPECT_DOUBLE_EQ(building_height(shed, o), 3.0);
    o.sheds = ShedMode::Skip;
    EXPECT_DOUBLE_EQ(building_height(shed, o), 0.0);
    ShapeLayer b;
    b.features.push_back(building(3, {rect(0.2, 0.2, 3.2, 3.2)}, "shed_solid"));
    auto g = grid_buildings(b, unit_grid(5, 5), o);
    EXPECT_EQ(g.skipped_sheds, 1u);
    EXPECT_EQ(g.cells, 0u);

    parse_type_height_table("# heights\nordinary = 7.5\n\n temple=12 # tall\n", "table.txt", o);
    EXPECT_DOUBLE_EQ(o.type_height["ordinary"], 7.5);
    EXPECT_DOUBLE_EQ(building_height(odd, o), 12.0);
    EXPECT_THROW(parse_type_height_table("ordinary 7\n", "t", o), InputError);
    EXPECT_THROW(parse_type_height_table("ordinary = tall\n", "t", o), InputError);
    EXPECT_THROW(parse_type_height_table("ordinary = -3\n", "t", o), InputError);
    EXPECT_THROW(read_type_height_table("/nonexistent/table.txt", o), InputError);
    EXPECT_THROW(shed_mode_from_string("maybe"), OptionError);
}

// The table is INI (Program_options' parser); its messages still name the line.
TEST(BuildingHeight, TypeHeightTableErrorsNameTheLine) {
    BuildingHeightOptions o;
    auto message = [&](const std::string& text) {
        try {
            parse_type_height_table(text, "t.txt", o);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("# heights\nordinary = 7\n\nsolid 9\n"), "t.txt:4: expected 'type = height', got 'solid 9'");
    EXPECT_EQ(message("ordinary = 7\n# x\n  solid = tall # y\n"),
              "t.txt:3: height of 'solid': 'tall' is not a finite number");
    EXPECT_EQ(message("ordinary = 7\nordinary = -3\n"), "t.txt:2: height of 'ordinary' must be >= 0 m");
    EXPECT_EQ(message("ordinary = 7\n[tall]\nsolid = 30\n"), "t.txt:2: 'tall.solid': a type height table has no [sections]");
    EXPECT_EQ(message("ordinary=8\r\nsolid=10\r\n"), "no error");
    EXPECT_DOUBLE_EQ(o.type_height["solid"], 10.0);
}

TEST(BuildingGridder, MatchesAnIndependentPointInPolygonCount) {
    // Random star-shaped footprints with a star-shaped hole; the grid must agree
    // cell by cell with the core's even-odd contains().
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0, 1);
    ShapeLayer b;
    for (int k = 0; k < 40; ++k) {
        const double cx = 5 + 90 * u(rng), cy = 5 + 70 * u(rng), r = 2 + 6 * u(rng);
        auto star = [&](double scale) {
            Ring ring;
            const int n = 5 + int(8 * u(rng));
            for (int q = 0; q < n; ++q) {
                const double a = 2 * 3.14159265358979 * (q + 0.3 * u(rng)) / n, rr = scale * r * (0.5 + 0.5 * u(rng));
                ring.push_back(Node{cx + rr * std::cos(a), cy + rr * std::sin(a)});
            }
            ring.push_back(ring.front());
            return ring;
        };
        std::vector<Ring> parts{star(1.0)};
        if (k % 3 == 0) parts.push_back(star(0.25));
        auto f = building(k + 1, parts);
        f.attributes["height"] = 1.0 + k;  // later ones higher: overlaps go to the last
        b.features.push_back(f);
    }
    GridSpec spec = unit_grid(100, 80);
    spec.dx = spec.dy = 0.7;
    auto g = grid_buildings(b, spec);
    std::size_t mismatches = 0, inside = 0;
    for (std::size_t j = 0; j < spec.ny; ++j)
        for (std::size_t i = 0; i < spec.nx; ++i) {
            std::int64_t expect = 0;
            for (auto& f : b.features)
                if (contains(f.parts, spec.xc(i), spec.yc(j))) expect = *f.get_int("building_id");
            if (expect) ++inside;
            if (std::int64_t(g.id.at(i, j)) != expect) ++mismatches;
            if (expect && g.height.at(i, j) != float(expect)) ++mismatches;  // height = id here
        }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(g.cells, inside);
    EXPECT_GT(inside, 500u);
}
