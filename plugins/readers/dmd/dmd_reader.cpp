// The `dmd` reader plugin: DM sheets (数値地形図データ, 公共測量) into the
// Common Modeling Data (SPEC 5). Record parsing in dm_format.cpp, mapping to
// CMD layers and the joins across sheet edges in dm_dataset.cpp.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"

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
        o.add("zone", "plane rectangular zone 1-19; 0 takes it from the first two digits of the sheet id "
                      "(or of the file name)",
              zone_, 0);
        o.add("join-tolerance", "distance (m) within which end points of pieces cut at a shared sheet edge "
                                "are joined",
              join_tolerance_, 0.01);
        o.add("arc-step", "largest angle (degrees) of one segment when E3 circles and E4 arcs are densified "
                          "to lines",
              arc_step_, 5.0);
        o.add("outside-tolerance", "distance (m) a vertex may lie outside its sheet before the sheet is refused "
                                   "as corrupt",
              outside_tolerance_, 1.0);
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
        if (zone_ < 0 || zone_ > 19)
            throw cmd::OptionError("dmd: option zone: " + std::to_string(zone_) + " is not a zone 1-19 (or 0)");
        if (!(join_tolerance_ > 0))
            throw cmd::OptionError("dmd: option join-tolerance: must be > 0 m");
        if (!(outside_tolerance_ >= 0))
            throw cmd::OptionError("dmd: option outside-tolerance: must be >= 0 m");
        if (!(arc_step_ > 0 && arc_step_ <= 90))
            throw cmd::OptionError("dmd: option arc-step: must be in (0, 90] degrees");
        mo.ignore_contour_z = ignore_contour_z_;
        mo.join_tolerance = join_tolerance_;
        mo.arc_step_deg = arc_step_;
        mo.zone = zone_;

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

        // Issue 4 hook: contour elevation inference (SPEC 6) and the grids
        // (SPEC 7) take the finished Dataset `ds` here, before provenance and
        // report are filled in below.

        std::ostringstream optline;
        optline << "ignore-contour-z=" << (ignore_contour_z_ ? "true" : "false") << "; datum=" << datum_
                << "; zone=" << zone_ << "; join-tolerance=" << join_tolerance_ << "; arc-step=" << arc_step_
                << "; outside-tolerance=" << outside_tolerance_;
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
        return ds;
    }

    bool ignore_contour_z_ = false;
    std::string datum_;
    int zone_ = 0;
    double join_tolerance_ = 0.01;
    double arc_step_ = 5.0;
    double outside_tolerance_ = 1.0;
};

}  // namespace

CMD_PLUGIN(DmdReader, cmd::PluginKind::Reader, "dmd", "1.0",
           "DM sheets (数値地形図データ, 84-byte Shift_JIS records) into CMD layers: contours, elevation_points, "
           "buildings, annotations, code_NNNN",
           {".dm", ".DM"})
