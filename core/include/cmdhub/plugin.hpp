#pragma once
// The plugin API (SPEC 3). A plugin is a shared library
// `libcmd_<kind>_<name>.so` that exports, in the ELF section "cmd", three
// aliases (Boost.DLL): its ABI version, its PluginInfo, and a factory.
// The registry reads the first two without doing any work and refuses a
// library whose ABI version differs from the core's.
//
// A plugin author writes one class deriving from Reader, Writer or Solver and
// one line: CMD_PLUGIN(MyReader, cmd::PluginKind::Reader, "name", "1.0", "what it does", {".ext"})
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <boost/dll/alias.hpp>

#include "cmdhub/dataset.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/report.hpp"

// Bump whenever a type crossing the plugin boundary changes layout or meaning.
#define CMD_PLUGIN_ABI_VERSION_CORE 2  // 2: OptionSet with optional options (issue 15)
#ifndef CMD_PLUGIN_ABI_VERSION
#define CMD_PLUGIN_ABI_VERSION CMD_PLUGIN_ABI_VERSION_CORE
#endif

namespace cmd {

constexpr int kPluginAbiVersion = CMD_PLUGIN_ABI_VERSION_CORE;

enum class PluginKind { Reader, Writer, Solver };
const char* to_string(PluginKind);

struct PluginInfo {
    PluginKind kind = PluginKind::Reader;
    std::string name;
    std::string version;
    std::string description;
    std::vector<std::string> extensions;  // readers: file name endings taken from a folder, e.g. ".dm"
};

// What the tool hands a reader or writer besides its data.
struct Context {
    Report& report;
};

class Plugin {
public:
    virtual ~Plugin() = default;
    // Bind options to members (called once, right after creation).
    virtual void declare_options(OptionSet&) {}
    // Set by the registry: who this is, for error messages.
    const PluginInfo& info() const { return info_; }
    void set_info(const PluginInfo& i) { info_ = i; }

protected:
    // Rethrows any exception from `f` as a PluginError naming this plugin (an
    // OptionError as an OptionError naming it).
    template <class F>
    auto guarded(F&& f) -> decltype(f());

private:
    PluginInfo info_;
};

class Reader : public Plugin {
public:
    // Non-virtual: the core controls error wrapping (PDAL's prepare/execute).
    Dataset read(const std::vector<std::filesystem::path>& inputs, Context& ctx);
    // Cheap probe: can this reader take this file? (GDAL's Identify)
    bool identify(const std::filesystem::path& file);

private:
    virtual Dataset do_read(const std::vector<std::filesystem::path>& inputs, Context& ctx) = 0;
    virtual bool do_identify(const std::filesystem::path&) { return false; }
};

class Writer : public Plugin {
public:
    void write(const Dataset& data, const std::filesystem::path& output, Context& ctx);

private:
    virtual void do_write(const Dataset& data, const std::filesystem::path& output, Context& ctx) = 0;
};

// What cmdsolve hands a solver. The communicator is passed as its Fortran
// handle (MPI_Comm_c2f) so that the core's headers need not include <mpi.h>.
struct SolverContext {
    std::filesystem::path model;
    std::filesystem::path case_file;
    std::filesystem::path output;
    int mpi_comm_f = 0;
    int rank = 0, size = 1;
    Report& report;
};

class Solver : public Plugin {
public:
    // Returns the process exit code (0 on success).
    int run(SolverContext& ctx);

private:
    virtual int do_run(SolverContext& ctx) = 0;
};

// -- implementation of the guard -------------------------------------------
[[noreturn]] void rethrow_as_plugin_error(const PluginInfo& info);

template <class F>
auto Plugin::guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (...) {
        rethrow_as_plugin_error(info_);
    }
}

namespace detail {
using CreateFn = Plugin*();
using InfoFn = const PluginInfo&();
using AbiFn = int();
}  // namespace detail

}  // namespace cmd

// Export a plugin class. Use once, at namespace scope, in one source file.
#define CMD_PLUGIN(CLASS, KIND, NAME, VERSION, DESCRIPTION, ...)                         \
    namespace cmd_plugin_export {                                                          \
    static int abi_version() { return CMD_PLUGIN_ABI_VERSION; }                            \
    static const ::cmd::PluginInfo& plugin_info() {                                        \
        static const ::cmd::PluginInfo info{KIND, NAME, VERSION, DESCRIPTION,              \
                                            std::vector<std::string> __VA_ARGS__};         \
        return info;                                                                       \
    }                                                                                      \
    static ::cmd::Plugin* create() { return new CLASS(); }                                 \
    }                                                                                      \
    BOOST_DLL_ALIAS_SECTIONED(cmd_plugin_export::abi_version, cmd_plugin_abi, cmd)         \
    BOOST_DLL_ALIAS_SECTIONED(cmd_plugin_export::plugin_info, cmd_plugin_info, cmd)        \
    BOOST_DLL_ALIAS_SECTIONED(cmd_plugin_export::create, cmd_plugin_create, cmd)
