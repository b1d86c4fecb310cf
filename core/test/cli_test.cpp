#include <gtest/gtest.h>

#include "cmdhub/cli.hpp"

using namespace cmd;

TEST(SplitPluginOptions, ValuesFlagsAndTheRest) {
    std::vector<std::string> args = {"tool",   "--from", "dmd", "--dmd.dz", "2",  "--particles.extent=-1,-2,3,4",
                                     "--dmd.ignore-contour-z", "--to", "x", "--particles.d0", "-0.5", "--sph.time.end", "3"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    std::vector<PluginOption> opts;
    auto rest = split_plugin_options(static_cast<int>(argv.size()), argv.data(), opts);
    EXPECT_EQ(rest, (std::vector<std::string>{"--from", "dmd", "--to", "x"}));
    ASSERT_EQ(opts.size(), 5u);
    EXPECT_EQ(opts[0].plugin, "dmd");
    EXPECT_EQ(opts[0].name, "dz");
    EXPECT_EQ(opts[0].value, "2");
    EXPECT_EQ(opts[1].value, "-1,-2,3,4");       // '=' form keeps a leading minus
    EXPECT_EQ(opts[2].value, "true");            // a flag followed by another option
    EXPECT_EQ(opts[3].value, "-0.5");            // a negative number is a value, not an option
    EXPECT_EQ(opts[4].plugin, "sph");
    EXPECT_EQ(opts[4].name, "time.end");         // everything after the first dot
}
