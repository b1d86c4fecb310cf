#include <gtest/gtest.h>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"

#include <optional>

using namespace cmd;

TEST(OptionSet, BindsDefaultsAndParses) {
    double d0;
    int n0;
    bool flag;
    std::string s;
    std::vector<double> g;
    std::vector<std::string> boxes;
    OptionSet o("particles");
    o.add("d0", "spacing", d0, 1.0);
    o.add("n0", "layers", n0, 2);
    o.add("flag", "a flag", flag, false);
    o.add("name", "a name", s, std::string("x"));
    o.add("gravity", "g", g, {0, 0, -9.81});
    o.add_repeatable("fluid-box", "box", boxes);
    EXPECT_EQ(d0, 1.0);
    EXPECT_EQ(n0, 2);
    EXPECT_EQ(g.size(), 3u);
    o.set("d0", "0.5");
    o.set("n0", "3");
    o.set("flag", "true");
    o.set("gravity", "0, 0,-1");
    o.set("fluid-box", "a");
    o.set("fluid-box", "b");
    EXPECT_EQ(d0, 0.5);
    EXPECT_EQ(n0, 3);
    EXPECT_TRUE(flag);
    EXPECT_EQ(g, (std::vector<double>{0, 0, -1}));
    EXPECT_EQ(boxes, (std::vector<std::string>{"a", "b"}));
    EXPECT_TRUE(o.given("d0"));
    EXPECT_FALSE(o.given("name"));
}

TEST(OptionSet, UnknownOptionListsValidOnes) {
    double d0;
    int n0;
    OptionSet o("particles");
    o.add("d0", "spacing", d0, 1.0);
    o.add("n0", "layers", n0, 2);
    try {
        o.set("dd0", "1");
        FAIL();
    } catch (const OptionError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("particles.dd0"), std::string::npos) << m;
        EXPECT_NE(m.find("d0, n0"), std::string::npos) << m;
    }
}

TEST(OptionSet, BadValuesAreRefused) {
    double d0;
    int n0;
    bool b;
    OptionSet o("p");
    o.add("d0", "", d0, 1.0);
    o.add("n0", "", n0, 2);
    o.add("b", "", b, false);
    EXPECT_THROW(o.set("d0", "abc"), OptionError);
    EXPECT_THROW(o.set("d0", "1.0x"), OptionError);
    EXPECT_THROW(o.set("d0", "nan"), OptionError);
    EXPECT_THROW(o.set("d0", ""), OptionError);
    EXPECT_THROW(o.set("n0", "2.5"), OptionError);
    EXPECT_THROW(o.set("n0", "99999999999"), OptionError);
    EXPECT_THROW(o.set("b", "maybe"), OptionError);
    EXPECT_EQ(d0, 1.0);  // unchanged by the failed sets
}

// Issue 15: "not given" is its own state, not a value standing for it, so
// that 0 can be asked for.
// An optional bool: not given, then true or false as written.
TEST(OptionSet, OptionalBoolIsNotGivenUntilSet) {
    std::optional<bool> flag;
    OptionSet o("sph");
    o.add("no-suction", "not given: the treatment's default", flag);
    EXPECT_FALSE(flag.has_value());
    EXPECT_EQ(o.infos()[0].type, "bool");
    EXPECT_TRUE(o.infos()[0].optional);
    EXPECT_EQ(o.values().at("no-suction"), "not given");
    o.set("no-suction", "false");
    ASSERT_TRUE(flag.has_value());
    EXPECT_FALSE(*flag);
    o.set("no-suction", "on");
    EXPECT_TRUE(*flag);
    EXPECT_THROW(o.set("no-suction", "maybe"), OptionError);
}

TEST(OptionSet, OptionalValuesAreNotGivenUntilSet) {
    std::optional<double> top;
    std::optional<int> zone;
    std::optional<std::int64_t> steps;
    std::optional<std::string> layers;
    std::optional<std::vector<double>> extent;
    OptionSet o("particles");
    o.add("wall-top", "top of the walls; not given: automatic", top);
    o.add("zone", "zone", zone);
    o.add("steps", "steps", steps);
    o.add("layers", "layers", layers);
    o.add("extent", "extent", extent);
    EXPECT_FALSE(top || zone || steps || layers || extent);
    EXPECT_EQ(o.values().at("wall-top"), "not given");
    for (const auto& i : o.infos()) {
        EXPECT_TRUE(i.optional) << i.name;
        EXPECT_EQ(i.default_text, "") << i.name;
    }
    EXPECT_EQ(o.infos()[0].type, "real");
    o.set("wall-top", "0");
    o.set("zone", "0");
    o.set("steps", "0");
    o.set("layers", "");
    o.set("extent", "0,0,1,1");
    ASSERT_TRUE(top && zone && steps && layers && extent);
    EXPECT_EQ(*top, 0.0);  // 0 is a value like any other
    EXPECT_EQ(*zone, 0);
    EXPECT_EQ(*steps, 0);
    EXPECT_EQ(*layers, "");
    EXPECT_EQ(*extent, (std::vector<double>{0, 0, 1, 1}));
    EXPECT_EQ(o.values().at("wall-top"), "0");
    EXPECT_TRUE(o.given("wall-top"));
    EXPECT_THROW(o.set("wall-top", "high"), OptionError);
    EXPECT_THROW(o.set("zone", "1.5"), OptionError);
}

// Issue 15: kebab-case names; the snake_case spelling of one still works,
// with one warning line per spelling.
TEST(OptionSet, SnakeCaseSpellingOfAKebabNameWarnsOnce) {
    double every;
    std::vector<double> box;
    std::vector<std::string> wall_point;
    OptionSet o("sph");
    o.add("time.output-every", "snapshot interval", every, 0.0);
    o.add("fluid-box", "box", box, {});
    o.add_repeatable("boundary.*.wall-point", "a point", wall_point);
    EXPECT_TRUE(o.has("time.output_every"));
    EXPECT_FALSE(o.given("time.output_every"));
    o.set("time.output_every", "0.5");
    o.set("time.output_every", "0.25");
    EXPECT_EQ(every, 0.25);
    EXPECT_TRUE(o.given("time.output-every"));
    EXPECT_TRUE(o.given("time.output_every"));
    ASSERT_EQ(o.warnings().size(), 1u);
    EXPECT_EQ(o.warnings()[0], "sph: 'time.output_every' is the old spelling of 'time.output-every'; it will stop working");
    o.set("fluid-box", "1 2");  // the declared spelling: no warning
    EXPECT_EQ(o.warnings().size(), 1u);
    o.set("fluid_box", "3");
    EXPECT_EQ(box, (std::vector<double>{3}));
    // a per-instance option: the instance's own name keeps its underscores
    o.set("boundary.left_wall.wall_point", "0 0 0");
    o.set("boundary.2.wall-point", "1 0 0");
    EXPECT_EQ(wall_point, (std::vector<std::string>{"left_wall:0 0 0", "2:1 0 0"}));
    ASSERT_EQ(o.warnings().size(), 3u);
    EXPECT_EQ(o.warnings()[2],
              "sph: 'boundary.left_wall.wall_point' is the old spelling of 'boundary.left_wall.wall-point'; it will stop working");
    EXPECT_FALSE(o.has("time.output-evry"));
    EXPECT_THROW(o.set("time_output_every", "1"), OptionError);  // the dot is not an underscore
}

// A plugin that still declares a snake_case name is taken as it is.
TEST(OptionSet, DeclaredSnakeCaseNamesTakeNoWarning) {
    double every;
    OptionSet o("sph");
    o.add("time.output_every", "", every, 0.0);
    o.set("time.output_every", "1");
    EXPECT_EQ(every, 1.0);
    EXPECT_TRUE(o.warnings().empty());
    EXPECT_THROW(o.set("time.output-every", "1"), OptionError);
}
