// One ESRI ASCII grid per Grid layer: <output>/<layer>.asc, with <layer>.prj
// (ESRI WKT from PROJ) when the CRS is known. GDAL's AAIGrid driver reads it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/text.hpp"

namespace fs = std::filesystem;

namespace {

class RasterWriter : public cmd::Writer {
    std::optional<std::string> layers_;
    int precision_ = 3;

    void declare_options(cmd::OptionSet& o) override {
        o.add("layers", "comma-separated grid layers to write; not given: all", layers_);
        o.add("precision", "decimals written per value", precision_, 3);
    }

    void do_write(const cmd::Dataset& d, const fs::path& out, cmd::Context& ctx) override {
        if (precision_ < 0 || precision_ > 12) throw cmd::OptionError("raster.precision must be 0..12");
        std::vector<std::string> wanted;  // empty: all
        if (layers_) {
            const std::string& l = *layers_;
            for (std::size_t s = 0; s < l.size();) {
                auto e = l.find(',', s);
                if (e == std::string::npos) e = l.size();
                if (e > s) wanted.push_back(cmd::trim(l.substr(s, e - s)));
                s = e + 1;
            }
            if (wanted.empty()) throw cmd::OptionError("raster.layers: '" + l + "' names no grid layer (leave the option out for all)");
        }
        for (const auto& w : wanted)
            if (!d.grids.count(w)) throw cmd::OptionError("raster.layers: no grid layer '" + w + "' in the data");
        if (d.grids.empty()) throw cmd::Error("the data has no grid layers to write as rasters");
        if (fs::exists(out) && !fs::is_directory(out)) throw cmd::Error(out.string() + ": exists and is not a folder");
        const std::string wkt = cmd::crs_wkt_esri(d.meta.crs_epsg);
        cmd::AtomicOutput files;
        int written = 0;
        for (const auto& [name, G] : d.grids) {
            if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), name) == wanted.end()) continue;
            const auto& s = G.spec;
            if (s.nx == 0 || s.ny == 0) throw cmd::Error("grid '" + name + "' is empty");
            std::ofstream f(files.add(out / (name + ".asc")));
            char buf[64];
            f << "ncols " << s.nx << "\nnrows " << s.ny << "\n";
            std::snprintf(buf, sizeof buf, "%.6f", s.x0);
            f << "xllcorner " << buf << "\n";
            std::snprintf(buf, sizeof buf, "%.6f", s.y0);
            f << "yllcorner " << buf << "\n";
            if (std::abs(s.dx - s.dy) <= 1e-9 * s.dx) {
                std::snprintf(buf, sizeof buf, "%.9g", s.dx);
                f << "cellsize " << buf << "\n";
            } else {  // GDAL's AAIGrid takes dx/dy for non-square cells
                std::snprintf(buf, sizeof buf, "%.9g", s.dx);
                f << "dx " << buf << "\n";
                std::snprintf(buf, sizeof buf, "%.9g", s.dy);
                f << "dy " << buf << "\n";
            }
            std::snprintf(buf, sizeof buf, "%.*f", precision_, static_cast<double>(G.nodata));
            f << "NODATA_value " << buf << "\n";
            std::string line;
            for (std::size_t r = 0; r < s.ny; ++r) {  // ESRI rows run from the north
                std::size_t j = s.ny - 1 - r;
                line.clear();
                for (std::size_t i = 0; i < s.nx; ++i) {
                    float v = G.at(i, j);
                    if (G.is_nodata(v)) v = G.nodata;
                    std::snprintf(buf, sizeof buf, "%s%.*f", i ? " " : "", precision_, static_cast<double>(v));
                    line += buf;
                }
                f << line << "\n";
            }
            f.close();
            if (!f) throw cmd::Error((out / (name + ".asc")).string() + ": cannot write");
            if (!wkt.empty()) {
                std::ofstream p(files.add(out / (name + ".prj")));
                p << wkt << "\n";
                if (!p) throw cmd::Error((out / (name + ".prj")).string() + ": cannot write");
            }
            ++written;
        }
        files.commit();
        ctx.report.json["raster"] = {{"files", written}, {"crs_wkt", !wkt.empty()}};
    }
};

}  // namespace

CMD_PLUGIN(RasterWriter, cmd::PluginKind::Writer, "raster", "1.0.0",
           "Grid layers as ESRI ASCII grids, <output>/<layer>.asc (+ .prj when the CRS is known)", {})
