#include "cmdhub/report.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/error.hpp"

namespace cmd {

void Report::say(const std::string& line) {
    json["summary"].push_back(line);
    if (!quiet) std::cout << line << "\n" << std::flush;
}

void Report::write(const std::string& path) const {
    AtomicOutput out;
    auto tmp = out.add(path);
    std::ofstream f(tmp);
    f << json.dump(2) << "\n";
    f.close();
    if (!f) throw Error(path + ": cannot write the report");
    out.commit();
}

std::size_t peak_memory_bytes() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
    return 0;
}

Progress::Progress(std::string what, double total)
    : what_(std::move(what)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(double done) {
    double t = clock_.seconds();
    if (t < 2.0) return;                      // short work prints nothing
    if (t - last_ < (tty_ ? 0.2 : 5.0)) return;
    last_ = t;
    double frac = total_ > 0 ? done / total_ : 0;
    if (frac > 1) frac = 1;
    if (tty_) {
        int w = 30, k = static_cast<int>(frac * w);
        std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%%", what_.c_str(), k, "##############################", w - k,
                     "", 100 * frac);
    } else {
        std::fprintf(stderr, "%s: %.0f%% (%.0f s)\n", what_.c_str(), 100 * frac, t);
    }
}

void Progress::finish() {
    if (finished_) return;
    finished_ = true;
    if (tty_ && last_ > 0) std::fprintf(stderr, "\r%s done%40s\n", what_.c_str(), "");
}

Progress::~Progress() { finish(); }

std::string thousands(std::size_t n) {
    // Digits from the right, a comma every three (appended, then reversed:
    // no insert into the middle, which GCC 12 warns about falsely, bug 105651).
    std::string r;
    int k = 0;
    do {
        if (k++ == 3) r.push_back(','), k = 1;
        r.push_back(char('0' + n % 10));
        n /= 10;
    } while (n);
    return std::string(r.rbegin(), r.rend());
}

std::string format_number(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

}  // namespace cmd
