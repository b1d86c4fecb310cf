// Example third-party reader, built out of tree against the installed SDK:
// text files of "x y z" lines (metres) become the `elevation_points` layer.
#include <fstream>
#include <optional>
#include <sstream>

#include <cmdhub/error.hpp>
#include <cmdhub/plugin.hpp>

namespace {

class XyzReader : public cmd::Reader {
    std::optional<int> epsg_;  // an optional option: not given, the CRS is unknown
    void declare_options(cmd::OptionSet& o) override {
        o.add("epsg", "EPSG code of the coordinates; not given: unknown", epsg_);
    }

    cmd::Dataset do_read(const std::vector<std::filesystem::path>& inputs, cmd::Context& ctx) override {
        cmd::Dataset d;
        d.meta.crs_epsg = epsg_.value_or(0);  // the CMD's 0: unknown
        auto& L = d.shape("elevation_points", cmd::GeometryType::Point);
        for (const auto& in : inputs) {
            std::ifstream f(in);
            if (!f) throw cmd::InputError(in.string() + ": cannot open");
            std::string line;
            for (int n = 1; std::getline(f, line); ++n) {
                if (line.empty() || line[0] == '#') continue;
                std::istringstream s(line);
                double x, y, z;
                if (!(s >> x >> y >> z))
                    throw cmd::InputError(in.string() + ": line " + std::to_string(n) + ": expected 'x y z'");
                cmd::Feature p;
                p.cls = "spot_height";
                p.parts = {{{x, y, z}}};
                p.attributes["z"] = z;
                L.features.push_back(p);
            }
        }
        ctx.report.say("xyz: " + std::to_string(L.features.size()) + " points");
        return d;
    }
};

}  // namespace

CMD_PLUGIN(XyzReader, cmd::PluginKind::Reader, "xyz", "0.1.0", "x y z text points (SDK example)", {".xyz"})
