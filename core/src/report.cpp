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

Progress::Progress(std::string what, double total, double after_seconds)
    : what_(std::move(what)), total_(total), tty_(isatty(STDERR_FILENO) != 0), after_(after_seconds) {}

void Progress::update(double done, const std::string& detail) {
    double t = clock_.seconds();
    if (t < after_) return;                   // short work prints nothing
    if (t - last_ < (tty_ ? 0.2 : 5.0)) return;
    last_ = t;
    double frac = total_ > 0 ? done / total_ : 0;
    if (frac > 1) frac = 1;
    if (tty_) {
        int w = 30, k = static_cast<int>(frac * w);
        // \033[K clears what a longer line left to the right.
        std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% %s\033[K", what_.c_str(), k, "##############################",
                     w - k, "", 100 * frac, detail.c_str());
    } else {
        std::fprintf(stderr, "%s: %.0f%% (%.0f s)%s%s\n", what_.c_str(), 100 * frac, t, detail.empty() ? "" : ", ",
                     detail.c_str());
    }
}

void Progress::finish() {
    if (finished_) return;
    finished_ = true;
    if (tty_ && last_ > 0) std::fprintf(stderr, "\r%s done (%.1f s)\033[K\n", what_.c_str(), clock_.seconds());
}

Progress::~Progress() { finish(); }

}  // namespace cmd
