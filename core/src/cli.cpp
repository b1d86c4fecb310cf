#include "cmdhub/cli.hpp"

#include <algorithm>
#include <iostream>

#include <boost/program_options.hpp>

#include "cmdhub/error.hpp"
#include "cmdhub/registry.hpp"

namespace po = boost::program_options;

namespace cmd {

std::vector<std::string> split_plugin_options(int argc, char** argv, std::vector<PluginOption>& out) {
    std::vector<std::string> rest;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a.rfind("--", 0) == 0) {
            std::string body = a.substr(2);
            auto eq = body.find('=');
            std::string key = body.substr(0, eq);
            auto dot = key.find('.');
            if (dot != std::string::npos && dot > 0 && dot + 1 < key.size()) {
                PluginOption o{key.substr(0, dot), key.substr(dot + 1), "true"};
                if (eq != std::string::npos) o.value = body.substr(eq + 1);
                else if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) o.value = argv[++i];
                out.push_back(o);
                continue;
            }
        }
        rest.push_back(a);
    }
    return rest;
}

void add_tool_options(po::options_description& desc, ToolOptions& t) {
    desc.add_options()
        ("help,h", po::bool_switch(&t.help), "show this help")
        ("version", po::bool_switch(&t.version), "show the version")
        ("list-plugins", po::bool_switch(&t.list_plugins), "list every plugin found, with kind, version and file")
        ("help-plugin", po::value(&t.help_plugin)->value_name("NAME"),
         "show a plugin's description and options (a solver's case-file keys), with their defaults")
        ("report", po::value(&t.report)->value_name("FILE.json"), "also write what the tool did as JSON to this file")
        ("plugin-path", po::value(&t.plugin_path)->value_name("DIR"),
         "look for plugins here first (repeatable); then CMDHUB_PLUGIN_PATH, then <exe>/../lib/cmdhub/plugins")
        ("quiet,q", po::bool_switch(&t.quiet), "print errors only");
}

std::vector<std::pair<std::string, std::string>> parse_tool_command_line(const std::vector<std::string>& args,
                                                                         const po::options_description& desc,
                                                                         const std::string& tool) {
    std::vector<std::pair<std::string, std::string>> in_order;
    try {
        po::variables_map vm;
        const po::parsed_options parsed = po::command_line_parser(args).options(desc).run();
        for (const auto& o : parsed.options) in_order.push_back({o.string_key, o.value.empty() ? "" : o.value[0]});
        po::store(parsed, vm);
        po::notify(vm);
    } catch (const po::error& e) {
        throw OptionError(std::string(e.what()) + " (see " + tool + " --help)");
    }
    return in_order;
}

int run_tool(const std::string& tool, const std::function<int()>& body, bool print) {
    try {
        return body();
    } catch (const OptionError& e) {
        if (print) std::cerr << tool << ": error: " << e.what() << "\n";
        return kExitUsage;
    } catch (const std::exception& e) {
        if (print) std::cerr << tool << ": error: " << e.what() << "\n";
        return kExitFailure;
    }
}

void apply_plugin_options(const std::vector<PluginOption>& options, const std::vector<PluginRole>& roles) {
    for (const auto& o : options) {
        std::vector<const PluginRole*> mine;
        for (const auto& r : roles)
            if (r.options->owner() == o.plugin) mine.push_back(&r);
        if (mine.empty()) {
            std::string part;
            for (std::size_t i = 0; i < roles.size(); ++i)
                part += std::string(i == 0 ? "" : i + 1 == roles.size() ? " or " : ", ") + "the " + roles[i].role +
                        " (" + roles[i].options->owner() + ")";
            throw OptionError("option --" + o.plugin + "." + o.name + ": '" + o.plugin + "' is not " + part);
        }
        bool taken = false;
        for (const auto* r : mine)
            if (r->options->has(o.name)) {
                r->options->set(o.name, o.value);
                taken = true;
            }
        if (taken) continue;
        if (mine.size() == 1 && mine[0]->role == "solver")
            throw OptionError("command line: unknown key '" + o.name + "'; valid keys of " + o.plugin + ": " +
                              mine[0]->options->names());
        std::string valid;
        for (const auto* r : mine) valid += "; " + r->options->valid_list();
        throw OptionError("unknown option '" + o.plugin + "." + o.name + "'" + valid);
    }
}

std::vector<std::string> option_warnings(const std::string& tool, const std::vector<const OptionSet*>& sets) {
    std::vector<std::string> out;
    for (const auto* s : sets)
        for (const auto& w : s->warnings()) {
            std::string line = tool + ": warning: " + w;
            if (std::find(out.begin(), out.end(), line) == out.end()) out.push_back(line);
        }
    return out;
}

namespace {
std::string padded(std::string s, std::size_t width) {
    s.resize(std::max(s.size(), width), ' ');
    return s;
}

void print_one(const PluginRecord& r, std::ostream& out) {
    out << r.info.name << " (" << to_string(r.info.kind) << ", version " << r.info.version << ")\n  "
        << r.info.description << "\n  file: " << r.file.string() << "\n";
    if (!r.info.extensions.empty()) {
        out << "  takes files ending in:";
        for (const auto& e : r.info.extensions) out << " " << e;
        out << "\n";
    }
    if (r.options.empty()) {
        out << "  no options\n";
        return;
    }
    const bool solver = r.info.kind == PluginKind::Solver;
    if (solver)
        out << "  case-file keys ([section] key = value; on the command line --" << r.info.name
            << ".section.key VALUE):\n";
    else
        out << "  options:\n";
    for (const auto& o : r.options) {
        out << "    " << (solver ? "" : "--" + r.info.name + ".") << o.name << " <" << o.type << ">";
        if (o.optional) out << " (optional)";
        else if (!o.default_text.empty()) out << " (default " << o.default_text << ")";
        if (o.repeatable) out << " (repeatable)";
        out << "\n        " << o.help << "\n";
    }
}
}  // namespace

std::size_t print_plugin_list(const PluginRegistry& registry, const std::string& tool, std::ostream& out,
                              std::ostream& err) {
    std::vector<std::string> problems;
    const auto recs = registry.list(&problems);
    out << "kind    name            version   file\n";
    for (const auto& r : recs)
        out << padded(to_string(r.info.kind), 7) << " " << padded(r.info.name, 15) << " "
            << padded(r.info.version, 9) << " " << r.file.string() << "\n";
    for (const auto& p : problems) err << tool << ": warning: skipped " << p << "\n";
    return recs.size();
}

void print_plugin_help(const PluginRegistry& registry, const std::string& name, const std::string& tool,
                       std::ostream& out) {
    bool any = false;
    for (auto k : {PluginKind::Reader, PluginKind::Writer, PluginKind::Solver}) {
        try {
            print_one(registry.describe(name, &k), out);
            any = true;
        } catch (const PluginError& e) {
            if (std::string(e.what()).rfind("no plugin named", 0) != 0) throw;
        }
    }
    if (!any) throw PluginError("no plugin named '" + name + "' (see " + tool + " --list-plugins)");
}

}  // namespace cmd
