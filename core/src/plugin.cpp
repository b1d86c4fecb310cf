#include "cmdhub/plugin.hpp"

#include <algorithm>
#include <cctype>

#include "cmdhub/error.hpp"
#include "cmdhub/inputs.hpp"

namespace fs = std::filesystem;

namespace cmd {

const char* to_string(PluginKind k) {
    switch (k) {
        case PluginKind::Reader: return "reader";
        case PluginKind::Writer: return "writer";
        case PluginKind::Solver: return "solver";
    }
    return "?";
}

void rethrow_as_plugin_error(const PluginInfo& info) {
    std::string who = info.name + " " + to_string(info.kind);
    try {
        throw;
    } catch (const PluginError& e) {
        throw;  // already names a plugin
    } catch (const OptionError& e) {
        throw OptionError(who + ": " + e.what());  // still a usage error (cli.hpp's exit code 2)
    } catch (const std::exception& e) {
        throw PluginError(who + ": " + e.what());
    } catch (...) {
        throw PluginError(who + ": unknown exception");
    }
}

Dataset Reader::read(const std::vector<fs::path>& inputs, Context& ctx) {
    auto files = expand_inputs(inputs, info().extensions);
    return guarded([&] { return do_read(files, ctx); });
}

bool Reader::identify(const fs::path& file) {
    return guarded([&] { return do_identify(file); });
}

void Writer::write(const Dataset& data, const fs::path& output, Context& ctx) {
    guarded([&] { do_write(data, output, ctx); });
}

int Solver::run(SolverContext& ctx) {
    return guarded([&] { return do_run(ctx); });
}

std::vector<fs::path> expand_inputs(const std::vector<fs::path>& inputs, const std::vector<std::string>& extensions) {
    auto lower = [](std::string s) {
        std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
        return s;
    };
    std::vector<fs::path> out;
    for (const auto& in : inputs) {
        std::error_code ec;
        if (fs::is_directory(in, ec)) {
            std::vector<fs::path> found;
            for (const auto& e : fs::directory_iterator(in, ec)) {
                if (!e.is_regular_file()) continue;
                std::string name = lower(e.path().filename().string());
                for (const auto& ext : extensions) {
                    std::string x = lower(ext);
                    if (name.size() >= x.size() && name.compare(name.size() - x.size(), x.size(), x) == 0) {
                        found.push_back(e.path());
                        break;
                    }
                }
            }
            if (found.empty()) {
                std::string list;
                for (const auto& x : extensions) list += (list.empty() ? "" : ", ") + x;
                throw InputError(in.string() + ": folder holds no input file (looked for " +
                                 (list.empty() ? std::string("any known ending") : list) + ")");
            }
            std::sort(found.begin(), found.end());
            out.insert(out.end(), found.begin(), found.end());
        } else if (fs::exists(in, ec)) {
            out.push_back(in);
        } else {
            throw InputError(in.string() + ": no such file or folder");
        }
    }
    return out;
}

}  // namespace cmd
