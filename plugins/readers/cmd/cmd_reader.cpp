// Reads CMD files (cmd_schema/cmd-file.md). Several inputs merge into one
// Dataset; a layer name given twice is an error.
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"

namespace {

class CmdReader : public cmd::Reader {
    cmd::Dataset do_read(const std::vector<std::filesystem::path>& inputs, cmd::Context&) override {
        cmd::Dataset out;
        bool first = true;
        for (const auto& in : inputs) {
            cmd::Dataset d = cmd::read_cmd_file(in);
            if (first) {
                out.meta = d.meta;
                first = false;
            } else {
                if (d.meta.crs_epsg != out.meta.crs_epsg)
                    throw cmd::InputError(in.string() + ": CRS EPSG:" + std::to_string(d.meta.crs_epsg) +
                                          " differs from the first input's EPSG:" + std::to_string(out.meta.crs_epsg));
                out.meta.provenance.insert(out.meta.provenance.end(), d.meta.provenance.begin(), d.meta.provenance.end());
                for (const auto& [k, v] : d.meta.extra) out.meta.extra.emplace(k, v);
            }
            for (auto& [name, L] : d.shapes)
                if (!out.shapes.emplace(name, std::move(L)).second)
                    throw cmd::InputError(in.string() + ": shape layer '" + name + "' is in an earlier input too");
            for (auto& [name, G] : d.grids)
                if (!out.grids.emplace(name, std::move(G)).second)
                    throw cmd::InputError(in.string() + ": grid layer '" + name + "' is in an earlier input too");
        }
        return out;
    }
    bool do_identify(const std::filesystem::path& p) override {
        try {
            cmd::read_cmd_file(p);
            return true;
        } catch (const cmd::Error&) {
            return false;
        }
    }
};

}  // namespace

CMD_PLUGIN(CmdReader, cmd::PluginKind::Reader, "cmd", "1.0.0",
           "Common Modeling Data file (HDF5, cmd_schema/cmd-file.md)", {".cmd.h5", ".cmd"})
