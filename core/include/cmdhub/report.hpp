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

// For summary lines: 12345678 -> "12,345,678"; one number through a printf
// format, format_number("%.3f", x).
std::string thousands(std::size_t n);
std::string format_number(const char* format, double v);

// Peak resident memory of this process, bytes (from /proc/self/status VmHWM).
std::size_t peak_memory_bytes();

// Progress on work longer than a few seconds: a bar on a terminal, plain
// lines (at most every few seconds) otherwise.
class Progress {
public:
    Progress(std::string what, double total);
    void update(double done);
    void finish();
    ~Progress();
private:
    std::string what_;
    double total_;
    bool tty_;
    bool finished_ = false;
    Stopwatch clock_;
    double last_ = -1e9;
};

}  // namespace cmd
