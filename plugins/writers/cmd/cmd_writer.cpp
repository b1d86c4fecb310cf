// Writes the whole Dataset as one CMD file (cmd_schema/cmd-file.md).
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/plugin.hpp"

namespace {

class CmdWriter : public cmd::Writer {
    void do_write(const cmd::Dataset& d, const std::filesystem::path& out, cmd::Context&) override {
        cmd::write_cmd_file(d, out);
    }
};

}  // namespace

CMD_PLUGIN(CmdWriter, cmd::PluginKind::Writer, "cmd", "1.0.0",
           "Common Modeling Data file (HDF5, cmd_schema/cmd-file.md): every layer, lossless", {})
