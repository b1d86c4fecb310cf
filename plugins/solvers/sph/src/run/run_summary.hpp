#pragma once
// What a run tells its user: the progress line while it goes, and at the end
// the summary lines and the report's "sph" section (report.json).
#include <cstdint>
#include <string>

#include "cmdhub/report.hpp"

#include "hazard/hazard_recorder.hpp"
#include "run/run_output.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

// "12 s", "3.5 min", "2.1 h"; "?" when not known.
std::string hms(double seconds);

// One progress line (rank 0 prints it): step, time, dt, speed, counts, rate, time left.
std::string progress_line(const Simulation& sim, double end, double wall_seconds, std::int64_t steps_done);

// The loop's own figures, beside what the Simulation and the outputs know.
struct RunFigures {
    double t_first = 0;                // simulated time at the start of the loop
    std::int64_t first_step = 0;
    double loop_seconds = 0;           // wall clock of the loop (the largest rank's)
    double total_seconds = 0;          // wall clock since run_case began (this rank's)
    std::uint64_t particle_steps = 0;  // fluid particle-steps
    bool max_speed_exceeded = false;
    bool restarted = false;
    std::string hazard_restart;        // "continued", or why afresh
};

// Fills report.json["sph"] and says the summary lines. Collective (the
// figures of every rank are reduced).
void summarise_run(const Simulation& sim, const RunOutput& out, const HazardRecorder& hazard, const RunFigures& f,
                   Report& report);

}  // namespace cmd::sph
