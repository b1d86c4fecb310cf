#include "cmdhub/report.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/error.hpp"

#include <fmt/format.h>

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
    rusage u{};
    if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
    return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux: KiB
}

Progress::Progress(std::string what, double total, ProgressOptions o)
    : what_(std::move(what)), total_(total), o_(std::move(o)),
      tty_(o_.terminal < 0 ? isatty(STDERR_FILENO) != 0 : o_.terminal == 1) {
    if (!o_.out) o_.out = &std::cerr;
    t0_ = now();
}

Progress::Progress(const Report& report, std::string what, double total, ProgressOptions o)
    : Progress(std::move(what), total, [&] {
          o.quiet = o.quiet || report.quiet;
          return std::move(o);
      }()) {}

double Progress::now() const { return o_.clock ? o_.clock() : clock_.seconds(); }

std::string Progress::duration_text(double s) {
    if (!(s >= 0) || !std::isfinite(s)) return "?";
    const long n = std::lround(s);
    if (n < 60) return std::to_string(n) + " s";
    if (n < 3600) return std::to_string(n / 60) + " min " + std::to_string(n % 60) + " s";
    const long m = (n % 3600) / 60;
    return std::to_string(n / 3600) + " h " + (m < 10 ? "0" : "") + std::to_string(m) + " min";
}

void Progress::update(double done, const std::string& detail) {
    if (o_.quiet || finished_) return;
    const double t = now() - t0_;
    if (t < o_.silent_first_s) return;  // short work prints nothing
    if (t - last_ < (tty_ ? 0.2 : o_.line_every_s)) return;
    last_ = t;
    double frac = total_ > 0 ? done / total_ : 0;
    frac = std::clamp(frac, 0.0, 1.0);
    // Time left from the mean rate so far; not guessed before 1 % is done.
    const std::string left = frac >= 0.01 ? duration_text(t * (1 - frac) / frac) + " left" : "estimating";
    std::ostream& out = *o_.out;
    if (tty_) {
        const int w = 30, k = static_cast<int>(frac * w);
        out << "\r" << what_ << " [" << std::string(k, '#') << std::string(w - k, ' ') << "] "
            << fmt::format("{:3.0f}%", 100 * frac) << "  " << left << (detail.empty() ? "" : "  " + detail)
            << "\033[K" << std::flush;
    } else {
        out << what_ << ": " << fmt::format("{:.0f}%", 100 * frac) << " after " << duration_text(t) << ", "
            << left << (detail.empty() ? "" : ", " + detail) << "\n" << std::flush;
    }
    shown_ = true;
}

void Progress::finish() {
    if (finished_) return;
    finished_ = true;
    if (o_.quiet || !shown_) return;
    const std::string line = what_ + ": done in " + duration_text(now() - t0_);
    if (tty_)
        *o_.out << "\r" << line << std::string(40, ' ') << "\n" << std::flush;
    else
        *o_.out << line << "\n" << std::flush;
}

Progress::~Progress() { finish(); }

}  // namespace cmd
