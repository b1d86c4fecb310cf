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
#include "cmdhub/merge.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace {

void print_plugin_help(const cmd::PluginRecord& r) {
    std::cout << r.info.name << " (" << cmd::to_string(r.info.kind) << ", version " << r.info.version << ")\n  "
              << r.info.description << "\n  file: " << r.file.string() << "\n";
    if (!r.info.extensions.empty()) {
        std::cout << "  takes files ending in:";
        for (const auto& e : r.info.extensions) std::cout << " " << e;
        std::cout << "\n";
    }
    if (r.options.empty()) {
        std::cout << "  no options\n";
        return;
    }
    std::cout << "  options:\n";
    for (const auto& o : r.options) {
        std::cout << "    --" << r.info.name << "." << o.name << " <" << o.type << ">";
        if (!o.default_text.empty()) std::cout << " (default " << o.default_text << ")";
        if (o.repeatable) std::cout << " (repeatable)";
        std::cout << "\n        " << o.help << "\n";
    }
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

std::string join_options(const cmd::OptionSet& s) {
    std::string out;
    for (const auto& [k, v] : s.values()) out += (out.empty() ? "" : "; ") + k + "=" + v;
    return out;
}

// --- several sources, one model (issue 18) ---------------------------------
// `--from R --input P ...` groups in command-line order: each --from starts a
// group, each --input joins the latest one (inputs before the first --from
// join the first group).
struct SourceGroup {
    std::string reader;
    std::vector<std::string> inputs;
};
std::vector<SourceGroup> source_groups(const po::parsed_options& parsed) {
    std::vector<SourceGroup> groups;
    std::vector<std::string> early;
    for (const auto& o : parsed.options) {
        if (o.string_key == "from" && !o.value.empty()) {
            groups.push_back({o.value[0], {}});
            if (groups.size() == 1) groups[0].inputs = std::move(early);
        } else if (o.string_key == "input" && !o.value.empty()) {
            (groups.empty() ? early : groups.back().inputs).push_back(o.value[0]);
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
    std::vector<cmd::OptionSet> ropts;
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

    std::string from, to, output, report_path, crs;
    std::vector<std::string> froms, inputs, plugin_path, help_plugin;
    po::options_description desc(
        "cmdconvert: convert GIS data through the Common Modeling Data hub\n\n"
        "  cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH\n"
        "             [--<plugin>.<option> VALUE ...] [--report FILE.json]\n"
        "  cmdconvert --from R1 --input P1 --from R2 --input P2 ... --to WRITER --output PATH [--crs EPSG:N]\n"
        "             (several sources, one model: merged as cmdhub/merge.hpp says; --merge.<option> VALUE)\n\nOptions");
    desc.add_options()
        ("help,h", "show this help")
        ("version", "show the version")
        ("list-plugins", "list every plugin found, with kind, version and file")
        ("help-plugin", po::value(&help_plugin)->value_name("NAME"), "show a plugin's description and options")
        ("from", po::value(&froms)->value_name("READER"),
         "reader plugin, e.g. dmd, fgd, plateau, gdal, cmd; repeatable: each --from takes the --input that follow it")
        ("to", po::value(&to)->value_name("WRITER"), "writer plugin, e.g. particles, geojson, raster, cmd")
        ("input,i", po::value(&inputs)->value_name("PATH"), "input file or folder (repeatable)")
        ("output,o", po::value(&output)->value_name("PATH"), "output file or folder (as the writer takes)")
        ("report", po::value(&report_path)->value_name("FILE.json"), "write what the conversion did as JSON")
        ("crs", po::value(&crs)->value_name("EPSG:N"),
         "target CRS of every reader that takes one (sets --<reader>.crs), e.g. EPSG:6677")
        ("plugin-path", po::value(&plugin_path)->value_name("DIR"),
         "look for plugins here first (repeatable); then CMDHUB_PLUGIN_PATH, then <exe>/../lib/cmdhub/plugins")
        ("quiet,q", "print errors only");
    po::variables_map vm;
    po::parsed_options parsed(&desc);
    try {
        parsed = po::command_line_parser(rest).options(desc).run();
        po::store(parsed, vm);
        po::notify(vm);
    } catch (const po::error& e) {
        std::cerr << "cmdconvert: error: " << e.what() << " (see cmdconvert --help)\n";
        return 2;
    }
    if (vm.count("help")) {
        std::cout << desc << "\nPlugin options are given as --<plugin>.<option> VALUE; "
                             "cmdconvert --help-plugin NAME lists them.\n";
        return 0;
    }
    if (vm.count("version")) {
        std::cout << "cmdconvert " << CMDHUB_VERSION << " (plugin ABI " << cmd::kPluginAbiVersion << ")\n";
        return 0;
    }
    std::vector<fs::path> cli_path(plugin_path.begin(), plugin_path.end());
    cmd::PluginRegistry registry(cmd::PluginRegistry::default_search_path(cli_path));

    if (vm.count("list-plugins")) {
        std::vector<std::string> problems;
        auto recs = registry.list(&problems);
        std::cout << "kind    name            version   file\n";
        for (const auto& r : recs) {
            std::string k = cmd::to_string(r.info.kind), n = r.info.name, v = r.info.version;
            k.resize(std::max<std::size_t>(k.size(), 7), ' ');
            n.resize(std::max<std::size_t>(n.size(), 15), ' ');
            v.resize(std::max<std::size_t>(v.size(), 9), ' ');
            std::cout << k << " " << n << " " << v << " " << r.file.string() << "\n";
        }
        for (const auto& p : problems) std::cerr << "cmdconvert: warning: skipped " << p << "\n";
        if (recs.empty()) {
            std::string where;
            for (const auto& d : registry.search_path()) where += (where.empty() ? "" : ":") + d.string();
            std::cerr << "cmdconvert: error: no plugins found (searched " << where << ")\n";
            return 1;
        }
        return 0;
    }
    if (!help_plugin.empty()) {
        for (const auto& name : help_plugin) {
            if (name == "merge") {
                print_merge_help();
                continue;
            }
            bool any = false;
            for (auto k : {cmd::PluginKind::Reader, cmd::PluginKind::Writer, cmd::PluginKind::Solver}) {
                try {
                    print_plugin_help(registry.describe(name, &k));
                    any = true;
                } catch (const cmd::PluginError& e) {
                    if (std::string(e.what()).rfind("no plugin named", 0) != 0) throw;
                }
            }
            if (!any) throw cmd::PluginError("no plugin named '" + name + "' (see cmdconvert --list-plugins)");
        }
        return 0;
    }

    const std::vector<SourceGroup> groups = source_groups(parsed);
    if (groups.size() == 1) from = groups[0].reader;
    if (froms.empty() || to.empty() || inputs.empty() || output.empty()) {
        std::cerr << "cmdconvert: error: --from, --to, --input and --output are required (see cmdconvert --help)\n";
        return 2;
    }

    cmd::Report report;
    report.quiet = vm.count("quiet") != 0;
    cmd::Stopwatch total;
    auto writer = registry.writer(to);
    cmd::OptionSet wopts(to);
    writer->declare_options(wopts);
    std::shared_ptr<cmd::Reader> reader;
    cmd::OptionSet ropts(from);
    if (groups.size() == 1) {
        reader = registry.reader(from);
        reader->declare_options(ropts);
        for (const auto& o : plugin_opts) {
            bool r = o.plugin == from, w = o.plugin == to;
            if (o.plugin == "merge")
                throw cmd::OptionError("option --merge." + o.name + ": the merge runs only with several --from sources");
            if (!r && !w)
                throw cmd::OptionError("option --" + o.plugin + "." + o.name + ": '" + o.plugin +
                                       "' is neither the reader (" + from + ") nor the writer (" + to + ")");
            if (r && w) {  // same name for both (e.g. cmd): whichever declares it
                if (ropts.has(o.name)) ropts.set(o.name, o.value);
                if (wopts.has(o.name)) wopts.set(o.name, o.value);
                if (!ropts.has(o.name) && !wopts.has(o.name))
                    throw cmd::OptionError("unknown option '" + o.plugin + "." + o.name + "'; " + ropts.valid_list() +
                                           "; " + wopts.valid_list());
            } else {
                (r ? ropts : wopts).set(o.name, o.value);
            }
        }
        if (!crs.empty() && !apply_target_crs(crs, ropts) && !ropts.given("crs"))
            throw cmd::OptionError("--crs: the " + from + " reader takes no target CRS (it has its data's own)");
    }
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

    cmd::Context ctx{report};
    std::vector<fs::path> in(inputs.begin(), inputs.end());
    cmd::Stopwatch tr;
    cmd::Dataset data = reader ? reader->read(in, ctx) : read_several(groups, plugin_opts, to, wopts, crs, registry, ctx, J);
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
               " grid layers with " + (reader ? from : std::to_string(groups.size()) + " sources") + " in " +
               std::to_string(t_read).substr(0, 5) + " s:" + layers.str());

    cmd::Stopwatch tw;
    writer->write(data, out, ctx);
    double t_write = tw.seconds();
    J["timings"] = {{"read_s", t_read}, {"write_s", t_write}, {"total_s", total.seconds()}};
    J["peak_memory_bytes"] = cmd::peak_memory_bytes();
    report.say("wrote " + output + " with " + to + " in " + std::to_string(t_write).substr(0, 5) + " s (peak memory " +
               std::to_string(cmd::peak_memory_bytes() >> 20) + " MiB)");
    if (!report_path.empty()) {
        report.write(report_path);
        report.say("report: " + report_path);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const cmd::OptionError& e) {
        std::cerr << "cmdconvert: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "cmdconvert: error: " << e.what() << "\n";
        return 1;
    }
}
