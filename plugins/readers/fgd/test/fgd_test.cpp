// Tests of the fgd reader (issue 18, item 6) on the real GSI files of
// test/data (SOURCE.md). Expected values come from the files themselves,
// read here by a few lines of string handling independent of the reader,
// and positions from GDAL's gdaltransform (PROJ), not from cmdhub's code.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>

#include "../../../../core/test/test_util.hpp"
#include "../../../../core/test/tool_test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "fgd_dataset.hpp"
#include "fgd_format.hpp"

namespace fs = std::filesystem;
using cmd::test::gdal_transform;
using cmd::test::sh;
using cmd::test::slurp;
namespace es = cmd::elevation_source;

namespace {

fs::path data_dir() { return fs::path(std::getenv("CMDHUB_SOURCE_DIR")) / "plugins/readers/fgd/test/data"; }
const std::string kDem = "FG-GML-5238-74-00-DEM5A-20161001.xml";

// The DEM file as it is: envelope, grid size, start point and the tuples in
// file order (type, value text).
struct RawDem {
    double lat0, lon0, lat1, lon1;
    int nx, ny, sx, sy;
    std::vector<std::pair<std::string, std::string>> tuples;
};
RawDem raw_dem(const std::string& text) {
    RawDem r{};
    std::smatch m;
    auto num2 = [&](const char* tag, double& a, double& b) {
        std::regex re(std::string("<gml:") + tag + ">\\s*([-0-9.]+)\\s+([-0-9.]+)\\s*</gml:" + tag + ">");
        if (!std::regex_search(text, m, re)) throw std::runtime_error(tag);
        a = std::stod(m[1]);
        b = std::stod(m[2]);
    };
    num2("lowerCorner", r.lat0, r.lon0);
    num2("upperCorner", r.lat1, r.lon1);
    double hx, hy, sx, sy;
    num2("high", hx, hy);
    num2("startPoint", sx, sy);
    r.nx = int(hx) + 1, r.ny = int(hy) + 1, r.sx = int(sx), r.sy = int(sy);
    const auto a = text.find("<gml:tupleList>") + 15, b = text.find("</gml:tupleList>");
    std::istringstream in(text.substr(a, b - a));
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const auto c = line.find(',');
        r.tuples.emplace_back(line.substr(0, c), line.substr(c + 1));
    }
    return r;
}

// Value and code of the point at (col, row from the north) by the rules of
// the README: the tuples fill the grid from startPoint, row by row from the
// north-west; -9999 and missing points are no data; 内水面 without a value too.
struct Expect {
    bool data = false;
    float z = 0;
    int code = 0;
};
Expect expected_point(const RawDem& r, int col, int row) {
    const long k = long(row) * r.nx + col - (long(r.sy) * r.nx + r.sx);
    if (k < 0 || k >= long(r.tuples.size())) return {};
    const auto& [type, value] = r.tuples[std::size_t(k)];
    const float v = std::stof(value);
    if (v == -9999.0f) return type == "海水面" ? Expect{true, 0.0f, 3} : Expect{};
    if (type == "地表面" || type == "表層面") return {true, v, 1};
    if (type == "海水面" || type == "内水面") return {true, v, 3};
    return {};
}

cmd::Dataset read_fgd(const std::vector<fs::path>& files, const std::vector<std::pair<std::string, std::string>>& opts,
                   nlohmann::json* report = nullptr) {
    return cmd::test::read_with("fgd", files, opts, report);
}

std::string parse_error(const std::string& bytes, const std::string& name = "bad.xml") {
    try {
        return cmd::fgd::nothing_to_read(cmd::fgd::parse(bytes, name));  // what the reader says of a file alone
    } catch (const cmd::InputError& e) {
        return e.what();
    }
    return {};
}

// Every <tag>...</tag> removed (std::regex overflows the stack on a 600 kB match).
std::string erase_elements(std::string s, const std::string& tag) {
    for (std::size_t a; (a = s.find("<" + tag + ">")) != std::string::npos;) {
        const std::size_t b = s.find("</" + tag + ">", a);
        s.erase(a, b + tag.size() + 3 - a);
    }
    return s;
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
    const auto p = s.find(a);
    if (p == std::string::npos) throw std::runtime_error("no '" + a + "'");
    return s.replace(p, a.size(), b);
}

}  // namespace

// ---------------------------------------------------------------------------
// The DEM tile as parsed: every value and no-data point where the file puts it.

TEST(FgdDem, EveryPointOfTheTileWhereTheFilePutsIt) {
    const std::string text = slurp(data_dir() / kDem);
    const RawDem raw = raw_dem(text);
    ASSERT_EQ(raw.nx, 225);
    ASSERT_EQ(raw.ny, 150);
    ASSERT_EQ(raw.tuples.size(), 33750u);
    const auto f = cmd::fgd::parse_file((data_dir() / kDem).string());
    ASSERT_EQ(f.dems.size(), 1u);
    const auto& t = f.dems[0];
    EXPECT_EQ(t.mesh, "52387400");
    EXPECT_EQ(t.type, "5mメッシュ（標高）");
    EXPECT_EQ(t.srs, "fguuid:jgd2011.bl");
    EXPECT_EQ(t.lat0, 35.25);
    EXPECT_EQ(t.lon0, 138.5);
    EXPECT_EQ(t.lat1, 35.258333333);
    EXPECT_EQ(t.lon1, 138.5125);
    EXPECT_EQ(t.nx, 225u);
    EXPECT_EQ(t.ny, 150u);
    EXPECT_EQ(t.tuples, 33750u);
    std::size_t nodata = 0;
    for (int row = 0; row < 150; ++row)
        for (int col = 0; col < 225; ++col) {
            const auto& [type, value] = raw.tuples[std::size_t(row * 225 + col)];
            const std::size_t k = std::size_t(row) * 225 + std::size_t(col);
            ASSERT_EQ(t.z[k], std::stof(value)) << row << "," << col;
            ASSERT_EQ(cmd::fgd::point_type_name(t.type_of[k]), type);
            if (value.rfind("-9999", 0) == 0) {
                ++nodata;
                EXPECT_TRUE(cmd::fgd::is_no_value(t.z[k]));
                EXPECT_EQ(type, "内水面");
            }
        }
    EXPECT_EQ(nodata, 302u);  // every 内水面 point of this tile is -9999
    // The first and last tuples of the file (north-west and south-east corners).
    EXPECT_FLOAT_EQ(t.z.front(), 145.30f);
    EXPECT_FLOAT_EQ(t.z.back(), 261.59f);
}

TEST(FgdDem, StartPointAndShortListLeaveNoData) {
    std::string text = slurp(data_dir() / kDem);
    const RawDem raw = raw_dem(text);
    // Drop the first 230 tuples and start at (5, 1); drop the last 40 too.
    const auto a = text.find("<gml:tupleList>") + 15;
    std::size_t cut = text.find('\n', a);  // the end of the tag's line
    for (int k = 0; k < 230; ++k) cut = text.find('\n', cut + 1);
    std::string body = text.substr(0, a) + text.substr(cut);
    body = replace(body, "<gml:startPoint>0 0</gml:startPoint>", "<gml:startPoint>5 1</gml:startPoint>");
    std::size_t end = body.find("</gml:tupleList>");
    std::size_t back = end;
    for (int k = 0; k < 41; ++k) back = body.rfind('\n', back - 1);
    body = body.substr(0, back + 1) + body.substr(end);
    const RawDem mod = raw_dem(body);
    ASSERT_EQ(mod.tuples.size(), 33750u - 230 - 40);
    const auto f = cmd::fgd::parse(body, "start.xml");
    const auto& t = f.dems[0];
    for (int row = 0; row < 150; ++row)
        for (int col = 0; col < 225; ++col) {
            const Expect e = expected_point(mod, col, row);
            const std::size_t k = std::size_t(row) * 225 + std::size_t(col);
            const auto [c, z] = cmd::fgd::classify(t.type_of[k], t.z[k], 0);
            ASSERT_EQ(c, e.code) << row << "," << col;
            if (e.data) ASSERT_EQ(z, e.z);
        }
    // Point 230 of the file is now the first, at (5, 1).
    EXPECT_EQ(t.z[1 * 225 + 5], std::stof(raw.tuples[230].second));
    EXPECT_EQ(t.type_of[0], cmd::fgd::PointType::NoData);
    EXPECT_EQ(t.type_of.back(), cmd::fgd::PointType::NoData);
}

// ---------------------------------------------------------------------------
// The grid in a plane-rectangular CRS, checked cell by cell against
// gdaltransform and the file.

namespace {

struct GridCheck {
    cmd::GridLayer elev, code;
    std::vector<std::pair<double, double>> lonlat;  // of each cell centre, by gdaltransform
};

GridCheck grid_of(const std::vector<fs::path>& files, const std::string& resampling, cmd::TempDir& t,
                  const std::string& extent = "") {
    std::vector<std::pair<std::string, std::string>> o{{"crs", "EPSG:6676"}, {"resampling", resampling}};
    if (!extent.empty()) o.emplace_back("extent", extent);
    cmd::Dataset ds = read_fgd(files, o);
    GridCheck g{ds.grids.at("elevation"), ds.grids.at(es::kLayer), {}};
    std::vector<std::pair<double, double>> centres;
    for (std::size_t j = 0; j < g.elev.spec.ny; ++j)
        for (std::size_t i = 0; i < g.elev.spec.nx; ++i) centres.emplace_back(g.elev.spec.xc(i), g.elev.spec.yc(j));
    g.lonlat = gdal_transform(centres, "EPSG:6676", "EPSG:6668", t.path());
    return g;
}

}  // namespace

TEST(FgdGrid, CornersWhereTheEnvelopeSays) {
    cmd::TempDir t;
    const RawDem raw = raw_dem(slurp(data_dir() / kDem));
    // The envelope's edges, 101 points each, in zone VIII (whose meridian is the tile's west
    // edge) and zone IX (1.3 degrees east: the tile turns by 0.77 degrees), by gdaltransform.
    for (const auto& [crs, epsg] : {std::pair<std::string, int>{"EPSG:6676", 6676}, {"EPSG:6677", 6677}}) {
        std::vector<std::pair<double, double>> pts;
        for (int s = 0; s <= 100; ++s) pts.emplace_back(raw.lon0, raw.lat0 + (raw.lat1 - raw.lat0) * s / 100);  // west
        for (int s = 0; s <= 100; ++s) pts.emplace_back(raw.lon1, raw.lat0 + (raw.lat1 - raw.lat0) * s / 100);  // east
        for (int s = 0; s <= 100; ++s) pts.emplace_back(raw.lon0 + (raw.lon1 - raw.lon0) * s / 100, raw.lat0);  // south
        for (int s = 0; s <= 100; ++s) pts.emplace_back(raw.lon0 + (raw.lon1 - raw.lon0) * s / 100, raw.lat1);  // north
        const auto xy = gdal_transform(pts, "EPSG:6668", crs, t.path());
        double in[4] = {-1e18, 1e18, -1e18, 1e18}, box[4] = {1e18, -1e18, 1e18, -1e18};  // x0 x1 y0 y1
        for (std::size_t q = 0; q < xy.size(); ++q) {
            const auto [x, y] = xy[q];
            box[0] = std::min(box[0], x), box[1] = std::max(box[1], x), box[2] = std::min(box[2], y), box[3] = std::max(box[3], y);
            if (q / 101 == 0) in[0] = std::max(in[0], x);
            if (q / 101 == 1) in[1] = std::min(in[1], x);
            if (q / 101 == 2) in[2] = std::max(in[2], y);
            if (q / 101 == 3) in[3] = std::min(in[3], y);
        }
        if (epsg == 6676) {
            EXPECT_NEAR(box[0], 0.0, 1e-6);  // the west edge is zone VIII's meridian, 138 30' E
        }
        // Default: whole 5 m cells, on multiples of 5 m, inside the tile; `box`: around it.
        const auto s = read_fgd({data_dir() / kDem}, {{"crs", crs}}).grids.at("elevation").spec;
        EXPECT_EQ(s.dx, 5.0);
        EXPECT_EQ(s.x0, std::ceil(in[0] / 5) * 5) << crs;
        EXPECT_EQ(s.x1(), std::floor(in[1] / 5) * 5) << crs;
        EXPECT_EQ(s.y0, std::ceil(in[2] / 5) * 5) << crs;
        EXPECT_EQ(s.y1(), std::floor(in[3] / 5) * 5) << crs;
        const auto b = read_fgd({data_dir() / kDem}, {{"crs", crs}, {"extent", "box"}}).grids.at("elevation").spec;
        EXPECT_EQ(b.x0, std::floor(box[0] / 5) * 5) << crs;
        EXPECT_EQ(b.x1(), std::ceil(box[1] / 5) * 5) << crs;
        EXPECT_EQ(b.y0, std::floor(box[2] / 5) * 5) << crs;
        EXPECT_EQ(b.y1(), std::ceil(box[3] / 5) * 5) << crs;
        if (epsg == 6676) {
            EXPECT_EQ(s.nx, 227u);
            EXPECT_EQ(s.ny, 184u);
        } else {
            EXPECT_LT(s.size(), b.size());  // turned: the box holds more, part of it outside the tile
        }
    }
}

TEST(FgdGrid, NearestEveryCellIsThePointWhoseCellHoldsItsCentre) {
    cmd::TempDir t;
    const RawDem raw = raw_dem(slurp(data_dir() / kDem));
    const GridCheck g = grid_of({data_dir() / kDem}, "nearest", t);
    const double dlat = (raw.lat1 - raw.lat0) / raw.ny, dlon = (raw.lon1 - raw.lon0) / raw.nx;
    std::size_t k = 0, data = 0, nodata = 0;
    for (std::size_t j = 0; j < g.elev.spec.ny; ++j)
        for (std::size_t i = 0; i < g.elev.spec.nx; ++i, ++k) {
            const auto [lon, lat] = g.lonlat[k];
            const int col = int(std::floor((lon - raw.lon0) / dlon)), row = int(std::floor((raw.lat1 - lat) / dlat));
            Expect e;
            if (col >= 0 && row >= 0 && col < raw.nx && row < raw.ny) e = expected_point(raw, col, row);
            ASSERT_EQ(int(g.code.at(i, j)), e.code) << i << "," << j;
            if (e.data) {
                ASSERT_EQ(g.elev.at(i, j), e.z) << i << "," << j;
                ++data;
            } else {
                ASSERT_TRUE(g.elev.is_nodata(g.elev.at(i, j)));
                ++nodata;
            }
        }
    EXPECT_EQ(data + nodata, 227u * 184u);
    EXPECT_GT(nodata, 300u);  // the -9999 内水面 points, at 5.05 x 6.17 m each, on 5 m cells
}

TEST(FgdGrid, BilinearEveryCellBetweenTheFourPointsAround) {
    cmd::TempDir t;
    const RawDem raw = raw_dem(slurp(data_dir() / kDem));
    const GridCheck g = grid_of({data_dir() / kDem}, "bilinear", t);
    const double dlat = (raw.lat1 - raw.lat0) / raw.ny, dlon = (raw.lon1 - raw.lon0) / raw.nx;
    std::size_t k = 0;
    double worst = 0;
    for (std::size_t j = 0; j < g.elev.spec.ny; ++j)
        for (std::size_t i = 0; i < g.elev.spec.nx; ++i, ++k) {
            const auto [lon, lat] = g.lonlat[k];
            const double fx = (lon - raw.lon0) / dlon, fy = (raw.lat1 - lat) / dlat;
            const Expect hold = expected_point(raw, int(std::floor(fx)), int(std::floor(fy)));
            ASSERT_EQ(int(g.code.at(i, j)), hold.code) << i << "," << j;
            if (!hold.data) continue;
            const int c0 = int(std::floor(fx - 0.5)), r0 = int(std::floor(fy - 0.5));
            const double a = fx - 0.5 - c0, b = fy - 0.5 - r0;
            double sw = 0, sv = 0;
            for (int dr = 0; dr < 2; ++dr)
                for (int dc = 0; dc < 2; ++dc) {
                    const int c = c0 + dc, r = r0 + dr;
                    if (c < 0 || r < 0 || c >= raw.nx || r >= raw.ny) continue;
                    const Expect e = expected_point(raw, c, r);
                    const double w = (dc ? a : 1 - a) * (dr ? b : 1 - b);
                    if (!e.data || w <= 0) continue;
                    sw += w;
                    sv += w * e.z;
                }
            const double want = sv / sw;
            worst = std::max(worst, std::abs(g.elev.at(i, j) - want));
            ASSERT_NEAR(g.elev.at(i, j), want, 2e-3) << i << "," << j;  // float32 of ~300 m: 3e-5 m
        }
    EXPECT_LT(worst, 1e-3);
}

TEST(FgdGrid, TwoHalvesMosaicIntoTheSameGrid) {
    cmd::TempDir t;
    const std::string text = slurp(data_dir() / kDem);
    const RawDem raw = raw_dem(text);
    // North half: rows 0-74, south half: rows 75-149, each its own mesh file.
    const double latmid = raw.lat0 + 75 * (raw.lat1 - raw.lat0) / 150;
    const auto half = [&](int r0, double lat0, double lat1, const std::string& name) {
        char up[128], low[128];
        std::snprintf(low, sizeof low, "<gml:lowerCorner>%.12f 138.5</gml:lowerCorner>", lat0);
        std::string s = replace(text, "<gml:lowerCorner>35.25 138.5</gml:lowerCorner>", low);
        std::snprintf(up, sizeof up, "<gml:upperCorner>%.12f 138.5125</gml:upperCorner>", lat1);
        s = replace(s, "<gml:upperCorner>35.258333333 138.5125</gml:upperCorner>", up);
        s = replace(s, "<gml:high>224 149</gml:high>", "<gml:high>224 74</gml:high>");
        std::string tuples = "\n";
        for (int k = r0 * 225; k < (r0 + 75) * 225; ++k)
            tuples += raw.tuples[std::size_t(k)].first + "," + raw.tuples[std::size_t(k)].second + "\r\n";
        const auto a = s.find("<gml:tupleList>") + 15, b = s.find("</gml:tupleList>");
        s = s.substr(0, a) + tuples + s.substr(b);
        std::ofstream(t / name, std::ios::binary) << s;
        return t / name;
    };
    const fs::path north = half(0, latmid, raw.lat1, "north.xml"), south = half(75, raw.lat0, latmid, "south.xml");
    const GridCheck whole = grid_of({data_dir() / kDem}, "bilinear", t);
    const auto& s = whole.elev.spec;
    const std::string ext = std::to_string(s.x0) + "," + std::to_string(s.y0) + "," + std::to_string(s.x1()) + "," +
                            std::to_string(s.y1());
    cmd::Dataset ds = read_fgd({south, north}, {{"crs", "EPSG:6676"}, {"extent", ext}});
    ASSERT_EQ(ds.grids.at("elevation").spec, s);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        const float a = whole.elev.values[k], b = ds.grids.at("elevation").values[k];
        if (!(a == b || std::abs(a - b) < 1e-3)) ++differ;
        EXPECT_EQ(whole.code.values[k], ds.grids.at(es::kLayer).values[k]);
    }
    EXPECT_EQ(differ, 0u);
}

TEST(FgdGrid, ShiftJisAndJgd2024LabelReadAlike) {
    cmd::TempDir t;
    const std::string utf8 = slurp(data_dir() / kDem);
    // Shift_JIS, declared and undeclared (iconv, the tool).
    std::ofstream(t / "u.xml", std::ios::binary) << replace(utf8, "encoding=\"UTF-8\"", "encoding=\"Shift_JIS\"");
    ASSERT_EQ(sh("iconv -f UTF-8 -t SHIFT_JIS " + (t / "u.xml").string() + " -o " + (t / "sjis.xml").string(), t.path()).code, 0);
    std::ofstream(t / "u2.xml", std::ios::binary) << replace(utf8, " encoding=\"UTF-8\"", "");
    ASSERT_EQ(sh("iconv -f UTF-8 -t SHIFT_JIS " + (t / "u2.xml").string() + " -o " + (t / "sjis2.xml").string(), t.path()).code, 0);
    ASSERT_NE(slurp(t / "sjis.xml"), slurp(t / "u.xml"));  // the bytes differ
    std::ofstream(t / "jgd2024.xml", std::ios::binary) << replace(utf8, "fguuid:jgd2011.bl", "fguuid:jgd2024.bl");
    const cmd::Dataset ref = read_fgd({data_dir() / kDem}, {{"crs", "6676"}});
    for (const char* name : {"sjis.xml", "sjis2.xml", "jgd2024.xml"}) {
        nlohmann::json rep;
        const cmd::Dataset d = read_fgd({t / name}, {{"crs", "6676"}}, &rep);
        EXPECT_EQ(d.grids.at("elevation").values, ref.grids.at("elevation").values) << name;
        EXPECT_EQ(d.grids.at(es::kLayer).values, ref.grids.at(es::kLayer).values) << name;
        if (std::string(name) == "jgd2024.xml") {
            ASSERT_EQ(rep["fgd"]["notes"].size(), 1u);
            EXPECT_NE(rep["fgd"]["notes"][0].get<std::string>().find("labelled JGD2024"), std::string::npos);
        } else {
            EXPECT_EQ(cmd::fgd::parse_file((t / name).string()).encoding, "CP932") << name;
        }
    }
}

// ---------------------------------------------------------------------------
// Building outlines.

TEST(FgdBuildings, OutlinesProjectedWithTheirTypes) {
    cmd::TempDir t;
    const std::string text = slurp(data_dir() / "BldA.xml");
    // The file's rings, by regex, through gdaltransform.
    std::regex pl("<gml:posList>([^<]*)</gml:posList>");
    std::vector<std::vector<std::pair<double, double>>> rings;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), pl); it != std::sregex_iterator(); ++it) {
        std::istringstream in((*it)[1].str());
        std::vector<std::pair<double, double>> lonlat;
        double lat, lon;
        while (in >> lat >> lon) lonlat.emplace_back(lon, lat);
        rings.push_back(gdal_transform(lonlat, "EPSG:6668", "EPSG:6677", t.path()));
    }
    ASSERT_EQ(rings.size(), 3u);
    const cmd::Dataset ds = read_fgd({data_dir() / "BldA.xml"}, {{"crs", "EPSG:6677"}});
    EXPECT_FALSE(ds.grids.count("elevation"));  // outlines only: no grid
    const auto& L = ds.shapes.at("buildings");
    ASSERT_EQ(L.features.size(), 3u);
    const char* types[] = {"solid", "ordinary", "ordinary"};
    for (std::size_t b = 0; b < 3; ++b) {
        const auto& f = L.features[b];
        EXPECT_EQ(f.get_text("type"), types[b]);
        EXPECT_EQ(f.get_int("building_id"), std::int64_t(b + 1));
        EXPECT_FALSE(f.get_real("height"));
        EXPECT_EQ(f.get_int("org_gi_level"), 2500);
        ASSERT_EQ(f.parts.size(), 1u);
        ASSERT_EQ(f.parts[0].size(), rings[b].size());
        EXPECT_GT(cmd::signed_area(f.parts[0]), 0);  // counter-clockwise
        // The same vertices, in reverse when the file's ring is clockwise.
        const std::size_t n = rings[b].size();
        const bool reversed = std::abs(f.parts[0][1].x - rings[b][1].first) > 1e-3;
        double area = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const auto& p = rings[b][reversed ? n - 1 - k : k];
            EXPECT_NEAR(f.parts[0][k].x, p.first, 1e-6);
            EXPECT_NEAR(f.parts[0][k].y, p.second, 1e-6);
            const auto &u = rings[b][k], &v = rings[b][(k + 1) % n];
            area += u.first * v.second - v.first * u.second;
        }
        EXPECT_NEAR(cmd::signed_area(f.parts[0]), std::abs(area) / 2, 1e-6);
    }
    EXPECT_EQ(L.features[0].get_text("gsi_type"), "堅ろう建物");
    EXPECT_EQ(L.features[0].get_text("fid"), "20161209-50295-12846-s-11705");
    EXPECT_EQ(L.features[0].get_text("dev_date"), "2016-12-10");
    // The second sample: one building.
    EXPECT_EQ(read_fgd({data_dir() / "BldA_source.xml"}, {{"crs", "EPSG:6677"}}).shapes.at("buildings").features.size(), 1u);
}

TEST(FgdBuildings, WithADemTheyAreGriddedFromTheTypeTable) {
    // The outlines lie in Tokyo, the DEM near Fuji: place one outline on the tile.
    cmd::TempDir t;
    std::string b = slurp(data_dir() / "BldA_source.xml");
    b = std::regex_replace(b, std::regex("35\\.695"), "35.255");
    b = std::regex_replace(b, std::regex("139\\.718"), "138.505");
    std::ofstream(t / "moved.xml") << b;
    const cmd::Dataset ds = read_fgd({data_dir() / kDem, t / "moved.xml"}, {{"crs", "EPSG:6676"}, {"type-heights", "ordinary=7.5"}});
    const auto& h = ds.grids.at("building_height");
    EXPECT_EQ(h.spec, ds.grids.at("elevation").spec);
    std::size_t cells = 0;
    for (float v : h.values) {
        if (v > 0) EXPECT_EQ(v, 7.5f);
        cells += v > 0;
    }
    EXPECT_GT(cells, 0u);
    EXPECT_LT(cells, 10u);  // about 11 x 15 m
}

// ---------------------------------------------------------------------------
// Malformed input: one line naming the file and line, no crash.

TEST(FgdMalformed, OneLineEach) {
    const std::string dem = slurp(data_dir() / kDem), bld = slurp(data_dir() / "BldA.xml");
    struct Case {
        std::string bytes, starts, has;
    };
    const std::vector<Case> cases = {
        {dem.substr(0, dem.size() / 2), "bad.xml: line ", "XML error"},
        {bld.substr(0, 2000), "bad.xml: line ", "XML error"},
        {replace(dem, "xmlns=\"http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema\"", "xmlns=\"http://example.org/other\""),
         "bad.xml: line 8: ", "not GSI Fundamental Geospatial Data: the root element is {http://example.org/other}Dataset"},
        {erase_elements(dem, "gml:tupleList"), "bad.xml: line 12: ",
         "DEM 52387400: no gml:tupleList"},
        {erase_elements(dem, "gml:upperCorner"), "bad.xml: line 12: ",
         "no gml:Envelope"},
        {erase_elements(bld, "gml:posList"), "bad.xml: line 10: ",
         "BldA 20161209-50295-12846-s-11705: no coordinates"},
        {replace(dem, "地表面,144.90", "地表面,14x.90"), "bad.xml: line 51: ", "tuple 3 '地表面,14x.90': the elevation is not a number"},
        {replace(dem, "地表面,144.90", "崖,144.90"), "bad.xml: line 51: ", "unknown point type '崖'"},
        {replace(dem, "<gml:high>224 149</gml:high>", "<gml:high>224 148</gml:high>"), "bad.xml: line ", "more tuples than the 225 x 149 grid"},
        {replace(dem, "<gml:startPoint>0 0</gml:startPoint>", "<gml:startPoint>300 0</gml:startPoint>"), "bad.xml: line 12: ",
         "gml:startPoint 300 0 lies outside"},
        {replace(bld, "35.688618 139.708789472\n35.6886725", "35.688618 139.708789472\n35.6886725 139.7"), "bad.xml: line ", "odd number"},
        {replace(dem, "order=\"+x-y\"", "order=\"+y+x\""), "bad.xml: line 12: ", "sequenceRule order '+y+x' is not supported"},
        {"<?xml version=\"1.0\"?><Dataset xmlns=\"http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema\"><RdEdg/></Dataset>",
         "bad.xml: no DEM, BldA or Cstline element; it has RdEdg (1)", ""},
    };
    for (const auto& c : cases) {
        const std::string m = parse_error(c.bytes);
        ASSERT_FALSE(m.empty()) << c.has;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(c.starts, 0), 0u) << m;
        EXPECT_NE(m.find(c.has), std::string::npos) << m;
    }
    // An unknown srsName is found when the data is placed.
    cmd::TempDir t;
    std::ofstream(t / "srs.xml") << replace(dem, "fguuid:jgd2011.bl", "fguuid:tokyo.bl");
    try {
        read_fgd({t / "srs.xml"}, {{"crs", "EPSG:6676"}});
        FAIL();
    } catch (const cmd::Error& e) {
        EXPECT_NE(std::string(e.what()).find("srs.xml: line 12: DEM 52387400: unknown srsName 'fguuid:tokyo.bl'"),
                  std::string::npos)
            << e.what();
    }
}

// ---------------------------------------------------------------------------
// The plugin through cmdconvert.

TEST(FgdCli, ListedWithOptionsAndTheCrsIsRequired) {
    cmd::TempDir t;
    auto l = sh(cmd::test::cmdconvert() + " --list-plugins", t.path());
    ASSERT_EQ(l.code, 0) << l.err;
    EXPECT_TRUE(std::regex_search(l.out, std::regex("reader +fgd +1\\.0 +/.*libcmd_reader_fgd\\.so"))) << l.out;
    auto h = sh(cmd::test::cmdconvert() + " --help-plugin fgd", t.path());
    for (const char* o : {"--fgd.crs", "--fgd.grid-spacing", "--fgd.resampling", "--fgd.sea-level", "--fgd.extent"})
        EXPECT_NE(h.out.find(o), std::string::npos) << o;
    const std::string in = (data_dir() / kDem).string(), out = (t / "out").string();
    auto r = sh(cmd::test::cmdconvert() + " --from fgd --to cmd --input " + in + " --output " + out, t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(cmd::test::one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("is in latitude/longitude; name the projected CRS"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("EPSG:6676"), std::string::npos) << r.err;  // the hint: zone VIII
    auto g = sh(cmd::test::cmdconvert() + " --from fgd --to cmd --input " + in + " --output " + out + " --fgd.crs EPSG:6668", t.path());
    EXPECT_NE(g.code, 0);
    EXPECT_TRUE(cmd::test::one_line(g.err)) << g.err;
    EXPECT_NE(g.err.find("is geographic"), std::string::npos) << g.err;
    EXPECT_FALSE(fs::exists(out));
    // A truncated file: one line, no output.
    std::ofstream(t / "cut.xml") << slurp(data_dir() / kDem).substr(0, 100000);
    auto c = sh(cmd::test::cmdconvert() + " --from fgd --to cmd --input " + (t / "cut.xml").string() + " --output " + out +
                    " --fgd.crs EPSG:6676",
                t.path());
    EXPECT_NE(c.code, 0);
    EXPECT_TRUE(cmd::test::one_line(c.err)) << c.err;
    EXPECT_NE(c.err.find("cut.xml: line "), std::string::npos) << c.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(FgdCli, AFolderOfDownloadsSkipsTheOtherThemes) {
    cmd::TempDir t;
    fs::create_directories(t / "dl");
    fs::copy(data_dir() / kDem, t / "dl" / kDem);
    std::ofstream(t / "dl" / "FG-GML-523874-RdEdg-20161001-0001.xml")
        << "<?xml version=\"1.0\"?><Dataset xmlns=\"http://fgd.gsi.go.jp/spec/2008/FGD_GMLSchema\"><RdEdg/><RdEdg/></Dataset>";
    nlohmann::json rep;
    const cmd::Dataset ds = read_fgd({t / "dl"}, {{"crs", "EPSG:6676"}}, &rep);
    EXPECT_TRUE(ds.grids.count("elevation"));
    ASSERT_EQ(rep["fgd"]["skipped_files"].size(), 1u);
    EXPECT_NE(rep["fgd"]["skipped_files"][0].get<std::string>().find("RdEdg-20161001-0001.xml: no DEM, BldA or Cstline element; it has RdEdg (2)"),
              std::string::npos);
    fs::remove(t / "dl" / kDem);  // nothing left to read: the error
    EXPECT_THROW(read_fgd({t / "dl"}, {{"crs", "EPSG:6676"}}), cmd::Error);
}

TEST(FgdCli, ToCmdAndBack) {
    cmd::TempDir t;
    const fs::path out = t / "dem.cmd.h5";
    auto r = sh(cmd::test::cmdconvert() + " --from fgd --to cmd --input " + (data_dir() / kDem).string() + " --output " +
                    out.string() + " --fgd.crs EPSG:6676 --report " + (t / "r.json").string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("fgd: 1 DEM tile(s) (5mメッシュ（標高）, mesh 52387400): 地表面 33,448, 内水面 302"), std::string::npos) << r.out;
    const cmd::Dataset d = cmd::read_cmd_file(out);
    EXPECT_EQ(d.meta.crs_epsg, 6676);
    for (const char* g : {"elevation", "elevation_source", "building_height", "building_id"}) EXPECT_TRUE(d.grids.count(g)) << g;
    EXPECT_EQ(d.meta.extra.at("fgd.meshes"), "52387400");
    const auto rep = nlohmann::json::parse(slurp(t / "r.json"));
    EXPECT_EQ(rep["fgd"]["tiles"][0]["points"]["内水面"].get<int>(), 302);
}
