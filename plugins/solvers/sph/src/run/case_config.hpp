#pragma once
// The case file's keys (SPEC 14), bound to members with their defaults and
// help text. cmdsolve routes `section.key = value` from the INI case file and
// `--sph.section.key VALUE` from its command line here.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cmdhub/options.hpp"

#include "forcing/forcing_config.hpp"

namespace cmd::sph {

// What the case says about one boundary group ([boundary.GROUP]).
struct BoundaryGroup {
    std::array<double, 3> velocity{0, 0, 0};  // prescribed, m/s
    bool has_wall = false;                    // Morris no-slip plane given
    std::array<double, 3> wall_point{0, 0, 0};
    std::array<double, 3> wall_normal{0, 0, 1};  // unit, pointing into the fluid
};

struct CaseConfig {
    // [time]
    double end = 1.0, dt = 0, alpha = 0.25, output_every = 0, checkpoint_every = 0;
    bool adaptive = false;
    double dt_min = 1e-9;
    std::int64_t max_steps = 0;
    double progress_every = 5.0;
    // [fluid]
    double rho0 = 1000, nu = 1e-6, c0 = 0, max_speed = 0, gamma = 7;
    bool hydrostatic_start = true;
    // [sph]
    double h_factor = 1.2, xsph_epsilon = 0.5, cell_factor = 2.5;
    double artificial_viscosity = 0, density_diffusion = 0, shifting = 0;
    bool density_diffusion_hydrostatic = false;
    int reorder_every = 100;
    double no_slip_beta_max = 1.5;
    bool viscosity_lattice_correction = false;
    bool viscosity_lattice_sheared = false;
    int dimensions = 3;
    std::string boundary = "dynamic";  // boundary/wall_boundary.hpp
    bool boundary_no_suction = false, boundary_gradient = false;
    // [forces]
    std::vector<double> gravity, body_force;
    // [domain]
    std::string periodic, open;
    std::vector<double> min, max;
    // [boundary.GROUP]
    std::vector<std::string> boundary_velocity, boundary_wall_point, boundary_wall_normal;
    // [restart]
    std::string restart_from;
    std::string restart_hazard = "continue";  // or "afresh" (hazard_recorder.hpp)
    // [parallel]
    double rebalance_ratio = 0.97;
    // [probes]
    std::string probes_file;
    double probes_every = 0;
    double probes_radius = 0;
    // [hazard] (hazard_recorder.hpp)
    std::string hazard_grid, hazard_grid_layer = "elevation";
    double hazard_every = 0, hazard_arrival_depth = 0;
    bool hazard_forces = false;
    // [inflow.NAME], [paddle.NAME], [initial-wave.NAME] (issue 17, forcing/):
    // the per-instance keys' "NAME:value" strings by key, parsed into `forcing`.
    std::map<std::string, std::vector<std::string>> forcing_keys;

    void declare(OptionSet& set);
    void declare_forcing(OptionSet& set);
    // Checks values and their combinations; throws OptionError naming the key.
    // Fills the derived fields below.
    void finalize();

    // Derived by finalize():
    std::array<bool, 3> is_periodic{false, false, false};
    std::array<bool, 6> is_open{};  // x-, x+, y-, y+, z-, z+
    std::map<std::int32_t, BoundaryGroup> groups;
    ForcingConfig forcing;
    double sound_speed() const { return c0 > 0 ? c0 : 10.0 * max_speed; }
};

}  // namespace cmd::sph
