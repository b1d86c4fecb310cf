#include "run/checkpoint.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "cmdhub/error.hpp"

namespace fs = std::filesystem;

namespace cmd::sph {

namespace {
// This rank's rows of a particle file: the given counts per rank (a
// checkpoint written by as many ranks), or an even share.
ParticleData read_share(const fs::path& file, ParticleAttributes* a, const Communicator& comm,
                        const std::vector<std::uint64_t>& counts) {
    const auto P = static_cast<std::uint64_t>(comm.size()), r = static_cast<std::uint64_t>(comm.rank());
    if (P == 1) return read_particle_file(file, a);
    std::uint64_t begin = 0, count = 0;
    if (counts.size() == P) {
        for (std::uint64_t k = 0; k < r; ++k) begin += counts[k];
        count = counts[r];
    } else {
        std::size_t total = 0;
        read_particle_file_rows(file, nullptr, 0, 0, &total);
        const std::uint64_t n = total;
        begin = n * r / P;
        count = n * (r + 1) / P - begin;
    }
    return read_particle_file_rows(file, a, begin, count);
}
}  // namespace

RunStart load_start(const CaseConfig& cfg, const fs::path& model, const Communicator& comm) {
    RunStart run;
    StartState& s = run.state;
    if (!cfg.restart_from) {
        ParticleAttributes a;
        s.particles = read_share(model, &a, comm, {});
        s.d0 = a.d0;
        s.lattice = a.lattice;
        run.schema_version = a.schema_version;
        if (!(s.d0 > 0)) throw InputError(model.string() + ": attribute d0 is missing or not positive");
        // A snapshot used as a model keeps its fields but starts at t = 0.
        return run;
    }
    const fs::path cp = *cfg.restart_from;
    std::ifstream in(cp);
    if (!in) throw InputError(cp.string() + ": cannot open the checkpoint (restart.from)");
    CheckpointMeta meta;
    meta.file = cp;
    try {
        nlohmann::json j;
        in >> j;
        const fs::path h5 = cp.parent_path() / j.at("particles").get<std::string>();
        ParticleAttributes a;
        std::vector<std::uint64_t> counts;
        if (j.contains("decomposition")) {
            const auto& d = j.at("decomposition");
            if (d.at("ranks").get<int>() == comm.size()) {
                counts = d.at("counts").get<std::vector<std::uint64_t>>();
                s.tree = d.at("tree").get<std::vector<double>>();
                s.tree_parts = comm.size();
            }
        }
        s.particles = read_share(h5, &a, comm, counts);
        s.d0 = j.at("d0").get<double>();
        s.time = j.at("time").get<double>();
        s.step = j.at("step").get<std::int64_t>();
        s.domain_min = j.at("domain_min").get<std::vector<double>>();
        s.domain_max = j.at("domain_max").get<std::vector<double>>();
        s.removed_fluid = j.at("removed_fluid").get<std::uint64_t>();
        s.removed_boundary = j.at("removed_boundary").get<std::uint64_t>();
        s.removed_splash = j.value("removed_splash", std::uint64_t{0});  // checkpoints before splash removal have none
        s.from_checkpoint = true;
        meta.next_snapshot = j.value("next_snapshot", std::int64_t{0});
        meta.next_checkpoint = j.value("next_checkpoint", std::int64_t{1});
        if (j.contains("intervals")) {
            const auto& iv = j.at("intervals");
            meta.intervals_known = true;
            if (!iv.at("output_every").is_null()) meta.output_every = iv.at("output_every").get<double>();
            if (!iv.at("checkpoint_every").is_null()) meta.checkpoint_every = iv.at("checkpoint_every").get<double>();
        }
        // The model's convention, carried from the start (older checkpoints: their particle file's).
        run.schema_version = j.value("schema_version", a.schema_version);
        for (const auto& e : j.value("snapshots", nlohmann::json::array()))
            meta.snapshots.push_back({e.at("time").get<double>(), e.at("file").get<std::string>(),
                                      e.at("n").get<std::size_t>(), e.value("normals", false)});
        if (j.contains("hazard")) meta.hazard = j.at("hazard").get<std::string>();
        // The tsunami forcing's state (issue 17): inflow geometry and counts, paddle strokes.
        if (j.contains("forcing")) s.forcing = j.at("forcing").dump();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(cp.string() + ": not a cmdhub sph checkpoint (" + e.what() + ")");
    }
    if (!s.particles.has_solver_fields())
        throw InputError(cp.string() + ": the checkpoint's particle file has no solver fields");
    run.checkpoint = std::move(meta);
    return run;
}

std::string checkpoint_json(const Simulation& sim, const CheckpointRecord& r, const std::vector<std::uint64_t>& counts) {
    nlohmann::json j;
    j["format"] = "cmdhub sph checkpoint";
    j["particles"] = r.particles;
    j["d0"] = sim.d0();
    j["time"] = sim.time();
    j["step"] = sim.step_count();
    j["domain_min"] = std::vector<double>(sim.domain_min().begin(), sim.domain_min().end());
    j["domain_max"] = std::vector<double>(sim.domain_max().begin(), sim.domain_max().end());
    j["removed_fluid"] = sim.removed_fluid();
    j["removed_splash"] = sim.removed_splash();
    j["removed_boundary"] = sim.removed_boundary();
    j["next_snapshot"] = r.next_snapshot;
    j["next_checkpoint"] = r.next_checkpoint;
    // The intervals the indices count in: a restart with other intervals
    // schedules by simulated time instead (run_output.hpp, OutputSchedule).
    auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    j["intervals"] = {{"output_every", opt(r.output_every)}, {"checkpoint_every", opt(r.checkpoint_every)}};
    j["schema_version"] = r.schema_version;
    j["snapshots"] = nlohmann::json::array();
    if (r.snapshots)
        for (const auto& s : *r.snapshots)
            j["snapshots"].push_back({{"time", s.time}, {"file", s.h5_name}, {"n", s.n}, {"normals", s.normals}});
    // The hazard recorder's state, so that a continued run continues its outputs.
    if (!r.hazard.empty()) j["hazard"] = r.hazard;
    // The tsunami forcing's state (issue 17), so that a restart continues the inflows and paddles.
    if (sim.forcing().active()) j["forcing"] = nlohmann::json::parse(sim.forcing().state());
    // Rows per rank and the tree: a restart on as many ranks continues bit for bit.
    j["decomposition"] = {{"ranks", sim.comm().size()}, {"counts", counts}, {"tree", sim.decomposition().to_numbers()}};
    return j.dump(1) + "\n";
}

}  // namespace cmd::sph
