// The `sph` solver plugin: the weakly compressible SPH scheme of SPEC 10.
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"

#include <iostream>

#include "run/case_config.hpp"
#include "parallel/communicator.hpp"
#include "run/run.hpp"

namespace cmd::sph {

class SphSolver : public Solver {
public:
    void declare_options(OptionSet& set) override { cfg_.declare(set); }

private:
    int do_run(SolverContext& ctx) override {
        const Communicator comm(ctx.mpi_comm_f);
        // The case is the same on every rank, so are its errors.
        cfg_.finalize();
        RunPaths paths{ctx.model, ctx.output, ctx.case_file.string()};
        try {
            return run_case(cfg_, paths, ctx.report, comm);
        } catch (const Error&) {
            throw;  // agreed by every rank (run_case's contract); cmdsolve prints it once
        } catch (const std::exception& e) {
            // Seen by this rank only: the others may wait for it forever.
            if (comm.size() == 1) throw;
            std::cerr << "cmdsolve: error: sph (rank " << comm.rank() << "): " << e.what() << std::endl;
            comm.abort(1);
        }
    }

    CaseConfig cfg_;
};

}  // namespace cmd::sph

CMD_PLUGIN(cmd::sph::SphSolver, cmd::PluginKind::Solver, "sph", "0.1.0",
           "weakly compressible SPH (Monaghan 1994; Morris et al. 1997 viscosity), the paper's tsunami solver", {})
