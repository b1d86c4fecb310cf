#pragma once
// Small pieces the Simulation's source files share (not part of its interface).
#include <string>

#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace cmd::sph::detail {

// Adds the seconds of its lifetime to `total` (Simulation::StepTimes).
class Timed {
public:
    explicit Timed(double& total) : total_(total) {}
    ~Timed() { total_ += clock_.seconds(); }
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;
private:
    double& total_;
    cmd::Stopwatch clock_;
};

// A number in a message, 6 significant digits.
inline std::string fmt(double v) { return to_text(v, 6); }

inline const char* const kSide[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
inline const char* const kAxis[3] = {"x", "y", "z"};

}  // namespace cmd::sph::detail
