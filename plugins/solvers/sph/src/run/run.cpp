// A whole run (run_case): the start, the time loop with its output schedule,
// the warnings and progress lines, and the end.
#include "run/run.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "cmdhub/error.hpp"

#include "hazard/hazard_recorder.hpp"
#include "run/checkpoint.hpp"
#include "run/run_output.hpp"
#include "run/run_summary.hpp"

namespace fs = std::filesystem;

namespace cmd::sph {

namespace {

// Errors only some ranks see while starting (a file one cannot read) are
// agreed on, so that every rank stops with the same message.
RunStart agreed_start(const CaseConfig& cfg, const fs::path& model, const Communicator& comm) {
    RunStart start;
    std::string err;
    try {
        start = load_start(cfg, model, comm);
    } catch (const std::exception& e) {
        err = e.what();
    }
    err = comm.first_error(err);
    if (!err.empty()) throw InputError(err);
    return start;
}

// A continued run continues the hazard maps, gauges and forces from the
// checkpoint's state (unless restart.hazard = afresh); a checkpoint without
// one (written before hazard states were kept, or by a run without hazard
// outputs) starts them afresh, with a warning. Returns what was done, for the report.
std::string restore_hazard(HazardRecorder& hazard, const CaseConfig& cfg, const CheckpointMeta& cp,
                           const Communicator& comm, bool talk, double t) {
    if (cfg.restart_hazard == "afresh") return "afresh (restart.hazard = afresh)";
    if (cp.hazard.empty()) {
        if (talk)
            std::cout << "sph: warning: " << cfg.restart_from
                      << " has no hazard state (an older checkpoint, or one of a run without hazard outputs): "
                         "the hazard maps, gauges and forces start afresh at t = "
                      << t << " s and cover the continued run only" << std::endl;
        return "afresh (the checkpoint has no hazard state)";
    }
    std::string err;
    try {
        hazard.restore(cp.file.parent_path() / cp.hazard, cfg.restart_from);
    } catch (const std::exception& e) {
        err = e.what();
    }
    err = comm.first_error(err);
    if (!err.empty()) throw InputError(err);
    return "continued";
}

}  // namespace

int run_case(const CaseConfig& cfg, const RunPaths& paths, Report& report, const Communicator& comm,
             const StepObserver& observer) {
    Stopwatch clock;
    const bool talk = comm.rank() == 0 && !report.quiet;
    RunStart start = agreed_start(cfg, paths.model, comm);
    const std::optional<CheckpointMeta> cp = std::move(start.checkpoint);
    Simulation sim(cfg, std::move(start.state), comm);
    RunOutput output(paths.output, comm, cp ? &*cp : nullptr);

    // Hazard maps, gauges and building forces (docs/hazard.md), sampled as the run goes.
    HazardRecorder hazard(cfg, comm);
    RunFigures fig;
    fig.restarted = cp.has_value();
    if (cp && hazard.active()) fig.hazard_restart = restore_hazard(hazard, cfg, *cp, comm, talk, sim.time());

    // The output schedule: the k-th snapshot (checkpoint) is due at k times its interval.
    std::int64_t next_snap = cp ? cp->next_snapshot : 0, next_cp = cp ? cp->next_checkpoint : 1;
    const double dt_est = sim.dt();
    auto due = [&](double every, std::int64_t k) {
        return every > 0 && sim.time() >= static_cast<double>(k) * every - 0.5 * dt_est;
    };
    if (hazard.active()) hazard.sample(sim);
    if (!cp) {
        output.snapshot(sim);
        if (cfg.output_every > 0) next_snap = 1;
    }
    if (talk) {
        std::ostringstream o;
        o << "sph: " << sim.fluid_count() << " fluid and " << sim.boundary_count()
          << " boundary particles, d0 = " << sim.d0() << " m, h = " << sim.h() << " m, c0 = " << sim.c0()
          << " m/s, dt = " << sim.dt() << " s, t = " << sim.time() << " to " << cfg.end << " s";
        if (cp) o << " (restart at step " << sim.step_count() << ")";
        std::cout << o.str() << std::endl;
        for (const auto& w : sim.warnings()) std::cout << "sph: warning: " << w << std::endl;
        // What the tsunami forcing does (issue 17): inflow sides, series, paddles, initial waves.
        for (const auto& l : sim.forcing().describe()) std::cout << "sph: " << l << std::endl;
    }

    fig.first_step = sim.step_count();
    fig.t_first = sim.time();
    double last_progress = 0;
    bool snap_at_end = false;
    Stopwatch loop_clock;
    try {
        while (sim.time() < cfg.end - 0.5 * sim.dt() &&
               (cfg.max_steps == 0 || sim.step_count() - fig.first_step < cfg.max_steps)) {
            fig.particle_steps += sim.fluid_count();
            sim.step();
            if (observer) observer(sim);
            // c0 = 10 max_speed keeps density errors near 1 % only while the flow stays below
            // max_speed (SPEC 10); say once when it does not.
            if (!fig.max_speed_exceeded && cfg.c0 <= 0 && sim.max_speed() > cfg.max_speed) {
                fig.max_speed_exceeded = true;
                if (talk) {
                    char w[256];
                    std::snprintf(w, sizeof w,
                                  "sph: warning: max|v| = %.4g m/s at t = %.4g s exceeds fluid.max_speed = %.4g m/s, "
                                  "so c0 = %.3g m/s is less than 10 max|v|; raise fluid.max_speed",
                                  sim.max_speed(), sim.time(), cfg.max_speed, sim.c0());
                    std::cout << w << std::endl;
                }
            }
            snap_at_end = false;
            if (due(cfg.output_every, next_snap)) {
                output.snapshot(sim);
                ++next_snap;
                snap_at_end = true;
            }
            if (hazard.active()) hazard.sample(sim);
            if (due(cfg.checkpoint_every, next_cp)) {
                ++next_cp;
                output.checkpoint(sim, hazard, next_snap, next_cp);
            }
            const double wall = loop_clock.seconds();
            if (talk && wall - last_progress >= cfg.progress_every) {
                last_progress = wall;
                std::cout << progress_line(sim, cfg.end, wall, sim.step_count() - fig.first_step) << std::endl;
            }
        }
    } catch (const SolverFault& f) {
        throw Error(std::string(f.what()) + "; last good snapshot: " +
                    (output.last_snapshot().empty() ? std::string("none") : output.last_snapshot()));
    }
    if (!snap_at_end) output.snapshot(sim);
    // The final checkpoint lists every snapshot, so a continued run extends the
    // series. It is written before the end's extra hazard sample: a run
    // continued from it samples on the uninterrupted run's schedule.
    if (cfg.checkpoint_every > 0) output.checkpoint(sim, hazard, next_snap, next_cp);
    if (hazard.active()) {
        hazard.sample(sim, true);
        output.on_root([&] { hazard.finish(output.folder()); });
    }
    fig.loop_seconds = comm.max(loop_clock.seconds());
    fig.total_seconds = clock.seconds();
    summarise_run(sim, output, hazard, fig, report);
    return 0;
}

}  // namespace cmd::sph
