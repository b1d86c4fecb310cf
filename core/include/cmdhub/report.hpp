#pragma once
// What a run did, machine-readable (--report FILE.json) and as a short human
// summary on stdout (SPEC 4). Plugins add their figures under their own name.
#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

namespace cmd {

class Report {
public:
    nlohmann::json json = nlohmann::json::object();

    // A line of the human summary; also kept in json["summary"].
    void say(const std::string& line);
    bool quiet = false;

    // Write atomically (temporary name, then rename).
    void write(const std::string& path) const;
};

// Wall-clock stopwatch for report timings.
class Stopwatch {
public:
    Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }
private:
    std::chrono::steady_clock::time_point t0_;
};

// Peak resident memory of this process, bytes (getrusage's ru_maxrss).
std::size_t peak_memory_bytes();

// Progress on work longer than a few seconds (SPEC 4): on a terminal a bar
// with the time left, redrawn in place; otherwise (a log file, a pipe) a plain
// line at most every few seconds. Work that ends within the first two seconds
// prints nothing. On stderr, so that stdout keeps the summary.
//
//     cmd::Progress bar(ctx.report, "elevation grid", rows);   // silent when the tool is --quiet
//     for (std::size_t j = 0; j < rows; ++j) { ...; bar.update(j + 1); }
//     bar.finish();                                            // or let it go out of scope
struct ProgressOptions {
    std::ostream* out = nullptr;          // default std::cerr
    int terminal = -1;                    // 1 bar, 0 plain lines, -1 as stderr is (isatty)
    bool quiet = false;                   // print nothing
    std::function<double()> clock;        // seconds; default a steady clock (tests pass their own)
    double silent_first_s = 2.0;          // nothing before this
    double line_every_s = 5.0;            // plain lines: at most one per this
};

class Progress {
public:
    Progress(std::string what, double total, ProgressOptions o = {});
    // Silent also when the report is quiet (the tool's --quiet, cmdsolve's ranks but 0).
    Progress(const Report& report, std::string what, double total, ProgressOptions o = {});
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    // `done` of `total` so far; `detail` (e.g. "iteration 30, residual 1e-5") follows the bar.
    void update(double done, const std::string& detail = "");
    // Ends the bar's line (or says "done" after plain lines); idempotent.
    void finish();
    ~Progress();

    // "45 s", "3 min 20 s", "1 h 05 min".
    static std::string duration_text(double seconds);

private:
    double now() const;
    std::string what_;
    double total_;
    ProgressOptions o_;
    bool tty_;
    bool finished_ = false, shown_ = false;
    Stopwatch clock_;
    double t0_ = 0, last_ = -1e300;
};

}  // namespace cmd
