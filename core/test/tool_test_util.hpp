#pragma once
// Helpers for tests that run the tools and GDAL's command-line programs
// (the geodata readers' and writers' tests).
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"

namespace cmd::test {

struct Run {
    int code;
    std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs a shell command line; stdout and stderr go through files in `dir`.
inline Run sh(const std::string& cmdline, const std::filesystem::path& dir) {
    const std::string o = (dir / "stdout.txt").string(), e = (dir / "stderr.txt").string();
    const int st = std::system((cmdline + " >" + o + " 2>" + e).c_str());
    Run r{WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
    std::filesystem::remove(o);
    std::filesystem::remove(e);
    return r;
}

// A reader through the registry with --<reader>.<option> values, as cmdconvert
// runs it; its report JSON in *report when given.
inline Dataset read_with(const std::string& reader, const std::vector<std::filesystem::path>& inputs,
                         const std::vector<std::pair<std::string, std::string>>& options,
                         nlohmann::json* report = nullptr) {
    PluginRegistry reg(PluginRegistry::default_search_path({}));
    auto r = reg.reader(reader);
    OptionSet os(reader);
    r->declare_options(os);
    for (const auto& [k, v] : options) os.set(k, v);
    Report rep;
    rep.quiet = true;
    Context ctx{rep};
    Dataset ds = r->read(inputs, ctx);
    if (report) *report = rep.json;
    return ds;
}

inline bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

inline std::string cmdconvert() {
    const char* b = std::getenv("CMDHUB_BINARY_DIR");
    return b ? std::string(b) + "/bin/cmdconvert" : std::string("cmdconvert");
}

// Points through GDAL's gdaltransform (PROJ, traditional GIS order: lon lat
// or east north), independently of cmdhub's own code. NaN where it fails.
inline std::vector<std::pair<double, double>> gdal_transform(const std::vector<std::pair<double, double>>& pts,
                                                             const std::string& from, const std::string& to,
                                                             const std::filesystem::path& dir) {
    const auto in = dir / "gdaltransform_in.txt";
    {
        std::ofstream f(in);
        f.precision(17);
        for (const auto& [x, y] : pts) f << x << " " << y << "\n";
    }
    const Run r = sh("gdaltransform -output_xy -s_srs " + from + " -t_srs " + to + " < " + in.string(), dir);
    std::filesystem::remove(in);
    std::vector<std::pair<double, double>> out;
    std::istringstream s(r.out);
    std::string line;
    while (std::getline(s, line)) {
        std::istringstream l(line);
        double x, y;
        if (l >> x >> y) out.emplace_back(x, y);
        else out.emplace_back(std::nan(""), std::nan(""));
    }
    return out;
}

}  // namespace cmd::test
