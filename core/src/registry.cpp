#include "cmdhub/registry.hpp"

#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "cmdhub/error.hpp"

namespace fs = std::filesystem;

namespace cmd {
namespace {

struct Found {
    PluginKind kind;
    std::string name;
    fs::path file;
};

// libcmd_<kind>_<name>.so -> kind, name
bool parse_file_name(const fs::path& p, PluginKind& kind, std::string& name) {
    std::string f = p.filename().string();
    const std::string pre = "libcmd_", suf = ".so";
    if (f.size() <= pre.size() + suf.size() || f.rfind(pre, 0) != 0 ||
        f.compare(f.size() - suf.size(), suf.size(), suf) != 0)
        return false;
    std::string mid = f.substr(pre.size(), f.size() - pre.size() - suf.size());
    auto us = mid.find('_');
    if (us == std::string::npos || us + 1 >= mid.size()) return false;
    std::string k = mid.substr(0, us);
    if (k == "reader") kind = PluginKind::Reader;
    else if (k == "writer") kind = PluginKind::Writer;
    else if (k == "solver") kind = PluginKind::Solver;
    else return false;
    name = mid.substr(us + 1);
    return true;
}

std::vector<Found> scan(const std::vector<fs::path>& path) {
    std::vector<Found> out;
    std::set<std::pair<int, std::string>> seen;
    for (const auto& dir : path) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir, ec)) files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) {
            Found x;
            if (!parse_file_name(f, x.kind, x.name)) continue;
            if (!seen.insert({static_cast<int>(x.kind), x.name}).second) continue;  // first in path wins
            x.file = f;
            out.push_back(x);
        }
    }
    return out;
}

// A loaded plugin library: the ABI is checked before anything else is called.
struct Loaded {
    std::shared_ptr<boost::dll::shared_library> lib;
    PluginInfo info;
};

Loaded load(const Found& f) {
    const std::string file = f.file.string();
    // Is it one of ours? Look for the "cmd" section without running anything.
    try {
        boost::dll::library_info li{boost::dll::fs::path(file)};
        auto secs = li.sections();
        if (std::find(secs.begin(), secs.end(), "cmd") == secs.end())
            throw PluginError(file + ": not a cmdhub plugin (it has no 'cmd' section)");
    } catch (const PluginError&) {
        throw;
    } catch (const std::exception& e) {
        throw PluginError(file + ": not a cmdhub plugin (" + e.what() + ")");
    }
    auto lib = std::make_shared<boost::dll::shared_library>();
    try {
        lib->load(boost::dll::fs::path(file), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& e) {
        throw PluginError(file + ": cannot be loaded: " + e.what());
    }
    for (const char* sym : {"cmd_plugin_abi", "cmd_plugin_info", "cmd_plugin_create"})
        if (!lib->has(sym)) throw PluginError(file + ": not a cmdhub plugin (no symbol '" + std::string(sym) + "')");
    int abi = lib->get_alias<detail::AbiFn>("cmd_plugin_abi")();
    if (abi != kPluginAbiVersion) {
        std::ostringstream m;
        m << file << ": plugin built for ABI version " << abi << ", but this cmdhub has ABI version "
          << kPluginAbiVersion << "; rebuild the plugin against this cmdhub";
        throw PluginError(m.str());
    }
    Loaded l{lib, lib->get_alias<detail::InfoFn>("cmd_plugin_info")()};  // copied into core memory
    if (l.info.kind != f.kind || l.info.name != f.name)
        throw PluginError(file + ": file name says " + to_string(f.kind) + " '" + f.name + "' but the plugin says " +
                          to_string(l.info.kind) + " '" + l.info.name + "'");
    return l;
}

std::shared_ptr<Plugin> instantiate(const Loaded& l) {
    Plugin* raw = nullptr;
    try {
        raw = l.lib->get_alias<detail::CreateFn>("cmd_plugin_create")();
    } catch (const std::exception& e) {
        throw PluginError(l.info.name + " " + to_string(l.info.kind) + ": cannot be created: " + e.what());
    }
    raw->set_info(l.info);
    // The deleter holds the library: it stays loaded while the object lives
    // (Boost.DLL tutorial 8).
    auto lib = l.lib;
    return std::shared_ptr<Plugin>(raw, [lib](Plugin* p) { delete p; });
}

}  // namespace

PluginRegistry::PluginRegistry(std::vector<fs::path> search_path) : path_(std::move(search_path)) {}

std::vector<fs::path> PluginRegistry::default_search_path(const std::vector<fs::path>& cli) {
    std::vector<fs::path> p = cli;
    if (const char* env = std::getenv("CMDHUB_PLUGIN_PATH")) {
        std::string s = env;
        std::size_t start = 0;
        while (start <= s.size()) {
            auto end = s.find(':', start);
            if (end == std::string::npos) end = s.size();
            if (end > start) p.emplace_back(s.substr(start, end - start));
            start = end + 1;
        }
    }
    try {
        fs::path exe = boost::dll::program_location().string();
        p.push_back(exe.parent_path().parent_path() / "lib" / "cmdhub" / "plugins");
    } catch (...) {
    }
    return p;
}

std::string PluginRegistry::file_name(PluginKind kind, const std::string& name) {
    return std::string("libcmd_") + to_string(kind) + "_" + name + ".so";
}

std::vector<PluginRecord> PluginRegistry::list(std::vector<std::string>* problems) const {
    std::vector<PluginRecord> out;
    for (const auto& f : scan(path_)) {
        try {
            auto l = load(f);
            auto obj = instantiate(l);
            OptionSet opts(l.info.name);
            obj->declare_options(opts);
            out.push_back({l.info, opts.infos(), f.file});
        } catch (const std::exception& e) {
            if (problems) problems->push_back(e.what());
        }
    }
    return out;
}

PluginRecord PluginRegistry::describe(const std::string& name, const PluginKind* kind) const {
    for (const auto& f : scan(path_)) {
        if (f.name != name || (kind && f.kind != *kind)) continue;
        auto l = load(f);
        auto obj = instantiate(l);
        OptionSet opts(l.info.name);
        obj->declare_options(opts);
        return {l.info, opts.infos(), f.file};
    }
    throw PluginError("no plugin named '" + name + "'");
}

std::shared_ptr<Plugin> PluginRegistry::create(PluginKind kind, const std::string& name) const {
    auto found = scan(path_);
    for (const auto& f : found)
        if (f.kind == kind && f.name == name) return instantiate(load(f));
    std::string avail;
    for (const auto& f : found)
        if (f.kind == kind) avail += (avail.empty() ? "" : ", ") + f.name;
    std::string where;
    for (const auto& d : path_) where += (where.empty() ? "" : ":") + d.string();
    throw PluginError(std::string("no ") + to_string(kind) + " plugin named '" + name + "'; available " +
                      to_string(kind) + "s: " + (avail.empty() ? "none" : avail) + " (searched " + where + ")");
}

template <class T>
static std::shared_ptr<T> as(std::shared_ptr<Plugin> p, PluginKind kind) {
    auto t = std::dynamic_pointer_cast<T>(p);
    if (!t) throw PluginError(p->info().name + ": says it is a " + to_string(kind) + " but does not implement one");
    return t;
}

std::shared_ptr<Reader> PluginRegistry::reader(const std::string& n) const {
    return as<Reader>(create(PluginKind::Reader, n), PluginKind::Reader);
}
std::shared_ptr<Writer> PluginRegistry::writer(const std::string& n) const {
    return as<Writer>(create(PluginKind::Writer, n), PluginKind::Writer);
}
std::shared_ptr<Solver> PluginRegistry::solver(const std::string& n) const {
    return as<Solver>(create(PluginKind::Solver, n), PluginKind::Solver);
}

}  // namespace cmd
