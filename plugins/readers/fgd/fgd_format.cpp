// JPGIS GML of the GSI Fundamental Geospatial Data, streamed with
// cmd::XmlStream (libxml2): constant memory per feature, one line per problem.
#include "fgd_format.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

#include "cmdhub/error.hpp"
#include "cmdhub/xml_stream.hpp"

namespace cmd::fgd {

namespace {

constexpr std::string_view kFgdNs = "http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema";
constexpr std::string_view kGmlNs = "http://www.opengis.net/gml/3.2";

constexpr std::pair<std::string_view, PointType> kTypes[] = {
    {"地表面", PointType::Ground},      {"表層面", PointType::Surface},   {"海水面", PointType::Sea},
    {"内水面", PointType::InlandWater}, {"データなし", PointType::NoData}, {"その他", PointType::Other},
    {"海水底面", PointType::SeaBed},    {"内水底面", PointType::InlandBed},
};

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
        s.remove_suffix(1);
    return s;
}

bool parse_double(std::string_view s, double& v) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

// Whitespace-separated numbers.
template <class F>
bool for_each_number(std::string_view s, F&& f) {
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
        if (i >= s.size()) break;
        std::size_t j = i;
        while (j < s.size() && !(s[j] == ' ' || s[j] == '\t' || s[j] == '\n' || s[j] == '\r')) ++j;
        double v;
        if (!parse_double(s.substr(i, j - i), v)) return false;
        f(v);
        i = j;
    }
    return true;
}

std::vector<double> numbers(const XmlStream& x, std::string_view text, std::string_view what, std::size_t expect,
                            int line) {
    std::vector<double> v;
    if (!for_each_number(text, [&](double d) { v.push_back(d); }))
        x.fail_at(line, std::string(what) + ": not a list of numbers: '" + std::string(trim(text).substr(0, 60)) + "'");
    if (expect && v.size() != expect)
        x.fail_at(line, std::string(what) + ": expected " + std::to_string(expect) + " numbers, found " +
                            std::to_string(v.size()));
    return v;
}

struct Parser {
    Parser(XmlStream& x_, File& out_) : x(x_), out(out_) {}
    XmlStream& x;
    File& out;
    std::vector<std::string> stack;  // local names of the open elements
    std::string text;                // characters of the innermost open element
    // The feature or DEM being read (the child elements of the root).
    DemTile dem;
    bool in_dem = false;
    std::string tuple_text;
    int tuple_line = 0;
    bool have_env = false, have_high = false, have_tuples = false, have_low = false;
    std::string order = "+x-y";
    Feature feat;
    bool in_feat = false, ring_hole = false, ring_open = false, curve_part = false;
    std::size_t skip_depth = 0;  // >0: inside an element we do not read

    std::string_view parent(std::size_t up = 1) const {
        return stack.size() > up ? std::string_view(stack[stack.size() - 1 - up]) : std::string_view();
    }

    void characters(std::string_view t) { if (!skip_depth) text.append(t); }

    void start() {
        const std::string_view name = x.local_name();
        if (stack.empty()) {
            if (name != "Dataset" || x.ns() != kFgdNs)
                x.fail("not GSI Fundamental Geospatial Data: the root element is {" + std::string(x.ns()) + "}" +
                       std::string(name) + ", not {" + std::string(kFgdNs) + "}Dataset");
        }
        stack.emplace_back(name);
        text.clear();
        if (skip_depth) return;
        if (stack.size() == 2) {  // a child of Dataset: a feature
            if (x.ns() != kFgdNs && x.ns() != kGmlNs)
                x.fail("element {" + std::string(x.ns()) + "}" + std::string(name) + " in a Dataset of the FGD namespace");
            if (name == "DEM") {
                in_dem = true;
                dem = DemTile{};
                dem.gml_id = x.attribute("id");
                dem.line = x.line();
                have_env = have_high = have_low = have_tuples = false;
                order = "+x-y";
                tuple_text.clear();
            } else if (name == "BldA" || name == "Cstline") {
                in_feat = true;
                feat = Feature{};
                feat.element = std::string(name);
                feat.gml_id = x.attribute("id");
                feat.line = x.line();
                ring_open = curve_part = ring_hole = false;
            } else if (x.ns() == kFgdNs) {
                ++out.skipped[std::string(name)];
                skip_depth = stack.size();
            }
            return;
        }
        if (in_dem) {
            if (name == "Envelope") dem.srs = x.attribute("srsName");
            else if (name == "sequenceRule") order = x.attribute("order");
            else if (name == "tupleList") tuple_line = x.line();
        } else if (in_feat) {
            if ((name == "Surface" || name == "Curve" || name == "Polygon" || name == "LineString") && feat.srs.empty())
                feat.srs = x.attribute("srsName");
            if (name == "exterior" || name == "interior") ring_hole = name == "interior";
            if (name == "Ring" || name == "LinearRing") {
                feat.rings.emplace_back();
                feat.hole.push_back(ring_hole);
                ring_open = true;
            } else if ((name == "Curve" || name == "LineString") && !ring_open) {
                feat.rings.emplace_back();  // a line: one part per curve, its segments joined
                feat.hole.push_back(false);
                ring_open = curve_part = true;
            }
        }
    }

    void end() {
        const std::string name = stack.back();
        const std::string_view par = parent();
        if (skip_depth) {
            if (stack.size() == skip_depth) skip_depth = 0;
            stack.pop_back();
            text.clear();
            return;
        }
        const int line = x.line();
        if (in_dem) {
            if (name == "type" && par == "DEM") dem.type = std::string(trim(text));
            else if (name == "mesh" && par == "DEM") dem.mesh = std::string(trim(text));
            else if (name == "lowerCorner" || name == "upperCorner") {
                const auto v = numbers(x, text, "gml:" + name, 2, line);
                (name == "lowerCorner" ? dem.lat0 : dem.lat1) = v[0];
                (name == "lowerCorner" ? dem.lon0 : dem.lon1) = v[1];
                have_env = have_env || name == "upperCorner";
            } else if (name == "low" && par == "GridEnvelope") {
                const auto v = numbers(x, text, "gml:low", 2, line);
                if (v[0] != 0 || v[1] != 0) x.fail_at(line, "gml:low of the grid envelope is not '0 0'");
                have_low = true;
            } else if (name == "high" && par == "GridEnvelope") {
                const auto v = numbers(x, text, "gml:high", 2, line);
                if (!(v[0] >= 0 && v[1] >= 0 && v[0] < 100000 && v[1] < 100000 && v[0] == std::floor(v[0]) &&
                      v[1] == std::floor(v[1])))
                    x.fail_at(line, "gml:high of the grid envelope is not two whole numbers 0-99999");
                dem.nx = std::size_t(v[0]) + 1;
                dem.ny = std::size_t(v[1]) + 1;
                have_high = true;
            } else if (name == "tupleList") {
                tuple_text = std::move(text);
                have_tuples = true;
            } else if (name == "startPoint") {
                const auto v = numbers(x, text, "gml:startPoint", 2, line);
                if (!(v[0] >= 0 && v[1] >= 0 && v[0] == std::floor(v[0]) && v[1] == std::floor(v[1])))
                    x.fail_at(line, "gml:startPoint is not two whole numbers >= 0");
                dem.start_x = std::size_t(std::min(v[0], 1e9));
                dem.start_y = std::size_t(std::min(v[1], 1e9));
            } else if (name == "DEM") {
                finish_dem();
                in_dem = false;
            }
        } else if (in_feat) {
            if (par == feat.element) {
                if (name == "fid") feat.fid = std::string(trim(text));
                else if (name == "type") feat.type = std::string(trim(text));
                else if (name == "name") feat.name = std::string(trim(text));
                else if (name == "orgGILvl") {
                    double v;
                    if (parse_double(text, v) && v >= 0 && v < 1e9) feat.org_gi_level = int(v);
                }
            }
            if (name == "timePosition" && par == "devDate") feat.dev_date = std::string(trim(text));
            if (name == "posList") add_coordinates(line);
            if (name == "Ring" || name == "LinearRing") ring_open = false;
            if ((name == "Curve" || name == "LineString") && curve_part) ring_open = curve_part = false;
            if (name == feat.element && stack.size() == 2) {
                finish_feature();
                in_feat = false;
            }
        }
        stack.pop_back();
        text.clear();
    }

    void add_coordinates(int line) {
        std::vector<double> v = numbers(x, text, "gml:posList", 0, line);
        if (v.size() % 2)
            x.fail_at(line, feat.element + " " + feat.fid + ": gml:posList has an odd number (" +
                                std::to_string(v.size()) + ") of coordinates; expected latitude longitude pairs");
        if (!ring_open) {  // a curve outside any ring: one part of a line
            feat.rings.emplace_back();
            feat.hole.push_back(false);
        }
        auto& r = feat.rings.back();
        for (std::size_t k = 0; k + 1 < v.size(); k += 2) {
            const double lat = v[k], lon = v[k + 1];
            if (!(lat >= -90 && lat <= 90 && lon >= -180 && lon <= 360))
                x.fail_at(line, feat.element + " " + feat.fid + ": coordinate " + std::to_string(k / 2 + 1) +
                                    " is not latitude longitude in degrees");
            // Consecutive curve members share their end point.
            if (!r.empty() && r.back().first == lat && r.back().second == lon) continue;
            r.emplace_back(lat, lon);
        }
    }

    void finish_feature() {
        const std::string id = feat.element + " " + (feat.fid.empty() ? feat.gml_id : feat.fid);
        std::size_t points = 0;
        for (const auto& r : feat.rings) points += r.size();
        if (points == 0) x.fail_at(feat.line, id + ": no coordinates (no gml:posList)");
        if (feat.element == "BldA")
            for (std::size_t k = 0; k < feat.rings.size(); ++k)
                if (feat.rings[k].size() < 3)
                    x.fail_at(feat.line, id + ": ring " + std::to_string(k + 1) + " has " +
                                             std::to_string(feat.rings[k].size()) + " points; a polygon needs 3");
        if (feat.element == "BldA" && (feat.hole.empty() || feat.hole[0]))
            x.fail_at(feat.line, id + ": no exterior ring");
        out.features.push_back(std::move(feat));
    }

    void finish_dem() {
        const std::string id = "DEM " + (dem.mesh.empty() ? dem.gml_id : dem.mesh);
        if (!have_env) x.fail_at(dem.line, id + ": no gml:Envelope with lowerCorner and upperCorner");
        if (!have_high) x.fail_at(dem.line, id + ": no gml:GridEnvelope high (the grid size)");
        if (!have_tuples) x.fail_at(dem.line, id + ": no gml:tupleList (the elevations)");
        (void)have_low;
        if (!(dem.lat1 > dem.lat0 && dem.lon1 > dem.lon0 && dem.lat0 >= -90 && dem.lat1 <= 90 && dem.lon0 >= -180 &&
              dem.lon1 <= 360))
            x.fail_at(dem.line, id + ": the envelope (" + std::to_string(dem.lat0) + " " + std::to_string(dem.lon0) +
                                    ") - (" + std::to_string(dem.lat1) + " " + std::to_string(dem.lon1) +
                                    ") is not a south-west and north-east corner in latitude longitude");
        if (order != "+x-y")
            x.fail_at(dem.line, id + ": gml:sequenceRule order '" + order + "' is not supported (GSI DEMs use +x-y)");
        if (dem.nx * dem.ny > 50'000'000) x.fail_at(dem.line, id + ": the grid is too large");
        if (dem.start_y > dem.ny || (dem.start_y == dem.ny && dem.start_x > 0) || dem.start_x >= dem.nx)
            x.fail_at(dem.line, id + ": gml:startPoint " + std::to_string(dem.start_x) + " " +
                                    std::to_string(dem.start_y) + " lies outside the " + std::to_string(dem.nx) +
                                    " x " + std::to_string(dem.ny) + " grid");
        const std::size_t n = dem.nx * dem.ny;
        dem.z.assign(n, kNoValue);
        dem.type_of.assign(n, PointType::NoData);
        std::size_t pos = dem.start_y * dem.nx + dem.start_x;
        std::string_view t = tuple_text;
        int line = tuple_line;
        std::size_t i = 0;
        while (i < t.size()) {
            std::size_t e = t.find('\n', i);
            if (e == std::string_view::npos) e = t.size();
            const std::string_view raw = trim(t.substr(i, e - i));
            if (!raw.empty()) {
                const std::size_t comma = raw.find(',');
                const auto bad = [&](const std::string& what) {
                    x.fail_at(line, id + ": tuple " + std::to_string(dem.tuples + 1) + " '" +
                                        std::string(raw.substr(0, 40)) + "': " + what);
                };
                if (comma == std::string_view::npos) bad("expected 'type,value'");
                const std::string_view tn = trim(raw.substr(0, comma));
                int k = -1;
                for (int q = 0; q < kPointTypes; ++q)
                    if (kTypes[q].first == tn) k = q;
                if (k < 0) bad("unknown point type '" + std::string(tn) + "'");
                double v;
                if (!parse_double(raw.substr(comma + 1), v)) bad("the elevation is not a number");
                if (pos >= n)
                    bad("more tuples than the " + std::to_string(dem.nx) + " x " + std::to_string(dem.ny) +
                        " grid after gml:startPoint holds");
                dem.type_of[pos] = kTypes[k].second;
                dem.z[pos] = static_cast<float>(v);
                ++pos;
                ++dem.tuples;
            }
            ++line;
            i = e + 1;
        }
        tuple_text.clear();
        tuple_text.shrink_to_fit();
        out.dems.push_back(std::move(dem));
    }
};

File run(XmlStream x, const std::string& path) {
    File out;
    out.path = path;
    out.encoding = x.encoding();
    Parser p(x, out);
    const bool any = stream_document(x, p);
    if (!any) throw InputError(path + ": no XML element");
    return out;
}

}  // namespace

const char* point_type_name(PointType t) {
    for (const auto& [n, k] : kTypes)
        if (k == t) return n.data();
    return "?";
}

std::string nothing_to_read(const File& f) {
    if (!(f.dems.empty() && f.features.empty())) return {};
    std::string others;
    for (const auto& [k, n] : f.skipped) others += (others.empty() ? "" : ", ") + k + " (" + std::to_string(n) + ")";
    return f.path + ": no DEM, BldA or Cstline element" + (others.empty() ? "" : "; it has " + others) + " (the fgd reader takes DEMs, building outlines and coastlines)";
}

File parse_file(const std::string& path) { return run(XmlStream::open_file(path), path); }
File parse(std::string_view bytes, const std::string& name) { return run(XmlStream::open_memory(bytes, name), name); }

SrsInfo srs_info(const std::string& srs, const std::string& where) {
    std::string s;
    for (char c : srs) s += char(std::tolower(static_cast<unsigned char>(c)));
    if (s == "fguuid:jgd2011.bl") return {6668, ""};
    if (s == "fguuid:jgd2024.bl")
        return {6668, "labelled JGD2024 (" + srs +
                          "): its horizontal coordinates are JGD2011's (only heights were revised in 2025), read as "
                          "EPSG:6668"};
    if (s == "fguuid:jgd2000.bl") return {4612, ""};
    throw InputError(where + ": unknown srsName '" + srs +
                     "' (the fgd reader knows fguuid:jgd2011.bl, fguuid:jgd2024.bl and fguuid:jgd2000.bl)");
}

}  // namespace cmd::fgd
