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

std::string join_options(const cmd::OptionSet& s) {
    std::string out;
    for (const auto& [k, v] : s.values()) out += (out.empty() ? "" : "; ") + k + "=" + v;
    return out;
}

int run(int argc, char** argv) {
    std::vector<cmd::PluginOption> plugin_opts;
    auto rest = cmd::split_plugin_options(argc, argv, plugin_opts);

    std::string from, to, output, report_path;
    std::vector<std::string> inputs, plugin_path, help_plugin;
    po::options_description desc(
        "cmdconvert: convert GIS data through the Common Modeling Data hub\n\n"
        "  cmdconvert --from READER --to WRITER --input PATH [--input PATH ...] --output PATH\n"
        "             [--<plugin>.<option> VALUE ...] [--report FILE.json]\n\nOptions");
    desc.add_options()
        ("help,h", "show this help")
        ("version", "show the version")
        ("list-plugins", "list every plugin found, with kind, version and file")
        ("help-plugin", po::value(&help_plugin)->value_name("NAME"), "show a plugin's description and options")
        ("from", po::value(&from)->value_name("READER"), "reader plugin, e.g. dmd, cmd")
        ("to", po::value(&to)->value_name("WRITER"), "writer plugin, e.g. particles, geojson, raster, cmd")
        ("input,i", po::value(&inputs)->value_name("PATH"), "input file or folder (repeatable)")
        ("output,o", po::value(&output)->value_name("PATH"), "output file or folder (as the writer takes)")
        ("report", po::value(&report_path)->value_name("FILE.json"), "write what the conversion did as JSON")
        ("plugin-path", po::value(&plugin_path)->value_name("DIR"),
         "look for plugins here first (repeatable); then CMDHUB_PLUGIN_PATH, then <exe>/../lib/cmdhub/plugins")
        ("quiet,q", "print errors only");
    po::variables_map vm;
    try {
        po::store(po::command_line_parser(rest).options(desc).run(), vm);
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

    if (from.empty() || to.empty() || inputs.empty() || output.empty()) {
        std::cerr << "cmdconvert: error: --from, --to, --input and --output are required (see cmdconvert --help)\n";
        return 2;
    }

    cmd::Report report;
    report.quiet = vm.count("quiet") != 0;
    cmd::Stopwatch total;
    auto reader = registry.reader(from);
    auto writer = registry.writer(to);
    cmd::OptionSet ropts(from), wopts(to);
    reader->declare_options(ropts);
    writer->declare_options(wopts);
    for (const auto& o : plugin_opts) {
        bool r = o.plugin == from, w = o.plugin == to;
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
               " grid layers with " + from + " in " + std::to_string(t_read).substr(0, 5) + " s:" + layers.str());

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
