// cmdconvert: any reader to any writer through the Common Modeling Data (SPEC 4).
//   cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH
//              [--<plugin>.<option> VALUE ...] [--report FILE.json]
#include <unistd.h>

#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <boost/program_options.hpp>

#include "cmdhub/cli.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"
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

// --help-plugin merge: the options of the several-source step (not a plugin).
void print_merge_help() {
    cmd::MergeSettings m;
    cmd::OptionSet o("merge");
    m.declare_options(o);
    std::cout << "merge (several --from sources, one model; the rules: README pipeline section, cmdhub/merge.hpp)\n"
                 "  options:\n";
    for (const auto& i : o.infos())
        std::cout << "    --merge." << i.name << " <" << i.type << ">"
                  << (i.default_text.empty() ? "" : " (default " + i.default_text + ")") << "\n        " << i.help << "\n";
}

// --- several sources, one model (issue 18) ---------------------------------
// `--from R --input P ...` groups in command-line order: each --from starts a
// group, each --input joins the latest one (inputs before the first --from
// join the first group).
struct SourceGroup {
    std::string reader;
    std::vector<std::string> inputs;
};
std::vector<SourceGroup> source_groups(const std::vector<std::pair<std::string, std::string>>& given) {
    std::vector<SourceGroup> groups;
    std::vector<std::string> early;
    for (const auto& [key, value] : given) {
        if (key == "from") {
            groups.push_back({value, {}});
            if (groups.size() == 1) groups[0].inputs = std::move(early);
        } else if (key == "input") {
            (groups.empty() ? early : groups.back().inputs).push_back(value);
        }
    }
    return groups;
}

// --crs: the target CRS of every reader that declares `crs` and was not given
// its own --<reader>.crs. Returns how many readers took it.
int apply_target_crs(const std::string& crs, cmd::OptionSet& ropts) {
    if (crs.empty() || !ropts.has("crs") || ropts.given("crs")) return 0;
    ropts.set("crs", crs);
    return 1;
}

// Reads every group with its reader and merges them (cmdhub/merge.hpp). A
// reader named in two groups gets the same --<reader>.<option> values in both.
cmd::Dataset read_several(const std::vector<SourceGroup>& groups, const std::vector<cmd::PluginOption>& plugin_opts,
                          const std::string& to, cmd::OptionSet& wopts, const std::string& crs,
                          const cmd::PluginRegistry& registry, cmd::Context& ctx, nlohmann::json& J) {
    std::vector<std::shared_ptr<cmd::Reader>> readers;
    std::deque<cmd::OptionSet> ropts;  // OptionSet is not movable: a deque does not relocate
    for (const auto& g : groups) {
        if (g.inputs.empty()) throw cmd::OptionError("--from " + g.reader + " has no --input after it");
        readers.push_back(registry.reader(g.reader));
        ropts.emplace_back(g.reader);
        readers.back()->declare_options(ropts.back());
    }
    cmd::MergeSettings merge;
    cmd::OptionSet mopts("merge");
    merge.declare_options(mopts);
    for (const auto& o : plugin_opts) {
        if (o.plugin == "merge") {
            mopts.set(o.name, o.value);
            continue;
        }
        bool named = false, taken = false;
        for (std::size_t k = 0; k < groups.size(); ++k)
            if (groups[k].reader == o.plugin) {
                named = true;
                if (o.plugin != to || ropts[k].has(o.name)) ropts[k].set(o.name, o.value), taken = true;
            }
        if (o.plugin == to) {  // a reader and the writer of one name (e.g. gdal): whichever declares it
            named = true;
            if (wopts.has(o.name) || !taken) wopts.set(o.name, o.value);  // an unknown one: the writer's error
        }
        if (!named) {
            std::string names;
            for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.reader;
            throw cmd::OptionError("option --" + o.plugin + "." + o.name + ": '" + o.plugin +
                                   "' is none of the readers (" + names + "), the writer (" + to + ") or merge");
        }
    }
    int took_crs = 0;
    for (auto& r : ropts) took_crs += apply_target_crs(crs, r);
    if (!crs.empty() && took_crs == 0)
        throw cmd::OptionError("--crs: none of the readers takes a target CRS");
    const cmd::MergeOptions mo = merge.options();

    std::vector<cmd::Source> sources;
    J["sources"] = nlohmann::json::array();
    for (std::size_t k = 0; k < groups.size(); ++k) {
        std::vector<fs::path> in(groups[k].inputs.begin(), groups[k].inputs.end());
        cmd::Stopwatch tr;
        cmd::Dataset d = readers[k]->read(in, ctx);
        if (d.meta.provenance.empty())
            for (const auto& i : groups[k].inputs)
                d.meta.provenance.push_back({i, groups[k].reader + " " + readers[k]->info().version, join_options(ropts[k])});
        std::string label = groups[k].reader + " (" + fs::path(groups[k].inputs[0]).filename().string() +
                            (groups[k].inputs.size() > 1 ? ", ..." : "") + ")";
        J["sources"].push_back({{"reader", groups[k].reader}, {"version", readers[k]->info().version},
                                {"inputs", groups[k].inputs}, {"options", ropts[k].values()},
                                {"label", label}, {"read_s", tr.seconds()}});
        sources.push_back({label, std::move(d)});
    }
    cmd::MergeResult m = cmd::merge_sources(std::move(sources), mo);
    J["merge"] = m.report;
    J["merge"]["options"] = mopts.values();
    for (const auto& l : m.lines) ctx.report.say(l);
    return std::move(m.data);
}


int run(int argc, char** argv) {
    std::vector<cmd::PluginOption> plugin_opts;
    auto rest = cmd::split_plugin_options(argc, argv, plugin_opts);

    std::string from, to, output, crs;
    std::vector<std::string> froms, inputs;
    cmd::ToolOptions tool;
    po::options_description desc(
        "cmdconvert: convert GIS data through the Common Modeling Data hub\n\n"
        "  cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH\n"
        "             [--<plugin>.<option> VALUE ...] [--report FILE.json]\n"
        "  cmdconvert --from R1 --input P1 --from R2 --input P2 ... --to WRITER --output PATH [--crs EPSG:N]\n"
        "             (several sources, one model: merged as cmdhub/merge.hpp says; --merge.<option> VALUE)\n\n"
        "Exit status: 0 done, 1 the conversion failed, 2 a usage error (an unknown option, a bad value).\n\nOptions");
    desc.add_options()
        ("from", po::value(&froms)->value_name("READER"),
         "reader plugin, e.g. dmd, fgd, plateau, gdal, cmd; repeatable: each --from takes the --input that follow it")
        ("to", po::value(&to)->value_name("WRITER"), "writer plugin, e.g. particles, geojson, raster, gdal, cmd")
        ("input,i", po::value(&inputs)->value_name("PATH"), "input file or folder (repeatable)")
        ("output,o", po::value(&output)->value_name("PATH"), "output file or folder (as the writer takes)")
        ("crs", po::value(&crs)->value_name("EPSG:N"),
         "target CRS of every reader that takes one (sets --<reader>.crs), e.g. EPSG:6677");
    cmd::add_tool_options(desc, tool);
    const auto given = cmd::parse_tool_command_line(rest, desc, "cmdconvert");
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
        for (const auto& name : tool.help_plugin) {
            if (name == "merge") print_merge_help();
            else cmd::print_plugin_help(registry, name, "cmdconvert", std::cout);
        }
        return 0;
    }

    const std::vector<SourceGroup> groups = source_groups(given);
    if (groups.size() == 1) from = groups[0].reader;
    if (froms.empty() || to.empty() || inputs.empty() || output.empty())
        throw cmd::OptionError("--from, --to, --input and --output are required (see cmdconvert --help)");

    cmd::Report report;
    report.quiet = tool.quiet;  // also silences the plugins' progress bars (cmd::Progress)
    cmd::Stopwatch total;
    auto writer = registry.writer(to);
    cmd::OptionSet wopts(to);
    writer->declare_options(wopts);
    // One source: its reader; several: read_several() reads and merges them.
    std::shared_ptr<cmd::Reader> reader;
    cmd::OptionSet ropts(from);
    std::vector<std::string> warnings;
    if (groups.size() == 1) {
        reader = registry.reader(from);
        reader->declare_options(ropts);
        for (const auto& o : plugin_opts)
            if (o.plugin == "merge")
                throw cmd::OptionError("option --merge." + o.name + ": the merge runs only with several --from sources");
        cmd::apply_plugin_options(plugin_opts, {{"reader", &ropts}, {"writer", &wopts}});
        if (!crs.empty() && !apply_target_crs(crs, ropts) && !ropts.given("crs"))
            throw cmd::OptionError("--crs: the " + from + " reader takes no target CRS (it has its data's own)");
        warnings = cmd::option_warnings("cmdconvert", {&ropts, &wopts});
    } else {
        warnings = cmd::option_warnings("cmdconvert", {&wopts});
    }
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
    if (reader) J["reader"] = {{"name", from}, {"version", reader->info().version}, {"options", ropts.values()}};
    J["writer"] = {{"name", to}, {"version", writer->info().version}, {"options", wopts.values()}};
    if (!warnings.empty()) J["warnings"] = warnings;

    cmd::Context ctx{report};
    std::vector<fs::path> in(inputs.begin(), inputs.end());
    cmd::Stopwatch tr;
    cmd::Dataset data =
        reader ? reader->read(in, ctx) : read_several(groups, plugin_opts, to, wopts, crs, registry, ctx, J);
    double t_read = tr.seconds();
    if (reader && data.meta.provenance.empty())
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
               " grid layers with " + (reader ? from : std::to_string(groups.size()) + " sources") + " in " + cmd::to_fixed(t_read, 3) + " s:" + layers.str());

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
