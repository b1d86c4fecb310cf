// cmdconvert: any reader to any writer through the Common Modeling Data (SPEC 4).
//   cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH
//              [--<plugin>.<option> VALUE ...] [--report FILE.json]
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <boost/program_options.hpp>

#include "cmdhub/cli.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace {

std::string join_options(const cmd::OptionSet& s) {
    std::string out;
    for (const auto& [k, v] : s.values()) out += (out.empty() ? "" : "; ") + k + "=" + v;
    return out;
}

int run(int argc, char** argv) {
    std::vector<cmd::PluginOption> plugin_opts;
    auto rest = cmd::split_plugin_options(argc, argv, plugin_opts);

    std::string from, to, output;
    std::vector<std::string> inputs;
    cmd::ToolOptions tool;
    po::options_description desc(
        "cmdconvert: convert GIS data through the Common Modeling Data hub\n\n"
        "  cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH\n"
        "             [--<plugin>.<option> VALUE ...] [--report FILE.json]\n\n"
        "Exit status: 0 done, 1 the conversion failed, 2 a usage error (an unknown option, a bad value).\n\nOptions");
    desc.add_options()
        ("from", po::value(&from)->value_name("READER"), "reader plugin, e.g. dmd, cmd")
        ("to", po::value(&to)->value_name("WRITER"), "writer plugin, e.g. particles, geojson, raster, cmd")
        ("input,i", po::value(&inputs)->value_name("PATH"), "input file or folder (repeatable)")
        ("output,o", po::value(&output)->value_name("PATH"), "output file or folder (as the writer takes)");
    cmd::add_tool_options(desc, tool);
    cmd::parse_tool_command_line(rest, desc, "cmdconvert");
    if (tool.help) {
        std::cout << desc << "\nPlugin options are given as --<plugin>.<option> VALUE; "
                             "cmdconvert --help-plugin NAME lists them.\n";
        return 0;
    }
    if (tool.version) {
        std::cout << "cmdconvert " << CMDHUB_VERSION << " (plugin ABI " << cmd::kPluginAbiVersion << ")\n";
        return 0;
    }
    std::vector<fs::path> cli_path(tool.plugin_path.begin(), tool.plugin_path.end());
    cmd::PluginRegistry registry(cmd::PluginRegistry::default_search_path(cli_path));

    if (tool.list_plugins) {
        if (cmd::print_plugin_list(registry, "cmdconvert", std::cout, std::cerr) == 0) {
            std::string where;
            for (const auto& d : registry.search_path()) where += (where.empty() ? "" : ":") + d.string();
            throw cmd::PluginError("no plugins found (searched " + where + ")");
        }
        return 0;
    }
    if (!tool.help_plugin.empty()) {
        for (const auto& name : tool.help_plugin) cmd::print_plugin_help(registry, name, "cmdconvert", std::cout);
        return 0;
    }

    if (from.empty() || to.empty() || inputs.empty() || output.empty())
        throw cmd::OptionError("--from, --to, --input and --output are required (see cmdconvert --help)");

    cmd::Report report;
    report.quiet = tool.quiet;  // also silences the plugins' progress bars (cmd::Progress)
    cmd::Stopwatch total;
    auto reader = registry.reader(from);
    auto writer = registry.writer(to);
    cmd::OptionSet ropts(from), wopts(to);
    reader->declare_options(ropts);
    writer->declare_options(wopts);
    cmd::apply_plugin_options(plugin_opts, {{"reader", &ropts}, {"writer", &wopts}});
    const auto warnings = cmd::option_warnings("cmdconvert", {&ropts, &wopts});
    for (const auto& w : warnings) std::cerr << w << "\n";
    // Fail before reading if the output cannot be written.
    fs::path out(output);
    fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    while (!parent.empty() && !fs::exists(parent) && parent.has_parent_path() && parent != parent.parent_path())
        parent = parent.parent_path();
    if (fs::exists(parent) && ::access(parent.c_str(), W_OK) != 0)
        throw cmd::Error(output + ": cannot write here (" + parent.string() + " is not writable)");

    auto& J = report.json;
    J["tool"] = "cmdconvert";
    J["version"] = CMDHUB_VERSION;
    J["inputs"] = inputs;
    J["output"] = output;
    J["reader"] = {{"name", from}, {"version", reader->info().version}, {"options", ropts.values()}};
    J["writer"] = {{"name", to}, {"version", writer->info().version}, {"options", wopts.values()}};
    if (!warnings.empty()) J["warnings"] = warnings;

    cmd::Context ctx{report};
    std::vector<fs::path> in(inputs.begin(), inputs.end());
    cmd::Stopwatch tr;
    cmd::Dataset data = reader->read(in, ctx);
    double t_read = tr.seconds();
    if (data.meta.provenance.empty())
        for (const auto& i : inputs)
            data.meta.provenance.push_back({i, from + " " + reader->info().version, join_options(ropts)});

    std::ostringstream layers;
    for (const auto& [name, L] : data.shapes) {
        J["layers"]["shapes"][name] = {{"geometry", cmd::to_string(L.geometry)},
                                       {"features", L.features.size()},
                                       {"nodes", L.node_count()}};
        layers << " " << name << " (" << L.features.size() << ")";
    }
    for (const auto& [name, G] : data.grids) {
        J["layers"]["grids"][name] = {{"nx", G.spec.nx}, {"ny", G.spec.ny}, {"dx", G.spec.dx}, {"dy", G.spec.dy}};
        layers << " " << name << " (" << G.spec.nx << " x " << G.spec.ny << ")";
    }
    J["crs_epsg"] = data.meta.crs_epsg;
    report.say("read " + std::to_string(data.shapes.size()) + " shape and " + std::to_string(data.grids.size()) +
               " grid layers with " + from + " in " + cmd::to_fixed(t_read, 3) + " s:" + layers.str());

    cmd::Stopwatch tw;
    writer->write(data, out, ctx);
    double t_write = tw.seconds();
    J["timings"] = {{"read_s", t_read}, {"write_s", t_write}, {"total_s", total.seconds()}};
    J["peak_memory_bytes"] = cmd::peak_memory_bytes();
    report.say("wrote " + output + " with " + to + " in " + cmd::to_fixed(t_write, 3) + " s (peak memory " +
               std::to_string(cmd::peak_memory_bytes() >> 20) + " MiB)");
    if (!tool.report.empty()) {
        report.write(tool.report);
        report.say("report: " + tool.report);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    return cmd::run_tool("cmdconvert", [&] { return run(argc, argv); });
}
