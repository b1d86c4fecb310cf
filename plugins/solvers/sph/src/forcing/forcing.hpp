#pragma once
// The tsunami forcing of a run (issue 17), as the Simulation sees it: the
// inflow boundaries (inflow.hpp), wave makers (wave_maker.hpp) and initial
// waves (initial_wave.hpp) of the case, behind a few calls the Simulation
// makes at fixed points:
//   construction: apply_initial_waves() on the model's particles, then
//                 initial_surface()/initial_velocity() in the hydrostatic
//                 start, then start() once the particles are on their ranks;
//   each step:    before_step() (paddle velocities), assign_densities()
//                 before each pair pass (the buffers' density), after_step()
//                 at the end (the buffers' conversions, removal, refilling);
//   checkpoints:  state() (JSON), given back to start() by a restart.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/particle_file.hpp"

#include "forcing/forcing_config.hpp"
#include "forcing/inflow.hpp"
#include "forcing/initial_wave.hpp"
#include "forcing/wave_maker.hpp"

namespace cmd::sph {

class Forcing {
public:
    Forcing() = default;
    // Reads every file the forcing sections name and checks them against the
    // run ([t0, end]); `boundary_velocity_groups`: groups the case moves with
    // [boundary.GROUP] velocity (a paddle's group cannot be one). Throws
    // InputError/OptionError naming the key, file and line.
    void configure(const ForcingConfig& cfg, const ForcingContext& ctx, double t0, double end,
                   const std::vector<std::int32_t>& boundary_velocity_groups, const std::array<double, 3>& gravity);
    bool active() const { return !inflows_.empty() || !paddles_.empty() || !waves_.empty(); }
    bool has_inflows() const { return !inflows_.empty(); }

    // New runs: the initial waves' particles (this rank's share of the model).
    // Throws InputError when the model carries solver fields (a snapshot).
    void apply_initial_waves(ParticleData& m);
    // The water surface and velocity the start gives a fluid particle of an
    // initial wave's region (nothing for other particles).
    std::optional<double> initial_surface(double x, double y, std::int32_t group) const;
    bool initial_velocity(double x, double y, std::int32_t group, double& vx, double& vy, double& vz) const;

    // Once the particles are on their ranks: a new run's buffers and checks,
    // or (checkpoint_state not empty) a continued run's state. Collective.
    void start(ParticleSet& p, const std::string& checkpoint_state, const std::array<double, 3>& domain_lo,
               const std::array<double, 3>& domain_hi);
    void before_step(ParticleSet& p, double t, double dt);
    void assign_densities(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const;
    // At the end of a step of length dt that reached time t. Collective.
    void after_step(ParticleSet& p, double t, double dt);

    // How far beyond a buffer particle its density samples the water (the halo must reach it).
    double ghost_node_reach() const;
    std::string state() const;          // collective
    nlohmann::json summary() const;     // collective
    // Lines saying what the forcing does, for the start of the run.
    std::vector<std::string> describe() const;
    const std::vector<InflowZone>& inflows() const { return inflows_; }
    const std::vector<Paddle>& paddles() const { return paddles_; }
    std::uint64_t next_id() const { return next_id_; }

private:
    ForcingContext ctx_;
    std::vector<InflowZone> inflows_;
    std::vector<Paddle> paddles_;
    std::vector<InitialWave> waves_;
    std::uint64_t next_id_ = 0;
};

}  // namespace cmd::sph
