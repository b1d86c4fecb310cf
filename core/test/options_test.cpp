#include <gtest/gtest.h>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"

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
