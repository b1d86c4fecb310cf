#include "forcing/forcing.hpp"

#include <algorithm>
#include <cmath>

#include "cmdhub/error.hpp"
#include "cmdhub/text.hpp"

namespace cmd::sph {

void Forcing::configure(const ForcingConfig& cfg, const ForcingContext& ctx, double t0, double end,
                        const std::vector<std::int32_t>& boundary_velocity_groups,
                        const std::array<double, 3>& gravity) {
    ctx_ = ctx;
    inflows_.clear();
    paddles_.clear();
    waves_.clear();
    if (!cfg.any()) return;
    if (gravity[0] != 0 || gravity[1] != 0 || !(gravity[2] < 0))
        throw OptionError("sph: forces.gravity: the tsunami forcing (inflow, paddle, initial-wave sections) needs "
                          "gravity along -z (0 0 -g)");
    int index = 0;
    for (const auto& c : cfg.inflows) inflows_.emplace_back(c, ctx_, index++);
    for (const auto& c : cfg.paddles) {
        if (std::find(boundary_velocity_groups.begin(), boundary_velocity_groups.end(), c.group) !=
            boundary_velocity_groups.end())
            throw OptionError("sph: paddle." + c.name + ".group: group " + std::to_string(c.group) +
                              " also has [boundary." + std::to_string(c.group) +
                              "] velocity; a group moves one way");
        paddles_.emplace_back(c, ctx_, t0, end);
    }
    for (const auto& c : cfg.initial_waves) waves_.emplace_back(c, ctx_);
}

void Forcing::apply_initial_waves(ParticleData& m) {
    if (waves_.empty()) return;
    if (ctx_.comm.max(static_cast<std::int64_t>(m.has_solver_fields())) > 0)
        throw InputError("initial-wave: the model carries solver fields (a snapshot used as a model); an initial "
                         "wave is made on a model at rest");
    // Ids for the particles added: above every id of the model.
    std::int64_t idmax = 0;
    for (auto id : m.id) idmax = std::max<std::int64_t>(idmax, static_cast<std::int64_t>(id));
    std::uint64_t next = static_cast<std::uint64_t>(ctx_.comm.max(idmax)) + 1;
    for (auto& w : waves_) w.apply(m, next);
}

std::optional<double> Forcing::initial_surface(double x, double y, std::int32_t group) const {
    for (const auto& w : waves_)
        if (w.region() == group) return w.still_level() + w.eta(x, y);
    return std::nullopt;
}

bool Forcing::initial_velocity(double x, double y, std::int32_t group, double& vx, double& vy, double& vz) const {
    for (const auto& w : waves_)
        if (w.region() == group) {
            w.velocity(x, y, vx, vy, vz);
            return true;
        }
    return false;
}

void Forcing::start(ParticleSet& p, const std::string& checkpoint_state, const std::array<double, 3>& lo,
                    const std::array<double, 3>& hi) {
    if (!active()) {
        if (!checkpoint_state.empty() && checkpoint_state != "null")
            throw InputError("the checkpoint's run had inflow or paddle sections the case has not (a restart "
                             "continues the same forcing)");
        return;
    }
    const Communicator& comm = ctx_.comm;
    for (const auto& pd : paddles_) {
        std::uint64_t found = 0;
        for (std::size_t i = 0; i < p.n_local; ++i) found += p.kind[i] == kBoundary && p.group[i] == pd.config().group;
        if (comm.sum(found) == 0)
            throw InputError("paddle." + pd.config().name + ": the model has no boundary particles in group " +
                             std::to_string(pd.config().group) + " (paddle." + pd.config().name + ".group)");
    }
    if (!checkpoint_state.empty()) {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(checkpoint_state);
            next_id_ = j.at("next_id").get<std::uint64_t>();
            const auto& zi = j.at("inflow");
            if (zi.size() != inflows_.size())
                throw InputError("inflow: the checkpoint's run had " + std::to_string(zi.size()) +
                                 " inflow sections, the case has " + std::to_string(inflows_.size()) +
                                 " (a restart continues the same forcing)");
            for (std::size_t k = 0; k < inflows_.size(); ++k) inflows_[k].restore(zi.at(k));
            const auto& pj = j.at("paddle");
            if (pj.size() != paddles_.size())
                throw InputError("paddle: the checkpoint's run had " + std::to_string(pj.size()) +
                                 " paddle sections, the case has " + std::to_string(paddles_.size()));
            for (std::size_t k = 0; k < paddles_.size(); ++k) paddles_[k].restore(pj.at(k));
        } catch (const nlohmann::json::exception& e) {
            throw InputError(std::string("the checkpoint's forcing state is unreadable (") + e.what() + ")");
        }
        return;
    }
    if (inflows_.empty() && paddles_.empty()) return;
    // A checkpoint made before the forcing's state was kept, or a new run.
    std::int64_t idmax = 0;
    for (std::size_t i = 0; i < p.n_local; ++i) idmax = std::max<std::int64_t>(idmax, static_cast<std::int64_t>(p.id[i]));
    next_id_ = static_cast<std::uint64_t>(comm.max(idmax)) + 1;
    for (auto& z : inflows_) z.start(p, next_id_, lo, hi);
}

void Forcing::before_step(ParticleSet& p, double t, double dt) {
    for (auto& pd : paddles_) pd.before_step(p, t, dt);
}

void Forcing::assign_densities(ParticleSet& p, const CellList& cells, const CubicSplineKernel& kernel) const {
    for (const auto& z : inflows_) z.assign_densities(p, cells, kernel);
}

void Forcing::after_step(ParticleSet& p, double t, double dt) {
    for (auto& pd : paddles_) pd.after_step(dt);
    for (auto& z : inflows_) z.after_step(p, t, dt, next_id_);
}

double Forcing::ghost_node_reach() const {
    double r = 0;
    for (const auto& z : inflows_) r = std::max(r, z.ghost_node_reach());
    return r;
}

std::string Forcing::state() const {
    nlohmann::json j;
    j["next_id"] = next_id_;
    j["inflow"] = nlohmann::json::array();
    for (const auto& z : inflows_) j["inflow"].push_back(z.state());
    j["paddle"] = nlohmann::json::array();
    for (const auto& pd : paddles_) j["paddle"].push_back(pd.state());
    return j.dump();
}

nlohmann::json Forcing::summary() const {
    nlohmann::json j;
    for (const auto& z : inflows_) j["inflow"][z.config().name] = z.summary();
    for (const auto& pd : paddles_) j["paddle"][pd.config().name] = {{"displacement", pd.done()}};
    return j;
}

std::vector<std::string> Forcing::describe() const {
    std::vector<std::string> v;
    for (const auto& w : waves_) v.push_back(w.describe());
    for (const auto& z : inflows_)
        for (auto& l : z.describe()) v.push_back(l);
    for (const auto& pd : paddles_) v.push_back(pd.describe());
    return v;
}

}  // namespace cmd::sph
