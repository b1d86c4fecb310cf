// A solver plugin for cmdsolve's own tests (tools/cmdsolve/test): it meets
// the other ranks in a collective at once, as a real solver does, so that an
// error one rank saw before the run and the others did not would hang it.
// Options in the conventions of cmd::OptionSet: kebab-case, an optional one.
#include <mpi.h>

#include <fstream>
#include <optional>

#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"

namespace {

class ProbeSolver : public cmd::Solver {
public:
    void declare_options(cmd::OptionSet& o) override {
        o.add("run.step-count", "steps to pretend to run", steps_, 1);
        o.add("run.label", "a label for the report; not given: none", label_);
    }

private:
    int do_run(cmd::SolverContext& ctx) override {
        const MPI_Comm comm = MPI_Comm_f2c(static_cast<MPI_Fint>(ctx.mpi_comm_f));
        int ranks = 0, one = 1;
        MPI_Allreduce(&one, &ranks, 1, MPI_INT, MPI_SUM, comm);  // every rank must get here
        ctx.report.json["probe"] = {{"ranks", ranks}, {"steps", steps_}, {"label", label_.value_or("not given")}};
        ctx.report.say("probe: " + std::to_string(steps_) + " steps on " + std::to_string(ranks) + " ranks");
        return 0;
    }
    int steps_ = 1;
    std::optional<std::string> label_;
};

}  // namespace

CMD_PLUGIN(ProbeSolver, cmd::PluginKind::Solver, "probe", "0.1.0", "cmdsolve's test solver: one collective", {})
