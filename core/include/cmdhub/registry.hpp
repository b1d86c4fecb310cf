#pragma once
// Finds plugins by listing the directories of a search path, reads their
// metadata without running them, and creates them (SPEC 3). Every object a
// plugin creates holds a reference to its library, so the library stays
// loaded for as long as the object lives.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cmdhub/plugin.hpp"

namespace cmd {

struct PluginRecord {
    PluginInfo info;
    std::vector<OptionInfo> options;
    std::filesystem::path file;
};

class PluginRegistry {
public:
    // Directories in search order; the first library found for a kind+name wins.
    explicit PluginRegistry(std::vector<std::filesystem::path> search_path);

    // `--plugin-path` entries, then CMDHUB_PLUGIN_PATH (colon-separated), then
    // the plugin directory next to the running executable (../lib/cmdhub/plugins).
    static std::vector<std::filesystem::path> default_search_path(
        const std::vector<std::filesystem::path>& cli_paths);

    // Every plugin found; files that are named like plugins but are not
    // loadable are reported through `problems`.
    std::vector<PluginRecord> list(std::vector<std::string>* problems = nullptr) const;
    // Metadata of one plugin, found by name (any kind when kind is null).
    PluginRecord describe(const std::string& name, const PluginKind* kind = nullptr) const;

    std::shared_ptr<Reader> reader(const std::string& name) const;
    std::shared_ptr<Writer> writer(const std::string& name) const;
    std::shared_ptr<Solver> solver(const std::string& name) const;

    const std::vector<std::filesystem::path>& search_path() const { return path_; }

    // Library file name for a plugin: libcmd_<kind>_<name>.so
    static std::string file_name(PluginKind kind, const std::string& name);

private:
    std::shared_ptr<Plugin> create(PluginKind kind, const std::string& name) const;
    std::vector<std::filesystem::path> path_;
};

}  // namespace cmd
