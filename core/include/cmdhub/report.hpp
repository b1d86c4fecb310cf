#pragma once
// What a run did, machine-readable (--report FILE.json) and as a short human
// summary on stdout (SPEC 4). Plugins add their figures under their own name.
#include <chrono>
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

// Peak resident memory of this process, bytes (from /proc/self/status VmHWM).
std::size_t peak_memory_bytes();

// Progress on work longer than a few seconds: a bar on a terminal, plain
// lines (at most every few seconds) otherwise. Nothing is shown before
// `after_seconds`; `detail` (e.g. "iteration 30, residual 1e-5") follows the bar.
class Progress {
public:
    Progress(std::string what, double total, double after_seconds = 2.0);
    void update(double done, const std::string& detail = "");
    void finish();
    ~Progress();
private:
    std::string what_;
    double total_;
    bool tty_;
    double after_;
    bool finished_ = false;
    Stopwatch clock_;
    double last_ = -1e9;
};

}  // namespace cmd
