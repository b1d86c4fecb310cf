#pragma once
// What the command-line tools share.
#include <string>
#include <vector>

namespace cmd {

// `--<plugin>.<option> VALUE` (or `=VALUE`) on a tool's command line.
struct PluginOption {
    std::string plugin, name, value;
};

// Takes the plugin options out of argv (a plugin option followed by another
// `--` option, or by nothing, is a flag and means "true") and returns the rest
// for Program_options.
std::vector<std::string> split_plugin_options(int argc, char** argv, std::vector<PluginOption>& out);

}  // namespace cmd
