#pragma once
// What the command-line tools (cmdconvert, cmdsolve) share: splitting the
// plugin options off the command line, routing them to the plugins, the
// options every tool takes, --list-plugins and --help-plugin.
//
// Exit codes, the same for every tool: 0 done; 1 the work failed (bad input
// data, a plugin or the run failed); 2 usage: the command line or a case file
// asks for something invalid (an unknown option or key, a bad value, a
// missing required option: an OptionError).
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options/options_description.hpp>

#include "cmdhub/options.hpp"

namespace cmd {

class PluginRegistry;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// `--<plugin>.<option> VALUE` (or `=VALUE`) on a tool's command line.
struct PluginOption {
    std::string plugin, name, value;
};

// Takes the plugin options out of argv (a plugin option followed by another
// `--` option, or by nothing, is a flag and means "true") and returns the rest
// for Program_options.
std::vector<std::string> split_plugin_options(int argc, char** argv, std::vector<PluginOption>& out);

// The options every tool takes.
struct ToolOptions {
    bool help = false, version = false, list_plugins = false, quiet = false;
    std::vector<std::string> help_plugin;  // --help-plugin NAME (repeatable)
    std::vector<std::string> plugin_path;  // --plugin-path DIR (repeatable)
    std::string report;                    // --report FILE.json
};
// Adds --help, --version, --list-plugins, --help-plugin, --plugin-path,
// --report and --quiet, bound to `t`.
void add_tool_options(boost::program_options::options_description& desc, ToolOptions& t);

// Parses `args` (what split_plugin_options left) against `desc` and stores
// the values in their targets; a bad command line is an OptionError "...
// (see <tool> --help)". Returns the options as given, in order (option
// name, its first value), for a tool whose options' order means something
// (cmdconvert's --from ... --input groups).
std::vector<std::pair<std::string, std::string>> parse_tool_command_line(
    const std::vector<std::string>& args, const boost::program_options::options_description& desc,
    const std::string& tool);

// A tool's main(): runs `body` and turns an exception into the one
// "<tool>: error: ..." line on stderr (printed when `print`: under MPI on one
// rank only) and the exit code, kExitUsage for an OptionError, else
// kExitFailure. Returns body's code when it returns.
int run_tool(const std::string& tool, const std::function<int()>& body, bool print = true);

// A plugin taking part in a run, and the role it has there ("reader",
// "writer", "solver").
struct PluginRole {
    std::string role;
    OptionSet* options;
};
// Hands each plugin option to the option set of its plugin (when the same
// plugin has two roles, to each that declares the option). Throws OptionError
// for an option of a plugin that takes no part (naming those that do) or one
// that no set declares (listing the valid ones; a solver's are its case-file
// keys, named so).
void apply_plugin_options(const std::vector<PluginOption>& options, const std::vector<PluginRole>& roles);

// The warnings of the sets (old spellings used), as "<tool>: warning: ..." lines.
std::vector<std::string> option_warnings(const std::string& tool, const std::vector<const OptionSet*>& sets);

// --list-plugins: a table of every plugin found (kind, name, version, file)
// on `out`, "<tool>: warning: skipped ..." for each file that is not one on
// `err`. Returns how many plugins were found.
std::size_t print_plugin_list(const PluginRegistry& registry, const std::string& tool, std::ostream& out,
                              std::ostream& err);

// --help-plugin NAME: every plugin of that name (a reader and a writer may
// share one) with its description and options, a solver's as case-file keys;
// an optional option is shown as "(optional)", one with a default as
// "(default X)". Throws PluginError when there is no plugin of that name.
void print_plugin_help(const PluginRegistry& registry, const std::string& name, const std::string& tool,
                       std::ostream& out);

}  // namespace cmd
