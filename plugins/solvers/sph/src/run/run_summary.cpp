#include "run/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cmd::sph {

std::string hms(double s) {
    char b[32];
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
    else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
    else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
    return b;
}

std::string progress_line(const Simulation& sim, double end, double wall, std::int64_t steps_done) {
    const double rate = static_cast<double>(steps_done) / wall;
    const double left = (end - sim.time()) / sim.dt() / rate;
    char b[400];
    std::snprintf(b, sizeof b,
                  "sph: step %lld  t = %.4g s  dt = %.3g s  max|v| = %.4g m/s  fluid %zu  "
                  "boundary %zu  removed %llu  %.1f steps/s  left %s",
                  static_cast<long long>(sim.step_count()), sim.time(), sim.dt(), sim.max_speed(), sim.fluid_count(),
                  sim.boundary_count(), static_cast<unsigned long long>(sim.removed_fluid()), rate, hms(left).c_str());
    std::string line = b;
    if (sim.comm().size() > 1) {
        std::snprintf(b, sizeof b, "  ranks %d  R = %.3f  rebalanced %d", sim.comm().size(), sim.balance(),
                      sim.rebalances());
        line += b;
    }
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
    j["balance"] = sim.balance();
    j["communicated_bytes_per_step"] = steps > 0 ? bytes_sent / static_cast<double>(steps) : 0.0;
    j["removed_fluid"] = sim.removed_fluid();
    j["removed_boundary"] = sim.removed_boundary();
    j["max_speed"] = sim.max_speed();
    j["max_speed_exceeded"] = f.max_speed_exceeded;  // fluid.max_speed was passed at some step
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
            char b[400];
            std::snprintf(b, sizeof b,
                          "sph: inflow %s: %llu particles entered, %llu left; volume in %.6g %s against %.6g "
                          "from the series' flux",
                          name.c_str(), static_cast<unsigned long long>(z["entered_particles"].get<std::uint64_t>()),
                          static_cast<unsigned long long>(z["left_particles"].get<std::uint64_t>()),
                          z["displaced_volume"].get<double>(), z["volume_unit"].get<std::string>().c_str(),
                          z["prescribed_volume"].get<double>());
            report.say(b);
        }
    }

    std::ostringstream o;
    o << "sph: " << steps << " steps to t = " << sim.time() << " s in " << hms(wall) << " ("
      << static_cast<double>(steps) / std::max(wall, 1e-9) << " steps/s, " << pps << " fluid particle-steps/s";
    if (comm.size() > 1)
        o << " on " << comm.size() << " ranks, " << pps / comm.size() << " per rank; " << sim.rebalances()
          << " re-balances, R = " << sim.balance();
    o << "); " << sim.fluid_count() << " fluid, " << sim.boundary_count() << " boundary, " << sim.removed_fluid()
      << " fluid removed at open sides";
    report.say(o.str());
    report.say("sph: " + std::to_string(out.series().size()) + " snapshots, series " + series +
               (out.has_checkpoint() ? ", checkpoint " + checkpoint : std::string()));
    if (hazard.active()) {
        std::string files;
        for (const auto& name : hazard.files()) files += (files.empty() ? "" : ", ") + (out.folder() / name).string();
        report.say("sph: hazard outputs " + files);
    }
}

}  // namespace cmd::sph
