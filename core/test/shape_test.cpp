#include <gtest/gtest.h>

#include "cmdhub/error.hpp"
#include "cmdhub/shape.hpp"

using namespace cmd;

TEST(Shape, PolygonWithHoleContainment) {
    std::vector<Ring> poly = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}, {{4, 4}, {6, 4}, {6, 6}, {4, 6}, {4, 4}}};
    EXPECT_TRUE(contains(poly, 1, 1));
    EXPECT_FALSE(contains(poly, 5, 5));  // in the hole
    EXPECT_FALSE(contains(poly, 11, 5));
    EXPECT_DOUBLE_EQ(signed_area(poly[0]), 100.0);
    Ring cw(poly[0].rbegin(), poly[0].rend());
    EXPECT_DOUBLE_EQ(signed_area(cw), -100.0);
}

TEST(Shape, SchemaWidensIntegerToRealAndRefusesTextMix) {
    ShapeLayer L;
    L.name = "l";
    Feature a, b, c;
    a.attributes["v"] = std::int64_t(1);
    b.attributes["v"] = 2.5;
    c.attributes["v"] = AttributeValue{};
    L.features = {a, b, c};
    EXPECT_EQ(L.schema().at("v"), AttributeType::Real);
    Feature d;
    d.attributes["v"] = std::string("x");
    L.features.push_back(d);
    EXPECT_THROW(L.schema(), Error);
}
