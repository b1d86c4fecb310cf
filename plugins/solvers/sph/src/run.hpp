#pragma once
// A whole run: start state (model or checkpoint), the time loop, snapshots
// with their XDMF series, checkpoints, progress lines, and the report.
#include <filesystem>
#include <functional>

#include "cmdhub/report.hpp"

#include "case_config.hpp"
#include "simulation.hpp"

namespace cmd::sph {

struct RunPaths {
    std::filesystem::path model;   // particle file (ignored when restarting)
    std::filesystem::path output;  // run folder
    std::string case_name;         // for messages
};

// Optional observer, called after every step (tests sample the state here).
using StepObserver = std::function<void(const Simulation&)>;

// Reads the start state: the model, or the checkpoint named by restart.from.
StartState load_start(const CaseConfig& cfg, const std::filesystem::path& model);

// Runs the case; returns 0. Throws Error (a SolverFault's message also names
// the last good snapshot).
int run_case(const CaseConfig& cfg, const RunPaths& paths, Report& report, int rank,
             const StepObserver& observer = {});

}  // namespace cmd::sph
