#include "forcing/wave_maker.hpp"

#include "cmdhub/error.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/text.hpp"

namespace cmd::sph {

Paddle::Paddle(const PaddleConfig& cfg, const ForcingContext& ctx, double t0, double end) : cfg_(cfg) {
    if (cfg_.solitary_height) {
        GoringPaddle g;
        g.wave = {*cfg_.solitary_height, *cfg_.solitary_depth, ctx.g};
        goring_ = g;
        return;
    }
    trajectory_ = TimeSeries::read(cfg_.trajectory, 1, 1, "paddle." + cfg_.name + ".trajectory");
    const TimeSeries& s = *trajectory_;
    if (s.start() > t0)
        throw InputError(s.file() + " line " + std::to_string(s.first_line()) + ": the trajectory starts at t = " +
                         to_text(s.start()) + " s, after the run starts (t = " + to_text(t0) +
                         " s): paddle." + cfg_.name + " must be given over the whole run");
    if (s.end() < end)
        throw InputError(s.file() + " line " + std::to_string(s.last_line()) + ": the trajectory ends at t = " +
                         to_text(s.end()) + " s, before the run does (time.end = " + to_text(end) +
                         " s): paddle." + cfg_.name + " must be given over the whole run");
}

double Paddle::displacement(double t) const {
    if (goring_) return goring_->displacement(t - cfg_.start);
    // Displacement from the position at t = 0 (the model's).
    return trajectory_->at(0, t) - trajectory_->at(0, 0.0);
}

void Paddle::before_step(ParticleSet& p, double t, double dt) {
    v_ = dt > 0 ? (displacement(t + dt) - done_) / dt : 0.0;
    const auto& d = cfg_.direction;
    for (std::size_t i = 0; i < p.n_local; ++i) {
        if (p.kind[i] != kBoundary || p.group[i] != cfg_.group) continue;
        p.vx[i] = v_ * d[0];
        p.vy[i] = v_ * d[1];
        p.vz[i] = v_ * d[2];
    }
}

void Paddle::restore(const nlohmann::json& j) {
    done_ = j.at("displacement").get<double>();
    v_ = j.at("velocity").get<double>();
}

std::string Paddle::describe() const {
    std::string s = "paddle " + cfg_.name + ": boundary group " + std::to_string(cfg_.group) + " moves along (" +
                    to_text(cfg_.direction[0]) + ", " + to_text(cfg_.direction[1]) + ", " + to_text(cfg_.direction[2]) +
                    "): ";
    if (goring_) {
        s += "Goring's (1978) solitary-wave paddle, H = " + to_text(goring_->wave.H) + " m in d = " +
             to_text(goring_->wave.d) + " m, stroke " + to_text(goring_->stroke()) + " m from t = " +
             to_text(cfg_.start) + " s, crest leaving the paddle at t = " + to_text(cfg_.start + goring_->crest_time()) +
             " s";
    } else {
        s += "trajectory " + trajectory_->file() + " (t " + to_text(trajectory_->start()) + " .. " +
             to_text(trajectory_->end()) + " s, displacement " + to_text(trajectory_->min(0)) + " .. " +
             to_text(trajectory_->max(0)) + " m)";
    }
    return s;
}

}  // namespace cmd::sph
