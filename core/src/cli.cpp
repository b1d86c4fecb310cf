#include "cmdhub/cli.hpp"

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

}  // namespace cmd
