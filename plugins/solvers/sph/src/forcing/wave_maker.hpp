#pragma once
// Wave makers (issue 17): a boundary group moved along a prescribed
// trajectory, as laboratory paddles are driven: displacement X(t) along a
// direction, from a CSV file (t,displacement) or Goring's (1978) solitary-
// wave law (solitary_wave.hpp). Before each step the group's particles get
// the velocity that takes them from where they are to X(t + dt) in the step
// (so the motion follows the trajectory to rounding, with any dt).
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "forcing/forcing_config.hpp"
#include "forcing/inflow.hpp"
#include "forcing/solitary_wave.hpp"
#include "forcing/time_series.hpp"
#include "simulation/particle_set.hpp"

namespace cmd::sph {

class Paddle {
public:
    // Reads the trajectory; throws InputError when it does not cover the run
    // [t0, end] (naming the file and its first or last line).
    Paddle(const PaddleConfig& cfg, const ForcingContext& ctx, double t0, double end);
    // Displacement along the direction at time t, m (from the start position).
    double displacement(double t) const;
    // Sets the group's local particles' velocity for the step [t, t + dt].
    void before_step(ParticleSet& p, double t, double dt);
    // The step was dt long (adaptive time steps may differ from the one planned).
    void after_step(double dt) { done_ += v_ * dt; }
    const PaddleConfig& config() const { return cfg_; }
    std::string describe() const;
    nlohmann::json state() const { return {{"name", cfg_.name}, {"displacement", done_}, {"velocity", v_}}; }
    void restore(const nlohmann::json& j);
    double done() const { return done_; }

private:
    PaddleConfig cfg_;
    std::optional<TimeSeries> trajectory_;
    std::optional<GoringPaddle> goring_;
    double done_ = 0;  // displacement applied so far
    double v_ = 0;     // speed of the last step
};

}  // namespace cmd::sph
