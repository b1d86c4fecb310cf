// The `fgd` reader plugin: GSI Fundamental Geospatial Data (基盤地図情報,
// JPGIS GML): DEMs (DEM1A/5A/5B/5C/10A/10B) into `elevation` and
// `elevation_source`, building outlines (BldA) into `buildings`, coastlines
// (Cstline) into `coastline`, in a projected CRS. README.md.
#include <fstream>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "fgd_dataset.hpp"
#include "fgd_format.hpp"

namespace {

constexpr const char* kVersion = "1.0";

class FgdReader : public cmd::Reader {
public:
    void declare_options(cmd::OptionSet& o) override {
        o.add("crs", "target CRS: a projected one, e.g. EPSG:6676 (JGD2011 plane-rectangular zone VIII; zones I-XIX "
                     "are EPSG:6669-6687) or any projected CRS PROJ knows; required (cmdconvert --crs sets it)",
              crs_, "");
        o.add("grid-spacing", "cell size of the elevation grid, m; 0: the DEM's nominal spacing (1, 5 or 10 m)",
              grid_spacing_, 0.0);
        o.add("resampling", "from the DEM's latitude/longitude points to the grid's cell centres: bilinear (between "
                            "the four points around, those with data) or nearest (the point whose cell holds the centre)",
              resampling_, "bilinear");
        o.add("extent", "the grid: inside (the whole cells inside the tiles' outline, so that every cell has data "
                        "where the tiles do), box (the whole cells around it; those outside the tiles have no data), "
                        "or xmin,ymin,xmax,ymax (m, x east, y north, in the target CRS)",
              extent_, "inside");
        o.add("sea-level", "elevation given to 海水面 (sea) points that have none (-9999), m: the still-water level",
              sea_level_, 0.0);
        o.add("floor-height", "m per floor for the building grid (the default type heights are floors of it: "
                              "普通建物 ordinary 2, 堅ろう建物 solid 3, 無壁舎 sheds 1); GSI outlines carry no heights",
              floor_height_, 3.0);
        o.add("type-heights", "building height by type: a file of 'type = height' lines or inline "
                              "'ordinary=6,solid=12'; replaces the entries it names",
              type_heights_, "");
        o.add("sheds", "wall-less buildings (普通無壁舎, 堅ろう無壁舎): solid (drawn) or skip", sheds_, "solid");
    }

private:
    bool do_identify(const std::filesystem::path& file) override {
        std::ifstream in(file, std::ios::binary);
        char buf[4096] = {};
        in.read(buf, sizeof buf);
        const std::string_view s(buf, static_cast<std::size_t>(in.gcount()));
        return s.find("http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema") != std::string_view::npos;
    }

    cmd::Dataset do_read(const std::vector<std::filesystem::path>& inputs, cmd::Context& ctx) override {
        if (inputs.empty()) throw cmd::InputError("fgd: no input files given");
        cmd::fgd::Options o;
        if (resampling_ == "bilinear") o.resampling = cmd::Resampling::Bilinear;
        else if (resampling_ == "nearest") o.resampling = cmd::Resampling::Nearest;
        else throw cmd::OptionError("fgd: option resampling: '" + resampling_ + "' is not bilinear or nearest");
        if (!(grid_spacing_ >= 0) || !std::isfinite(grid_spacing_))
            throw cmd::OptionError("fgd: option grid-spacing: must be > 0 m (or 0 for the DEM's own)");
        o.grid_spacing = grid_spacing_;
        if (extent_ == "box") {
            o.extent_box = true;
        } else if (extent_ != "inside") {
            const auto v = cmd::parse_real_list(extent_, "fgd: option extent");
            if (v.size() != 4 || !(v[2] > v[0] && v[3] > v[1]))
                throw cmd::OptionError("fgd: option extent: '" + extent_ + "' is not xmin,ymin,xmax,ymax with xmax > xmin, ymax > ymin");
            o.extent = v;
        }
        if (!std::isfinite(sea_level_)) throw cmd::OptionError("fgd: option sea-level: not a number");
        o.sea_level = sea_level_;
        o.buildings = cmd::terrain::building_height_options(floor_height_, type_heights_, sheds_, "fgd");
        if (!crs_.empty()) o.crs_epsg = cmd::parse_projected_crs(crs_, "fgd: option crs");

        cmd::Stopwatch clock;
        std::vector<cmd::fgd::File> files;
        std::vector<std::string> unread;  // files with nothing this reader takes: skipped unless all are
        for (const auto& p : inputs) {
            cmd::fgd::File f = cmd::fgd::parse_file(p.string());
            if (std::string m = cmd::fgd::nothing_to_read(f); !m.empty()) unread.push_back(m);
            else files.push_back(std::move(f));
        }
        if (files.empty()) throw cmd::InputError(unread.front());
        const double parse_s = clock.seconds();
        if (o.crs_epsg == 0) {
            double lat = 0, lon = 0;
            const auto& f = files.front();
            if (!f.dems.empty()) lat = 0.5 * (f.dems[0].lat0 + f.dems[0].lat1), lon = 0.5 * (f.dems[0].lon0 + f.dems[0].lon1);
            else if (!f.features.empty() && !f.features[0].rings.empty() && !f.features[0].rings[0].empty())
                lat = f.features[0].rings[0][0].first, lon = f.features[0].rings[0][0].second;
            throw cmd::OptionError(cmd::no_target_crs_message(f.path, lon, lat, "fgd"));
        }
        cmd::fgd::Result r = cmd::fgd::to_dataset(files, o);
        const double total_s = clock.seconds();
        cmd::Dataset& ds = r.data;
        std::string optline = "crs=EPSG:" + std::to_string(o.crs_epsg) + "; grid-spacing=" + std::to_string(grid_spacing_) +
                              "; resampling=" + resampling_ + "; extent=" + extent_ + "; sea-level=" +
                              std::to_string(sea_level_) + "; floor-height=" + std::to_string(floor_height_) +
                              "; type-heights=" + type_heights_ + "; sheds=" + sheds_;
        std::string meshes;
        for (const auto& f : files) {
            ds.meta.provenance.push_back({f.path, std::string("fgd ") + kVersion, optline});
            for (const auto& t : f.dems) meshes += (meshes.empty() ? "" : ",") + t.mesh;
            if (!f.encoding.empty()) r.lines.push_back("fgd: " + f.path + " read as " + f.encoding + " (Shift_JIS)");
        }
        if (!meshes.empty()) ds.meta.extra["fgd.meshes"] = meshes;
        auto& j = ctx.report.json["fgd"];
        j = r.report;
        j["crs_epsg"] = o.crs_epsg;
        j["parse_seconds"] = parse_s;
        j["seconds"] = total_s;
        for (const auto& u : unread) r.lines.push_back("fgd: skipped " + u);
        j["skipped_files"] = unread;
        for (const auto& l : r.lines) ctx.report.say(l);
        return ds;
    }

    std::string crs_, resampling_, extent_, type_heights_, sheds_;
    double grid_spacing_ = 0, sea_level_ = 0, floor_height_ = 3;
};

}  // namespace

CMD_PLUGIN(FgdReader, cmd::PluginKind::Reader, "fgd", kVersion,
           "GSI Fundamental Geospatial Data (基盤地図情報, JPGIS GML): DEMs, building outlines, coastlines",
           {".xml"})
