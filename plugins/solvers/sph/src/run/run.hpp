#pragma once
// A whole run: start state (model or checkpoint: checkpoint.hpp), the time
// loop, snapshots and checkpoints (run_output.hpp), progress lines and the
// report (run_summary.hpp).
#include <filesystem>
#include <functional>

#include "cmdhub/report.hpp"

#include "run/case_config.hpp"
#include "simulation/simulation.hpp"

namespace cmd::sph {

struct RunPaths {
    std::filesystem::path model;   // particle file (ignored when restarting)
    std::filesystem::path output;  // run folder
    std::string case_name;         // for messages
};

// Optional observer, called after every step (tests sample the state here).
using StepObserver = std::function<void(const Simulation&)>;

// Runs the case on the ranks of `comm` (collective); returns 0. Throws Error
// on every rank alike (a SolverFault's message also names the last good
// snapshot). Files are written collectively (particle files) or by rank 0.
int run_case(const CaseConfig& cfg, const RunPaths& paths, Report& report, const Communicator& comm,
             const StepObserver& observer = {});

}  // namespace cmd::sph
