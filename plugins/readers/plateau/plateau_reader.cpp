// The `plateau` reader plugin: MLIT Project PLATEAU 3D city models
// (CityGML 2.0, i-UR): buildings with measured heights, the terrain TIN and
// the inundation assumptions' water bodies, in a projected CRS. README.md.
#include <cmath>
#include <fstream>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "plateau_dataset.hpp"
#include "plateau_format.hpp"

namespace {

constexpr const char* kVersion = "1.0";

class PlateauReader : public cmd::Reader {
public:
    void declare_options(cmd::OptionSet& o) override {
        o.add("crs", "target CRS: a projected one, e.g. EPSG:6677 (JGD2011 plane-rectangular zone IX; zones I-XIX are "
                     "EPSG:6669-6687) or any projected CRS PROJ knows; required (cmdconvert --crs sets it)",
              crs_, "");
        o.add("source-crs", "CRS of the coordinates when the file's srsName names none (EPSG:N); default: the "
                            "CityModel envelope's (PLATEAU: EPSG:6697, JGD2011 latitude longitude + height)",
              source_crs_, "");
        o.add("footprint", "building footprint: auto (lod0FootPrint, else lod0RoofEdge, else the lowest face of the "
                           "LOD1 solid), lod0 (LOD0 only), lod1 (the LOD1 solid's lowest face)",
              footprint_, "auto");
        o.add("storey-height", "m per storey: the height of a building with neither bldg:measuredHeight nor a LOD1 "
                               "solid is storeysAboveGround x this",
              storey_height_, 3.0);
        o.add("grid-spacing", "cell size of the elevation grid made from a dem:TINRelief (or the flat ground), m",
              grid_spacing_, 5.0);
        o.add("flat-ground", "without a terrain TIN: an assumed flat ground at this elevation (m) under the "
                             "buildings, gridded (elevation_source 2: not measured); none: no elevation grid",
              flat_ground_, "none");
        o.add("margin", "flat ground: how far (m) the grid reaches beyond the buildings", margin_, 20.0);
        o.add("extent", "grid extent xmin,ymin,xmax,ymax (m, target CRS); default: the TIN's (or the buildings' "
                        "plus margin)",
              extent_, "");
    }

private:
    bool do_identify(const std::filesystem::path& file) override {
        std::ifstream in(file, std::ios::binary);
        char buf[4096] = {};
        in.read(buf, sizeof buf);
        const std::string_view s(buf, static_cast<std::size_t>(in.gcount()));
        return s.find("CityModel") != std::string_view::npos &&
               s.find("http://www.opengis.net/citygml/") != std::string_view::npos;
    }

    cmd::Dataset do_read(const std::vector<std::filesystem::path>& inputs, cmd::Context& ctx) override {
        if (inputs.empty()) throw cmd::InputError("plateau: no input files given");
        cmd::plateau::Options o;
        if (footprint_ == "auto") o.footprint = cmd::plateau::FootprintSource::Auto;
        else if (footprint_ == "lod0") o.footprint = cmd::plateau::FootprintSource::Lod0;
        else if (footprint_ == "lod1") o.footprint = cmd::plateau::FootprintSource::Lod1;
        else throw cmd::OptionError("plateau: option footprint: '" + footprint_ + "' is not auto, lod0 or lod1");
        if (!(storey_height_ > 0) || !std::isfinite(storey_height_))
            throw cmd::OptionError("plateau: option storey-height: must be > 0 m");
        o.storey_height = storey_height_;
        if (!(grid_spacing_ > 0) || !std::isfinite(grid_spacing_))
            throw cmd::OptionError("plateau: option grid-spacing: must be > 0 m");
        o.grid_spacing = grid_spacing_;
        if (flat_ground_ != "none") o.flat_ground = cmd::parse_real(flat_ground_, "plateau: option flat-ground");
        if (!(margin_ >= 0) || !std::isfinite(margin_)) throw cmd::OptionError("plateau: option margin: must be >= 0 m");
        o.margin = margin_;
        if (!extent_.empty()) {
            const auto v = cmd::parse_real_list(extent_, "plateau: option extent");
            if (v.size() != 4 || !(v[2] > v[0] && v[3] > v[1]))
                throw cmd::OptionError("plateau: option extent: '" + extent_ + "' is not xmin,ymin,xmax,ymax with xmax > xmin, ymax > ymin");
            o.extent = v;
        }
        if (!source_crs_.empty()) {
            std::string s = source_crs_;
            if (s.rfind("EPSG:", 0) == 0 || s.rfind("epsg:", 0) == 0) s = s.substr(5);
            o.source_epsg = int(cmd::parse_integer(s, "plateau: option source-crs"));
            if (!cmd::horizontal_crs(o.source_epsg))
                throw cmd::OptionError("plateau: option source-crs: EPSG:" + s + " is not a CRS PROJ knows");
        }
        if (!crs_.empty()) o.crs_epsg = cmd::parse_projected_crs(crs_, "plateau: option crs");

        cmd::Stopwatch clock;
        std::vector<cmd::plateau::File> files;
        std::vector<std::string> unread;  // files with nothing this reader takes: skipped unless all are
        for (const auto& p : inputs) {
            cmd::plateau::File f = cmd::plateau::parse_file(p.string());
            if (std::string m = cmd::plateau::nothing_to_read(f); !m.empty()) unread.push_back(m);
            else files.push_back(std::move(f));
        }
        if (files.empty()) throw cmd::InputError(unread.front());
        const double parse_s = clock.seconds();
        if (o.crs_epsg == 0) {
            double lat = 35.68, lon = 139.69;
            const auto& f = files.front();
            for (const auto& b : f.buildings)
                if (!b.lod0_footprint.empty()) {
                    lat = b.lod0_footprint[0].exterior[0].lat, lon = b.lod0_footprint[0].exterior[0].lon;
                    break;
                }
            throw cmd::OptionError(cmd::no_target_crs_message(f.path, lon, lat, "plateau"));
        }
        cmd::plateau::Result r = cmd::plateau::to_dataset(files, o);
        const double total_s = clock.seconds();
        cmd::Dataset& ds = r.data;
        const std::string optline = "crs=EPSG:" + std::to_string(o.crs_epsg) + "; source-crs=" + source_crs_ +
                                    "; footprint=" + footprint_ + "; storey-height=" + std::to_string(storey_height_) +
                                    "; grid-spacing=" + std::to_string(grid_spacing_) + "; flat-ground=" + flat_ground_ +
                                    "; margin=" + std::to_string(margin_) + "; extent=" + extent_;
        for (const auto& f : files) {
            ds.meta.provenance.push_back({f.path, std::string("plateau ") + kVersion, optline});
            if (!f.encoding.empty()) r.lines.push_back("plateau: " + f.path + " read as " + f.encoding);
        }
        auto& j = ctx.report.json["plateau"];
        j = r.report;
        j["crs_epsg"] = o.crs_epsg;
        j["parse_seconds"] = parse_s;
        j["seconds"] = total_s;
        for (const auto& u : unread) r.lines.push_back("plateau: skipped " + u);
        j["skipped_files"] = unread;
        for (const auto& l : r.lines) ctx.report.say(l);
        return ds;
    }

    std::string crs_, source_crs_, footprint_, flat_ground_, extent_;
    double storey_height_ = 3, grid_spacing_ = 5, margin_ = 20;
};

}  // namespace

CMD_PLUGIN(PlateauReader, cmd::PluginKind::Reader, "plateau", kVersion,
           "MLIT Project PLATEAU 3D city models (CityGML 2.0 + i-UR): buildings, terrain TIN, inundation water bodies",
           {".gml"})
