// The `dmd` reader plugin: DM sheets (数値地形図データ, 公共測量) into the
// Common Modeling Data (SPEC 5). Record parsing in dm_format.cpp, mapping to
// CMD layers and the joins across sheet edges in dm_dataset.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/text.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"
#include "dm_terrain.hpp"

namespace {

constexpr const char* kVersion = "1.0";

class DmdReader : public cmd::Reader {
public:
    void declare_options(cmd::OptionSet& o) override {
        o.add("ignore-contour-z",
              "drop the contour elevations stored in the sheet (属性数値 and 3D z), so that contour "
              "elevation inference can be measured against them",
              ignore_contour_z_, false);
        o.add("datum", "geodetic datum of the plane rectangular coordinates: JGD2011 (EPSG 6669-6687) or "
                       "JGD2000 (EPSG 2443-2461); the DM records do not say which",
              datum_, "JGD2011");
        o.add("zone", "plane rectangular zone 1-19; not given: from the first two digits of the sheet id "
                      "(or of the file name)",
              zone_);
        o.add("join-tolerance", "distance (m) within which end points of pieces cut at a shared sheet edge "
                                "are joined",
              join_tolerance_, 0.01);
        o.add("arc-step", "largest angle (degrees) of one segment when E3 circles and E4 arcs are densified "
                          "to lines",
              arc_step_, 5.0);
        o.add("outside-tolerance", "distance (m) a vertex may lie outside its sheet before the sheet is refused "
                                   "as corrupt",
              outside_tolerance_, 1.0);
        // Issue 4: contour inference (SPEC 6), elevation grid (SPEC 7), building grids (SPEC 8).
        o.add("inference", "contour elevation inference on every contour without z: paper (the paper's steps "
                           "(a)-(c), iterated, with the consistency guard), extended (also higher neighbours and "
                           "closed-ring nesting), none",
              inference_, "paper");
        o.add("dz", "main contour interval, m; not given: estimated from contours that carry z (most common "
                    "difference), else from the map level (1000: 1 m, 2500: 2 m, 5000: 5 m)",
              dz_);
        o.add("grid-method", "elevation gridder: tension (Smith & Wessel splines in tension, no overshoot at sheet "
                             "edges), mincurv (Briggs minimum curvature), nearest (nearest sample + 3x3 mean, the "
                             "paper's)",
              grid_method_, "tension");
        o.add("grid-spacing", "cell size of the elevation and building grids, m; none: no grids", grid_spacing_,
              "5");
        o.add("tension", "tension factor T in [0, 1] of --dmd.grid-method tension", tension_, 0.35);
        o.add("tension-edges-only", "tension only through the edge condition, minimum curvature inside (the "
                                    "default: as accurate as mincurv inside, no overshoot at edges without data); "
                                    "false: tension everywhere",
              tension_edges_only_, true);
        o.add("coastline", "use the coastline (code 5106) as samples at the still-water level and mark the cells "
                           "on its sea side (the side without land samples that reaches the grid edge) as sea: "
                           "elevation = still-water level, elevation_source 3 (no depth without a bathymetry source)",
              coastline_, true);
        o.add("still-water-level", "elevation of the coastline and of the sea cells, m (T.P.)", still_water_level_,
              0.0);
        o.add("extrapolation-distance", "elevation_source 2 (extrapolated) for a cell with no sample within 2 cells "
                                        "and none on both sides within this distance (m) along any of the 4 "
                                        "directions E-W, N-S, NE-SW, NW-SE",
              extrapolation_distance_, 200.0);
        o.add("extent", "grid extent xmin,ymin,xmax,ymax (m, x east, y north); not given: the sheets' extent",
              extent_);
        o.add("floor-height", "m per floor: height of a building with floors; the default type heights are "
                              "floors of it (ordinary 2, solid 3, sheds 1)",
              floor_height_, 3.0);
        o.add("type-heights", "building height by type where the data has neither height nor floors: a file of "
                              "'type = height' lines, or inline 'ordinary=6,solid=12'; replaces the entries it names; "
                              "not given: the floor-height table",
              type_heights_);
        o.add("sheds", "wall-less buildings (shed_ordinary, shed_solid): solid (drawn as blocks) or skip", sheds_,
              "solid");
        o.add_repeatable("truth", "a dmgen ground-truth JSON file: count wrong contour labels and the grid's "
                                  "RMS/max error against its analytic terrain (repeatable, one per sheet)",
                         truth_);
    }

private:
    bool do_identify(const std::filesystem::path& file) override {
        std::ifstream in(file, std::ios::binary);
        char buf[90] = {};
        in.read(buf, sizeof buf);
        std::string_view s(buf, static_cast<std::size_t>(in.gcount()));
        if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
        const std::size_t nl = s.find('\n');
        if (nl == std::string_view::npos) return false;
        const std::size_t len = (nl > 0 && s[nl - 1] == '\r') ? nl - 1 : nl;
        return len == 84 && (s.substr(0, 2) == "M " || s.substr(0, 2) == "I ");
    }

    cmd::Dataset do_read(const std::vector<std::filesystem::path>& inputs, cmd::Context& ctx) override {
        if (inputs.empty()) throw cmd::InputError("dmd: no input sheets given");
        cmd::dm::MapOptions mo;
        if (datum_ == "JGD2011" || datum_ == "jgd2011") {
            mo.jgd2000 = false;
        } else if (datum_ == "JGD2000" || datum_ == "jgd2000") {
            mo.jgd2000 = true;
        } else {
            throw cmd::OptionError("dmd: option datum: '" + datum_ + "' is not JGD2011 or JGD2000");
        }
        if (zone_ && (*zone_ < 1 || *zone_ > 19))
            throw cmd::OptionError("dmd: option zone: " + std::to_string(*zone_) +
                                   " is not a zone 1-19 (leave it out to take it from the sheet id)");
        if (!(join_tolerance_ > 0))
            throw cmd::OptionError("dmd: option join-tolerance: must be > 0 m");
        if (!(outside_tolerance_ >= 0))
            throw cmd::OptionError("dmd: option outside-tolerance: must be >= 0 m");
        if (!(arc_step_ > 0 && arc_step_ <= 90))
            throw cmd::OptionError("dmd: option arc-step: must be in (0, 90] degrees");
        const cmd::dm::TerrainOptions to = terrain_options();
        mo.ignore_contour_z = ignore_contour_z_;
        mo.join_tolerance = join_tolerance_;
        mo.arc_step_deg = arc_step_;
        mo.zone = zone_.value_or(0);  // MapOptions: 0 = from the sheet id

        cmd::Stopwatch clock;
        std::vector<cmd::dm::File> files;
        files.reserve(inputs.size());
        std::int64_t records = 0;
        for (const auto& p : inputs) {
            files.push_back(cmd::dm::parse_file(p.string(), outside_tolerance_));
            records += files.back().records;
        }
        const double parse_s = clock.seconds();
        cmd::dm::MapStats st;
        cmd::Dataset ds = cmd::dm::to_dataset(files, mo, st);
        const double total_s = clock.seconds();

        // Issue 4: contour elevation inference (SPEC 6) and the grids (SPEC 7, 8).
        cmd::Stopwatch terrain_clock;
        cmd::dm::TerrainResult terrain = cmd::dm::apply_terrain(ds, files, mo, to);
        const double terrain_s = terrain_clock.seconds();

        std::ostringstream optline;
        optline << "ignore-contour-z=" << (ignore_contour_z_ ? "true" : "false") << "; datum=" << datum_
                << "; zone=" << (zone_ ? std::to_string(*zone_) : "not given") << "; join-tolerance=" << join_tolerance_ << "; arc-step=" << arc_step_
                << "; outside-tolerance=" << outside_tolerance_ << "; inference=" << inference_ << "; dz=" << (dz_ ? cmd::to_text(*dz_, 15) : "not given")
                << "; grid-method=" << grid_method_ << "; grid-spacing=" << grid_spacing_ << "; tension=" << tension_
                << "; tension-edges-only=" << (tension_edges_only_ ? "true" : "false") << "; coastline="
                << (coastline_ ? "true" : "false") << "; still-water-level=" << still_water_level_
                << "; extrapolation-distance=" << extrapolation_distance_ << "; extent=" << extent_.value_or("not given")
                << "; floor-height=" << floor_height_ << "; type-heights=" << type_heights_.value_or("not given") << "; sheds=" << sheds_;
        std::string sheet_ids;
        nlohmann::json jfiles = nlohmann::json::array();
        for (const auto& f : files) {
            ds.meta.provenance.push_back({f.path, std::string("dmd ") + kVersion, optline.str()});
            nlohmann::json jf;
            jf["path"] = f.path;
            jf["records"] = f.records;
            jf["bom"] = f.had_bom;
            jf["eof_mark"] = f.had_eof_mark;
            jf["lf_only"] = f.lf_only;
            for (const auto& s : f.sheets) {
                const auto& h = s.header;
                if (!sheet_ids.empty()) sheet_ids += ",";
                sheet_ids += h.sheet_id;
                jf["sheets"].push_back({{"id", h.sheet_id},
                                        {"name", h.name},
                                        {"map_level", h.map_level},
                                        {"unit_m", h.unit_m},
                                        {"sw", {h.sw_x, h.sw_y}},
                                        {"ne", {h.ne_x, h.ne_y}},
                                        {"elements", s.elements.size()},
                                        {"skipped_records", s.skipped_records}});
            }
            jfiles.push_back(jf);
        }
        ds.meta.extra["dmd.sheets"] = sheet_ids;
        // For the contour inference (issue 4): the map level implies dz, and
        // attr_value x unit is the stored z that --dmd.ignore-contour-z hides.
        std::set<int> levels;
        std::set<double> units;
        for (const auto& f : files)
            for (const auto& s : f.sheets) {
                levels.insert(s.header.map_level);
                units.insert(s.header.unit_m);
            }
        const auto joined = [](const auto& set) {
            std::ostringstream o;
            for (auto v : set) o << (o.tellp() > 0 ? "," : "") << v;
            return o.str();
        };
        ds.meta.extra["dmd.map_level"] = joined(levels);
        ds.meta.extra["dmd.unit_m"] = joined(units);
        ds.meta.extra["dmd.datum"] = mo.jgd2000 ? "JGD2000" : "JGD2011";
        ds.meta.extra["dmd.zone"] = std::to_string(st.zone);

        auto& j = ctx.report.json["dmd"];
        j["files"] = jfiles;
        j["records"] = records;
        j["elements"] = st.elements;
        j["crs_epsg"] = ds.meta.crs_epsg;
        j["zone"] = st.zone;
        j["contours"] = {{"elements", st.contours},
                         {"features", st.contours_with_z + st.contours_without_z},
                         {"with_z", st.contours_with_z},
                         {"without_z", st.contours_without_z},
                         {"zero_attr_value", st.contours_zero_attr},
                         {"fragments_joined", st.contour_fragments_joined}};
        j["buildings"] = {{"polygons", st.buildings},
                          {"edge_fragments", st.building_fragments},
                          {"joined", st.buildings_joined},
                          {"closed_on_edge", st.buildings_closed_on_edge},
                          {"closed_straight", st.buildings_closed_straight},
                          {"courtyards", st.courtyards},
                          {"courtyards_unmatched", st.courtyards_unmatched}};
        j["circles"] = st.circles;
        j["arcs"] = st.arcs;
        j["attribute_elements_skipped"] = st.attribute_elements;
        for (const auto& [name, layer] : ds.shapes) j["layers"][name] = layer.features.size();
        j["parse_seconds"] = parse_s;
        j["seconds"] = total_s;
        j["inference"] = terrain.inference;
        j["grid"] = terrain.grid;
        for (auto& [k, v] : terrain.buildings.items()) j["buildings"][k] = v;
        j["terrain_seconds"] = terrain_s;

        char line[256];
        std::snprintf(line, sizeof line, "dmd: %zu file(s), sheets %s, %lld records, %lld elements in %.3f s; EPSG:%d",
                      files.size(), sheet_ids.c_str(), static_cast<long long>(records),
                      static_cast<long long>(st.elements), total_s, ds.meta.crs_epsg);
        ctx.report.say(line);
        std::snprintf(line, sizeof line, "dmd: contours %lld (%lld with z from the sheet, %lld without)%s",
                      static_cast<long long>(st.contours_with_z + st.contours_without_z),
                      static_cast<long long>(st.contours_with_z), static_cast<long long>(st.contours_without_z),
                      ignore_contour_z_ ? ", stored z ignored" : "");
        ctx.report.say(line);
        std::snprintf(line, sizeof line,
                      "dmd: buildings %lld (%lld joined across sheets, %lld closed along the sheet edge)",
                      static_cast<long long>(st.buildings), static_cast<long long>(st.buildings_joined),
                      static_cast<long long>(st.buildings_closed_on_edge));
        ctx.report.say(line);
        if (st.buildings_closed_straight > 0 || st.courtyards_unmatched > 0 || st.contours_zero_attr > 0) {
            std::snprintf(line, sizeof line,
                          "dmd: warning: %lld open building outline(s) away from the edge closed straight, %lld "
                          "courtyard(s) outside any building, %lld contour(s) with 属性数値 0 left without z",
                          static_cast<long long>(st.buildings_closed_straight),
                          static_cast<long long>(st.courtyards_unmatched),
                          static_cast<long long>(st.contours_zero_attr));
            ctx.report.say(line);
        }
        if (ds.meta.crs_epsg == 0)
            ctx.report.say("dmd: warning: no plane rectangular zone in the sheet id; CRS unknown (give --dmd.zone)");
        for (const auto& l : terrain.lines) ctx.report.say(l);
        return ds;
    }

    // The issue-4 options, checked before any sheet is read: a bad value is one line.
    cmd::dm::TerrainOptions terrain_options() const {
        cmd::dm::TerrainOptions t;
        if (inference_ != "paper" && inference_ != "extended" && inference_ != "none")
            throw cmd::OptionError("dmd: option inference: '" + inference_ + "' is not paper, extended or none");
        t.inference = inference_;
        if (dz_ && (!(*dz_ > 0) || !std::isfinite(*dz_)))
            throw cmd::OptionError("dmd: option dz: must be a positive number of metres (leave it out to estimate it)");
        t.dz = dz_;
        if (grid_method_ != "nearest" && grid_method_ != "mincurv" && grid_method_ != "tension")
            throw cmd::OptionError("dmd: option grid-method: '" + grid_method_ +
                                   "' is not nearest, mincurv or tension");
        t.grid_method = grid_method_;
        if (grid_spacing_ == "none") {
            t.grid_spacing = 0;
        } else {
            t.grid_spacing = cmd::parse_real(grid_spacing_, "dmd: option grid-spacing");
            if (!(t.grid_spacing > 0) || !std::isfinite(t.grid_spacing))
                throw cmd::OptionError("dmd: option grid-spacing: must be > 0 m, or none for no grids");
        }
        if (!(tension_ >= 0 && tension_ <= 1))
            throw cmd::OptionError("dmd: option tension: must be in [0, 1]");
        t.tension = tension_;
        t.tension_edges_only = tension_edges_only_;
        if (!std::isfinite(still_water_level_))
            throw cmd::OptionError("dmd: option still-water-level: must be a number of metres");
        if (!(extrapolation_distance_ >= 0) || !std::isfinite(extrapolation_distance_))
            throw cmd::OptionError("dmd: option extrapolation-distance: must be >= 0 m");
        t.coastline = coastline_;
        t.still_water_level = still_water_level_;
        t.extrapolation_distance = extrapolation_distance_;
        if (extent_) {
            const auto v = cmd::parse_real_list(*extent_, "dmd: option extent");
            if (v.size() != 4)
                throw cmd::OptionError("dmd: option extent: '" + *extent_ + "' is not xmin,ymin,xmax,ymax");
            if (!(v[2] > v[0] && v[3] > v[1]))
                throw cmd::OptionError("dmd: option extent: '" + *extent_ + "' needs xmax > xmin and ymax > ymin");
            t.extent = cmd::terrain::Extent{v[0], v[1], v[2], v[3]};
        }
        t.buildings = cmd::terrain::building_height_options(floor_height_, type_heights_.value_or(""), sheds_, "dmd");
        for (const auto& p : truth_) {
            std::ifstream in(p);
            if (!in) throw cmd::OptionError("dmd: option truth: cannot open " + p);
            try {
                auto j = nlohmann::json::parse(in);
                if (!j.contains("terrain") || !j.contains("contours") || !j.contains("sheet") ||
                    !j.contains("buildings"))
                    throw cmd::OptionError("dmd: option truth: " + p + " is not a dmgen truth file");
                (void)cmd::dm::dmgen_terrain(j);  // every key the terrain needs is there
                t.truths.push_back(std::move(j));
            } catch (const nlohmann::json::exception& e) {
                throw cmd::OptionError("dmd: option truth: " + p + ": not a dmgen truth file (" + e.what() + ")");
            }
            t.truth_paths.push_back(p);
        }
        return t;
    }

    bool ignore_contour_z_ = false;
    std::string datum_;
    std::optional<int> zone_;
    double join_tolerance_ = 0.01;
    double arc_step_ = 5.0;
    double outside_tolerance_ = 1.0;
    std::string inference_, grid_method_, grid_spacing_, sheds_;
    std::optional<std::string> extent_, type_heights_;
    std::optional<double> dz_;
    double tension_ = 0.35, floor_height_ = 3.0;
    bool tension_edges_only_ = true;
    bool coastline_ = true;
    double still_water_level_ = 0, extrapolation_distance_ = 200;
    std::vector<std::string> truth_;
};

}  // namespace

CMD_PLUGIN(DmdReader, cmd::PluginKind::Reader, "dmd", "1.0",
           "DM sheets (数値地形図データ, 84-byte Shift_JIS records) into CMD layers: contours, elevation_points, "
           "buildings, annotations, code_NNNN",
           {".dm", ".DM"})
