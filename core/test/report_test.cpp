#include <gtest/gtest.h>

#include <sstream>
#include <utility>
#include <vector>

#include "cmdhub/report.hpp"

using namespace cmd;

namespace {
// What a Progress of `total` writes (a bar when `bar`, else plain lines) for
// updates {time s, done}, then finish() at `end_s` on the same clock.
std::string drawn(const std::string& what, double total, bool bar, const std::vector<std::pair<double, double>>& at,
                  double end_s, bool quiet = false) {
    double t = 0;
    std::ostringstream out;
    Progress p(what, total, {&out, bar ? 1 : 0, quiet, [&t] { return t; }});
    for (const auto& [time, done] : at) {
        t = time;
        p.update(done);
    }
    t = end_s;
    p.finish();
    return out.str();
}
}  // namespace

TEST(Progress, PlainLinesWithTimeLeftWhenNotATerminal) {
    std::vector<std::pair<double, double>> at;
    for (int i = 1; i <= 100; ++i) at.push_back({i / 5.0, i});  // 20 s in all
    // No line in the first 2 s, then at most one per 5 s, then "done".
    EXPECT_EQ(drawn("gridding", 100, false, at, 20),
              "gridding: 10% after 2 s, 18 s left\n"
              "gridding: 35% after 7 s, 13 s left\n"
              "gridding: 60% after 12 s, 8 s left\n"
              "gridding: 85% after 17 s, 3 s left\n"
              "gridding: done in 20 s\n");
    // No guess at the time left before 1 % is done.
    EXPECT_EQ(drawn("run", 1000, false, {{10, 5}}, 10), "run: 0% after 10 s, estimating\nrun: done in 10 s\n");
}

TEST(Progress, ABarOnATerminalRedrawnInPlace) {
    const std::string bar25 = "\rparticles [" + std::string(7, '#') + std::string(23, ' ') + "]  25%  9 s left\033[K";
    const std::string bar50 = "\rparticles [" + std::string(15, '#') + std::string(15, ' ') + "]  50%  6 s left\033[K";
    // (at 3.1 s no redraw: at most one per 0.2 s)
    EXPECT_EQ(drawn("particles", 4, true, {{3, 1}, {3.1, 2}, {6, 2}}, 12),
              bar25 + bar50 + "\rparticles: done in 12 s" + std::string(40, ' ') + "\n");
}

TEST(Progress, ShortWorkAndQuietPrintNothing) {
    EXPECT_EQ(drawn("quick", 10, true, {{1.9, 10}}, 1.95), "");
    EXPECT_EQ(drawn("quiet", 10, false, {{100, 5}}, 200, /*quiet=*/true), "");
    // From a report: quiet with it (the tool's --quiet, cmdsolve's ranks but 0).
    for (bool quiet : {true, false}) {
        double t = 0;
        std::ostringstream out;
        Report r;
        r.quiet = quiet;
        Progress p(r, "x", 1, {&out, 0, false, [&t] { return t; }});
        t = 3;
        p.update(0.5);
        EXPECT_EQ(out.str().empty(), quiet) << out.str();
    }
}

TEST(Progress, DurationText) {
    EXPECT_EQ(Progress::duration_text(0.4), "0 s");
    EXPECT_EQ(Progress::duration_text(59.4), "59 s");
    EXPECT_EQ(Progress::duration_text(200), "3 min 20 s");
    EXPECT_EQ(Progress::duration_text(3600 + 5 * 60 + 7), "1 h 05 min");
}

TEST(Report, PeakMemoryIsThisProcesssHighWaterMark) {
    const std::size_t before = peak_memory_bytes();
    EXPECT_GT(before, 1u << 20);  // a running test holds more than 1 MiB
    std::vector<char> big(256u << 20, 1);  // touch 256 MiB
    volatile char sink = big[big.size() / 2];
    (void)sink;
    EXPECT_GE(peak_memory_bytes(), before + (200u << 20));
}
