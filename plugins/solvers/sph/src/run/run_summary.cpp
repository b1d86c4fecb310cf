#include "run/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cmdhub/text.hpp"
#include "simulation/simd_path.hpp"

namespace cmd::sph {

std::string hms(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    return Progress::duration_text(s);
}

std::string progress_line(const Simulation& sim, double end, double wall, std::int64_t steps_done) {
    const double rate = static_cast<double>(steps_done) / wall;
    const double left = (end - sim.time()) / sim.dt() / rate;
    std::string line = "sph: step " + std::to_string(sim.step_count()) + "  t = " + to_text(sim.time(), 4) +
                       " s  dt = " + to_text(sim.dt(), 3) + " s  max|v| = " + to_text(sim.max_speed(), 4) +
                       " m/s  fluid " + std::to_string(sim.fluid_count()) + "  boundary " +
                       std::to_string(sim.boundary_count()) + "  removed " + std::to_string(sim.removed_fluid()) +
                       (sim.removed_splash() ? "  splashes " + std::to_string(sim.removed_splash()) : std::string()) +
                       "  " + to_fixed(rate, 1) + " steps/s  left " + hms(left);
    if (sim.comm().size() > 1)
        line += "  ranks " + std::to_string(sim.comm().size()) + "  R = " + to_fixed(sim.balance(), 3) +
                "  rebalanced " + std::to_string(sim.rebalances());
    return line;
}

void summarise_run(const Simulation& sim, const RunOutput& out, const HazardRecorder& hazard, const RunFigures& f,
                   Report& report) {
    const Communicator& comm = sim.comm();
    const double wall = f.loop_seconds;
    const std::int64_t steps = sim.step_count() - f.first_step;
    const double bytes_sent = comm.sum(static_cast<double>(sim.bytes_sent()));
    const double ghosts_peak = comm.max(static_cast<double>(sim.ghost_count()));
    const double peak_memory = comm.max(static_cast<double>(peak_memory_bytes()));
    const double pps = wall > 0 ? static_cast<double>(f.particle_steps) / wall : 0;
    const std::string series = out.series_file().string();
    const std::string checkpoint = (out.folder() / "checkpoint.json").string();
    auto& j = report.json["sph"];
    j["steps"] = steps;
    j["last_step"] = sim.step_count();
    j["time_start"] = f.t_first;
    j["time_end"] = sim.time();
    j["dt"] = sim.dt();
    j["d0"] = sim.d0();
    j["h"] = sim.h();
    j["c0"] = sim.c0();
    j["viscous_lattice_factor"] = sim.viscous_lattice_factor();
    j["fluid_particles"] = sim.fluid_count();
    j["boundary_particles"] = sim.boundary_count();
    j["ghost_particles_peak"] = ghosts_peak;  // on the rank with most
    j["ranks"] = comm.size();
    j["rebalances"] = sim.rebalances();
    j["simd_path"] = simd_path_name(simd_path());
    j["balance"] = sim.balance();
    j["communicated_bytes_per_step"] = steps > 0 ? bytes_sent / static_cast<double>(steps) : 0.0;
    j["removed_fluid"] = sim.removed_fluid();
    j["removed_boundary"] = sim.removed_boundary();
    j["removed_splash"] = sim.removed_splash();
    j["max_speed"] = sim.max_speed();
    j["max_speed_exceeded"] = f.max_speed_exceeded;  // fluid.max-speed was passed at some step
    j["wall_seconds"] = f.total_seconds;
    j["steps_per_second"] = wall > 0 ? static_cast<double>(steps) / wall : 0;
    j["fluid_particle_steps_per_second"] = pps;
    j["fluid_particle_steps_per_second_per_rank"] = pps / comm.size();
    j["bytes_per_particle"] = sim.bytes_per_particle();
    j["peak_memory_bytes"] = peak_memory;  // of the largest rank
    j["snapshots"] = out.series().size();
    j["series"] = series;
    j["last_snapshot"] = out.last_snapshot();
    if (out.has_checkpoint()) j["checkpoint"] = checkpoint;
    j["restarted"] = f.restarted;
    if (hazard.active()) {
        j["hazard"] = hazard.summary();
        j["hazard"]["files"] = hazard.files();
        if (f.restarted) j["hazard"]["restart"] = f.hazard_restart;
    }

    // The tsunami forcing (issue 17): water in and out through each inflow side, paddles' strokes.
    if (sim.forcing().active()) {
        j["forcing"] = sim.forcing().summary();
        const nlohmann::json inflows = j["forcing"].value("inflow", nlohmann::json::object());
        for (const auto& [name, z] : inflows.items()) {
            report.say("sph: inflow " + name + ": " + std::to_string(z["entered_particles"].get<std::uint64_t>()) +
                       " particles entered, " + std::to_string(z["left_particles"].get<std::uint64_t>()) +
                       " left; volume in " + to_text(z["displaced_volume"].get<double>()) + " " +
                       z["volume_unit"].get<std::string>() + " against " +
                       to_text(z["prescribed_volume"].get<double>()) + " from the series' flux");
        }
    }

    std::string o = "sph: " + std::to_string(steps) + " steps to t = " + to_text(sim.time()) + " s in " + hms(wall) +
                    " (" + to_text(static_cast<double>(steps) / std::max(wall, 1e-9)) + " steps/s, " + to_text(pps) +
                    " fluid particle-steps/s";
    if (comm.size() > 1)
        o += " on " + std::to_string(comm.size()) + " ranks, " + to_text(pps / comm.size()) + " per rank; " +
             std::to_string(sim.rebalances()) + " re-balances, R = " + to_text(sim.balance());
    o += "); " + std::to_string(sim.fluid_count()) + " fluid, " + std::to_string(sim.boundary_count()) + " boundary, " +
         std::to_string(sim.removed_fluid()) + " fluid removed at open sides, " + std::to_string(sim.removed_splash()) +
         " as splashes";
    report.say(o);
    report.say("sph: " + std::to_string(out.series().size()) + " snapshots, series " + series +
               (out.has_checkpoint() ? ", checkpoint " + checkpoint : std::string()));
    if (hazard.active()) {
        std::string files;
        for (const auto& name : hazard.files()) files += (files.empty() ? "" : ", ") + (out.folder() / name).string();
        report.say("sph: hazard outputs " + files);
    }
}

}  // namespace cmd::sph
