// The `sph` solver plugin: the weakly compressible SPH scheme of SPEC 10.
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"

#include "case_config.hpp"
#include "run.hpp"

namespace cmd::sph {

class SphSolver : public Solver {
public:
    void declare_options(OptionSet& set) override { cfg_.declare(set); }

private:
    int do_run(SolverContext& ctx) override {
        if (ctx.size > 1)
            throw Error("sph: running on " + std::to_string(ctx.size) +
                        " ranks is not implemented yet (domain decomposition is issue 7); run on 1 rank");
        cfg_.finalize();
        RunPaths paths{ctx.model, ctx.output, ctx.case_file.string()};
        return run_case(cfg_, paths, ctx.report, ctx.rank);
    }

    CaseConfig cfg_;
};

}  // namespace cmd::sph

CMD_PLUGIN(cmd::sph::SphSolver, cmd::PluginKind::Solver, "sph", "0.1.0",
           "weakly compressible SPH (Monaghan 1994; Morris et al. 1997 viscosity), the paper's tsunami solver", {})
