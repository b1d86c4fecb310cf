// Tests of the plateau reader (issue 18, item 6) on the real PLATEAU files
// of test/data (SOURCE-LICENSE.txt). Expected values come from the files,
// read here by string handling independent of the reader, with positions
// from GDAL's gdaltransform (PROJ), not from cmdhub's own code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "../../../../core/test/test_util.hpp"
#include "../../../../core/test/tool_test_util.hpp"
#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/particle_file.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "plateau_dataset.hpp"
#include "plateau_format.hpp"

namespace fs = std::filesystem;
using cmd::test::gdal_transform;
using cmd::test::sh;
using cmd::test::slurp;
namespace es = cmd::elevation_source;

namespace {

fs::path data_dir() { return fs::path(std::getenv("CMDHUB_SOURCE_DIR")) / "plugins/readers/plateau/test/data"; }
const std::string kBldg = "52397519_bldg_6697_op.gml", kDem = "523965_dem_6697_05_op.gml",
                  kTnm = "523855_tnm_6697_op.gml", kFld = "52385721_fld_6697_l1_op.gml";

cmd::Dataset read_plateau(const std::vector<fs::path>& files, const std::vector<std::pair<std::string, std::string>>& opts,
                   nlohmann::json* report = nullptr) {
    return cmd::test::read_with("plateau", files, opts, report);
}

// The text between <tag ...> and </tag> starting at `from`; npos-safe.
std::string element_after(const std::string& s, const std::string& tag, std::size_t from, std::size_t limit) {
    const std::size_t a = s.find("<" + tag, from);
    if (a == std::string::npos || a >= limit) return {};
    const std::size_t b = s.find('>', a) + 1, e = s.find("</" + tag + ">", b);
    return s.substr(b, e - b);
}

std::vector<double> numbers(const std::string& t) {
    std::istringstream in(t);
    std::vector<double> v;
    double d;
    while (in >> d) v.push_back(d);
    return v;
}

// Each bldg:Building / bldg:BuildingPart of the file as it is: its gml:id,
// its own measuredHeight and the first posList of its own lod0FootPrint
// (lat lon h triples), and the z range of its lod1Solid.
struct RawBuilding {
    std::string id;
    bool part = false;
    double measured = NAN;
    std::vector<double> footprint;
    double zmin = INFINITY, zmax = -INFINITY;
};
std::vector<RawBuilding> raw_buildings(const std::string& s) {
    std::vector<std::size_t> starts;
    for (std::size_t p = 0; (p = s.find("<bldg:Building", p)) != std::string::npos; ++p)
        if (s.compare(p, 15, "<bldg:Building ") == 0 || s.compare(p, 19, "<bldg:BuildingPart ") == 0) starts.push_back(p);
    std::vector<RawBuilding> out;
    for (std::size_t k = 0; k < starts.size(); ++k) {
        const std::size_t a = starts[k], b = k + 1 < starts.size() ? starts[k + 1] : s.size();
        RawBuilding r;
        r.part = s.compare(a, 19, "<bldg:BuildingPart ") == 0;
        const auto q = s.find("gml:id=\"", a) + 8;
        r.id = s.substr(q, s.find('"', q) - q);
        const std::string mh = element_after(s, "bldg:measuredHeight", a, b);
        if (!mh.empty()) r.measured = std::stod(mh);
        const std::size_t fp = s.find("<bldg:lod0FootPrint>", a);
        if (fp < b) r.footprint = numbers(element_after(s, "gml:posList", fp, b));
        const std::size_t l1 = s.find("<bldg:lod1Solid>", a), l1e = s.find("</bldg:lod1Solid>", a);
        for (std::size_t p = l1; l1 < b && (p = s.find("<gml:posList>", p)) < l1e; ++p) {
            const auto v = numbers(element_after(s, "gml:posList", p, l1e));
            for (std::size_t i = 2; i < v.size(); i += 3) r.zmin = std::min(r.zmin, v[i]), r.zmax = std::max(r.zmax, v[i]);
        }
        out.push_back(std::move(r));
    }
    return out;
}

double shoelace(const std::vector<std::pair<double, double>>& r) {
    double a = 0;
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) a += r[j].first * r[i].second - r[i].first * r[j].second;
    return std::abs(a) / 2;
}

// Every <tag ...>...</tag> removed (std::regex overflows its stack on such files).
std::string erase_elements(std::string s, const std::string& tag) {
    std::size_t a = 0;
    while ((a = s.find("<" + tag, a)) != std::string::npos) {
        const char next = s[a + tag.size() + 1];
        if (next != '>' && next != ' ') {
            ++a;
            continue;
        }
        const std::size_t b = s.find("</" + tag + ">", a);
        s.erase(a, b + tag.size() + 3 - a);
    }
    return s;
}

// The first footprint's coordinate list replaced by `content`.
std::string with_first_footprint(std::string s, const std::string& content) {
    const std::size_t fp = s.find("<bldg:lod0FootPrint>");
    const std::size_t a = s.find("<gml:posList>", fp) + 13, b = s.find("</gml:posList>", a);
    return s.replace(a, b - a, content);
}

std::string parse_error(const std::string& bytes, const std::string& name = "bad.gml") {
    try {
        return cmd::plateau::nothing_to_read(cmd::plateau::parse(bytes, name));  // what the reader says of a file alone
    } catch (const cmd::InputError& e) {
        return e.what();
    }
    return {};
}

const cmd::Feature* by_gml_id(const cmd::ShapeLayer& L, const std::string& id) {
    for (const auto& f : L.features)
        if (f.get_text("gml_id") == id) return &f;
    return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------
// Buildings

TEST(PlateauBuildings, ThirteenBuildingsWithTheirMeasuredHeightsAndFootprintAreas) {
    cmd::TempDir t;
    const std::string text = slurp(data_dir() / kBldg);
    const auto raw = raw_buildings(text);
    std::size_t buildings = 0;
    for (const auto& r : raw) buildings += !r.part;
    ASSERT_EQ(buildings, 13u);
    const cmd::Dataset ds = read_plateau({data_dir() / kBldg}, {{"crs", "EPSG:6677"}});
    EXPECT_EQ(ds.meta.crs_epsg, 6677);
    const auto& L = ds.shapes.at("buildings");
    std::set<std::string> parents;
    for (const auto& f : L.features) parents.insert(*f.get_text("building_gml_id"));
    EXPECT_EQ(parents.size(), 13u);
    std::size_t checked = 0;
    for (const auto& r : raw) {
        if (r.footprint.empty()) continue;  // the Building whose parts carry the geometry
        const cmd::Feature* f = by_gml_id(L, r.id);
        ASSERT_NE(f, nullptr) << r.id;
        ASSERT_FALSE(std::isnan(r.measured)) << r.id;
        EXPECT_EQ(f->get_real("height"), r.measured) << r.id;
        EXPECT_EQ(f->get_text("height_source"), "measured");
        // Footprint: the file's ring through gdaltransform, area by the shoelace formula.
        std::vector<std::pair<double, double>> lonlat;
        for (std::size_t i = 0; i + 2 < r.footprint.size(); i += 3) lonlat.emplace_back(r.footprint[i + 1], r.footprint[i]);
        const auto xy = gdal_transform(lonlat, "EPSG:6668", "EPSG:6677", t.path());
        const double want = shoelace(xy);
        ASSERT_EQ(f->parts.size(), 1u);
        EXPECT_NEAR(cmd::signed_area(f->parts[0]), want, 1e-6 * want) << r.id;
        EXPECT_EQ(f->parts[0].size(), xy.size());
        // Every vertex within 1 mm of gdaltransform's.
        for (const auto& n : f->parts[0]) {
            double best = INFINITY;
            for (const auto& [x, y] : xy) best = std::min(best, std::hypot(n.x - x, n.y - y));
            EXPECT_LT(best, 1e-3);
        }
        EXPECT_NEAR(f->parts[0][0].z, r.footprint[2], 1e-9);  // node z: the footprint's elevation
        EXPECT_NEAR(*f->get_real("lod1_z_min"), r.zmin, 1e-9);
        EXPECT_NEAR(*f->get_real("lod1_z_max"), r.zmax, 1e-9);
        ++checked;
    }
    EXPECT_EQ(checked, L.features.size());
    EXPECT_EQ(checked, 14u);  // 12 buildings + the 2 parts of the 13th
    // The first building: 横須賀美術館, 6.0 m, 1 storey, its uro attributes kept.
    const cmd::Feature* b = by_gml_id(L, "bldg_787d830e-2534-410a-8a2a-a531efeb2533");
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->get_text("name"), "横須賀美術館");
    EXPECT_EQ(b->get_int("floors"), 1);
    EXPECT_EQ(b->get_text("usage"), "422");
    EXPECT_EQ(b->get_text("uro_BuildingIDAttribute_buildingID"), "14201-bldg-110968");
    EXPECT_EQ(b->get_real("uro_BuildingDetailAttribute_totalFloorArea"), 42.4879);
    EXPECT_EQ(b->get_text("uro_BuildingDataQualityAttribute_lod1HeightType"), "6");
    EXPECT_EQ(b->get_text("uro_KeyValuePairAttribute_key_4"), "107");
    EXPECT_EQ(b->get_int("gen_図形ID"), 16943);
    EXPECT_EQ(b->get_real("gen_１階床面積"), 42.0);
    // A part inherits its building's uro:buildingID.
    const cmd::Feature* part = by_gml_id(L, "bldg_0e947699-9ee6-412f-98d2-6dafb177a681");
    ASSERT_NE(part, nullptr);
    EXPECT_EQ(part->get_real("height"), 11.3);
    EXPECT_EQ(part->get_text("building_gml_id"), "bldg_16418b2d-dc75-4731-ae04-90bbef1d66fe");
    EXPECT_TRUE(part->get_text("uro_BuildingIDAttribute_buildingID"));
    EXPECT_NO_THROW(L.schema());
    // Outer rings counter-clockwise, ids 1..14.
    for (std::size_t k = 0; k < L.features.size(); ++k) {
        EXPECT_GT(cmd::signed_area(L.features[k].parts[0]), 0);
        EXPECT_EQ(L.features[k].get_int("building_id"), std::int64_t(k + 1));
    }
}

TEST(PlateauBuildings, Lod1OnlyFilesTakeTheSolidsBottomFace) {
    // Newer files may have no LOD0: the footprint is the LOD1 solid's lowest face.
    const std::string text = erase_elements(slurp(data_dir() / kBldg), "bldg:lod0FootPrint");
    cmd::TempDir t;
    std::ofstream(t / "lod1.gml") << text;
    const cmd::Dataset lod0 = read_plateau({data_dir() / kBldg}, {{"crs", "EPSG:6677"}});
    nlohmann::json rep;
    const cmd::Dataset lod1 = read_plateau({t / "lod1.gml"}, {{"crs", "EPSG:6677"}}, &rep);
    EXPECT_EQ(rep["plateau"]["buildings"]["footprint_from"]["lod1Solid"].get<int>(), 14);
    const auto &A = lod0.shapes.at("buildings"), &B = lod1.shapes.at("buildings");
    ASSERT_EQ(A.features.size(), B.features.size());
    for (std::size_t k = 0; k < A.features.size(); ++k) {
        const double a = cmd::signed_area(A.features[k].parts[0]), b = cmd::signed_area(B.features[k].parts[0]);
        EXPECT_NEAR(b, a, 1e-6 * a) << k;  // the sample's LOD1 base is its footprint
        EXPECT_EQ(B.features[k].get_text("footprint"), "lod1Solid");
        EXPECT_EQ(B.features[k].get_real("height"), A.features[k].get_real("height"));
    }
    // Same through --plateau.footprint lod1 on the original file.
    const cmd::Dataset forced = read_plateau({data_dir() / kBldg}, {{"crs", "EPSG:6677"}, {"footprint", "lod1"}});
    EXPECT_EQ(forced.shapes.at("buildings").features.size(), 14u);
}

TEST(PlateauBuildings, HeightFromLod1ThenStoreys) {
    const std::string text = slurp(data_dir() / kBldg);
    const auto raw = raw_buildings(text);
    cmd::TempDir t;
    // Without measuredHeight: the LOD1 solid's z range (e.g. 10.50 to 16.49 m for the first).
    std::ofstream(t / "nomh.gml") << erase_elements(text, "bldg:measuredHeight");
    const cmd::Dataset a = read_plateau({t / "nomh.gml"}, {{"crs", "EPSG:6677"}});
    for (const auto& r : raw) {
        if (r.footprint.empty()) continue;
        const cmd::Feature* f = by_gml_id(a.shapes.at("buildings"), r.id);
        ASSERT_NE(f, nullptr);
        EXPECT_NEAR(*f->get_real("height"), r.zmax - r.zmin, 1e-9) << r.id;
        EXPECT_EQ(f->get_text("height_source"), "lod1");
        EXPECT_NEAR(*f->get_real("height"), r.measured, 0.75) << r.id;  // LOD1 from the measured height
    }
    // Without LOD1 either: storeys x storey height (buildings without storeys: no height).
    std::ofstream(t / "storeys.gml") << erase_elements(erase_elements(text, "bldg:measuredHeight"), "bldg:lod1Solid");
    const cmd::Dataset b = read_plateau({t / "storeys.gml"}, {{"crs", "EPSG:6677"}, {"storey-height", "3.5"}});
    const cmd::Feature* f = by_gml_id(b.shapes.at("buildings"), "bldg_120c3411-e603-489c-a8b4-a960aca9ce32");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->get_int("floors"), 2);
    EXPECT_DOUBLE_EQ(*f->get_real("height"), 7.0);
    EXPECT_EQ(f->get_text("height_source"), "storeys");
    const cmd::Feature* g = by_gml_id(b.shapes.at("buildings"), "bldg_548239d3-ad86-4649-b6d0-b060ef510fba");
    ASSERT_NE(g, nullptr);  // no storeysAboveGround in the file
    EXPECT_FALSE(g->get_real("height"));
}

TEST(PlateauBuildings, FlatGroundToParticles) {
    cmd::TempDir t;
    const fs::path out = t / "yokosuka.h5";
    auto r = sh(cmd::test::cmdconvert() + " --from plateau --to particles --input " + (data_dir() / kBldg).string() +
                    " --output " + out.string() + " --plateau.crs EPSG:6677 --plateau.flat-ground 0 --plateau.grid-spacing 1 --report " +
                    (t / "r.json").string(),
                t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("plateau: flat ground at 0 m (assumed, elevation_source 2)"), std::string::npos) << r.out;
    const auto rep = nlohmann::json::parse(slurp(t / "r.json"));
    // The roofs: the tallest building is 13.9 m (measuredHeight) on ground at 0.
    const double zmax = rep["particles"]["bounds"]["zmax"].get<double>();
    EXPECT_NEAR(zmax, 13.9, 1.0) << rep["particles"].dump();
    cmd::ParticleAttributes a;
    const cmd::ParticleData p = cmd::read_particle_file(out, &a);
    EXPECT_EQ(a.crs_epsg, 6677);
    std::set<std::uint32_t> groups(p.group.begin(), p.group.end());
    EXPECT_GE(groups.size(), 14u);  // ground (0) and the buildings' ids
}

// ---------------------------------------------------------------------------
// Terrain: the TIN on a grid

TEST(PlateauTerrain, GridValuesOnTheTriangles) {
    cmd::TempDir t;
    const std::string text = slurp(data_dir() / kDem);
    // Every triangle of the file through gdaltransform.
    struct Tri {
        double x[3], y[3], z[3];
    };
    std::vector<std::pair<double, double>> lonlat;
    std::vector<double> zs;
    for (std::size_t p = 0; (p = text.find("<gml:Triangle>", p)) != std::string::npos; ++p) {
        const auto v = numbers(element_after(text, "gml:posList", p, text.size()));
        ASSERT_EQ(v.size(), 12u);
        for (int c = 0; c < 3; ++c) lonlat.emplace_back(v[3 * c + 1], v[3 * c]), zs.push_back(v[3 * c + 2]);
    }
    ASSERT_EQ(lonlat.size(), 3u * 1066);
    const auto xy = gdal_transform(lonlat, "EPSG:6668", "EPSG:6677", t.path());
    std::vector<Tri> tris(1066);
    for (std::size_t k = 0; k < xy.size(); ++k) {
        tris[k / 3].x[k % 3] = xy[k].first;
        tris[k / 3].y[k % 3] = xy[k].second;
        tris[k / 3].z[k % 3] = zs[k];
    }
    const cmd::Dataset ds = read_plateau({data_dir() / kDem}, {{"crs", "EPSG:6677"}, {"grid-spacing", "10"}});
    const auto& e = ds.grids.at("elevation");
    const auto& c = ds.grids.at(es::kLayer);
    EXPECT_EQ(e.spec.dx, 10.0);
    std::size_t on = 0, off = 0;
    for (std::size_t j = 0; j < e.spec.ny; ++j)
        for (std::size_t i = 0; i < e.spec.nx; ++i) {
            const double x = e.spec.xc(i), y = e.spec.yc(j);
            double want = NAN, margin = INFINITY;
            for (const auto& q : tris) {
                const double d = (q.y[1] - q.y[2]) * (q.x[0] - q.x[2]) + (q.x[2] - q.x[1]) * (q.y[0] - q.y[2]);
                const double a = ((q.y[1] - q.y[2]) * (x - q.x[2]) + (q.x[2] - q.x[1]) * (y - q.y[2])) / d;
                const double b = ((q.y[2] - q.y[0]) * (x - q.x[2]) + (q.x[0] - q.x[2]) * (y - q.y[2])) / d;
                const double m = std::min({a, b, 1 - a - b});
                if (m >= 0 && std::isnan(want)) want = a * q.z[0] + b * q.z[1] + (1 - a - b) * q.z[2];
                margin = std::min(margin, std::abs(m));
            }
            if (margin < 1e-7) continue;  // a centre on an edge: either side is right
            if (std::isnan(want)) {
                ASSERT_EQ(c.at(i, j), es::NoData) << i << "," << j;
                ASSERT_TRUE(e.is_nodata(e.at(i, j)));
                ++off;
            } else {
                ASSERT_EQ(c.at(i, j), es::Data) << i << "," << j;
                ASSERT_NEAR(e.at(i, j), want, 1e-4) << i << "," << j;
                ++on;
            }
        }
    EXPECT_GT(on, 10000u);
    EXPECT_GT(off, 1000u);  // the TIN covers the land of two meshes, not their box
}

// ---------------------------------------------------------------------------
// Water bodies of the inundation assumptions

TEST(PlateauWater, NumazuTsunamiAndFloodWaterBodies) {
    const std::string text = slurp(data_dir() / kTnm);
    const cmd::Dataset ds = read_plateau({data_dir() / kTnm}, {{"crs", "EPSG:6676"}});
    const auto& L = ds.shapes.at("tsunami_inundation");
    ASSERT_EQ(L.features.size(), 7u);
    std::set<std::int64_t> bodies;
    std::size_t k = 0;
    for (std::size_t p = 0; (p = text.find("<gml:posList>", p)) != std::string::npos; ++p, ++k) {
        const auto v = numbers(element_after(text, "gml:posList", p, text.size()));
        ASSERT_EQ(v.size(), 12u);  // triangles, closed
        const double level = (v[2] + v[5] + v[8]) / 3;
        const auto& f = L.features[k];
        EXPECT_NEAR(*f.get_real("water_level"), level, 1e-12);
        for (const auto& n : f.parts[0]) EXPECT_TRUE(n.has_z());
        bodies.insert(*f.get_int("water_body_id"));
        EXPECT_EQ(f.get_text("uro_WaterBodyTsunamiRiskAttribute_description"), "2");
        EXPECT_EQ(f.get_text("class"), "1140");
    }
    EXPECT_EQ(k, 7u);
    EXPECT_EQ(bodies.size(), 3u);
    EXPECT_EQ(L.features[0].get_text("uro_WaterBodyTsunamiRiskAttribute_rankOrg"), "1");
    // Flood (fld): the river flood assumption has its own layer.
    const cmd::Dataset f = read_plateau({data_dir() / kFld}, {{"crs", "EPSG:6676"}});
    const std::string ft = slurp(data_dir() / kFld);
    std::size_t polys = 0;
    for (std::size_t p = 0; (p = ft.find("<gml:Polygon>", p)) != std::string::npos; ++p) ++polys;
    EXPECT_EQ(f.shapes.at("river_flood_inundation").features.size(), polys);
    EXPECT_FALSE(f.shapes.count("tsunami_inundation"));
}

// ---------------------------------------------------------------------------
// Malformed input: one line naming the file and line

TEST(PlateauMalformed, OneLineEach) {
    const std::string b = slurp(data_dir() / kBldg), d = slurp(data_dir() / kDem);
    struct Case {
        std::string bytes, starts, has;
    };
    const auto rep = [](std::string s, const std::string& a, const std::string& c) {
        const auto p = s.find(a);
        if (p == std::string::npos) throw std::runtime_error("no " + a);
        return s.replace(p, a.size(), c);
    };
    const std::vector<Case> cases = {
        {b.substr(0, b.size() / 3), "bad.gml: line ", "XML error"},
        {rep(b, "xmlns:core=\"http://www.opengis.net/citygml/2.0\"", "xmlns:core=\"http://example.org/city\""),
         "bad.gml: line 2: ", "not CityGML: the root element is {http://example.org/city}CityModel"},
        {with_first_footprint(b, ""), "bad.gml: line 30: ", "gml:Polygon with 0 points in its exterior ring"},
        {with_first_footprint(b, "35.2596 139.7389 10.5 35.2597"), "bad.gml: line 33: ", "4 numbers, not a multiple of 3"},
        {with_first_footprint(b, "35.2596 139.7389 abc 35.2597 139.7388 10.5 35.2595 139.7387 10.5"), "bad.gml: line 33: ",
         "'abc' is not a number"},
        {rep(b, "<bldg:measuredHeight uom=\"m\">6.0</bldg:measuredHeight>", "<bldg:measuredHeight uom=\"m\">six</bldg:measuredHeight>"),
         "bad.gml: line 25: ", "bldg:measuredHeight 'six' is not a number"},
        {rep(d, "<gml:posList>35.199998634140194 139.688429791429 19.997784 35.197346848176586 139.69255359605506 0.44 ",
             "<gml:posList>35.199998634140194 139.688429791429 19.997784 35.19 139.69 1 35.197346848176586 139.69255359605506 0.44 "),
         "bad.gml: line 20: ", "gml:Triangle with 4 corners"},
        {with_first_footprint(b, "95.2596 139.7389 10.5 35.2597 139.7388 10.5 35.2595 139.7387 10.5"), "bad.gml: line 33: ",
         "point 1 (95.259600 139.738900) is not latitude longitude in degrees"},
        {"<?xml version=\"1.0\"?><core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
         "xmlns:tran=\"http://www.opengis.net/citygml/transportation/2.0\"><core:cityObjectMember><tran:Road/>"
         "</core:cityObjectMember></core:CityModel>",
         "bad.gml: no bldg:Building, dem:TINRelief or wtr:WaterBody; it has Road (1)", ""},
    };
    for (const auto& c : cases) {
        const std::string m = parse_error(c.bytes);
        ASSERT_FALSE(m.empty()) << c.has;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(c.starts, 0), 0u) << m;
        EXPECT_NE(m.find(c.has), std::string::npos) << m;
    }
    // Through cmdconvert: one line, no output.
    cmd::TempDir t;
    std::ofstream(t / "cut.gml") << b.substr(0, 200000);
    const fs::path out = t / "out.h5";
    auto r = sh(cmd::test::cmdconvert() + " --from plateau --to cmd --input " + (t / "cut.gml").string() + " --output " +
                    out.string() + " --plateau.crs EPSG:6677",
                t.path());
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(cmd::test::one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("cut.gml: line "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    auto n = sh(cmd::test::cmdconvert() + " --from plateau --to cmd --input " + (data_dir() / kBldg).string() +
                    " --output " + out.string(),
                t.path());
    EXPECT_NE(n.code, 0);
    EXPECT_TRUE(cmd::test::one_line(n.err)) << n.err;
    EXPECT_NE(n.err.find("e.g. EPSG:6677"), std::string::npos) << n.err;  // Yokosuka: zone IX
}

TEST(PlateauCli, ListedWithItsOptions) {
    cmd::TempDir t;
    auto l = sh(cmd::test::cmdconvert() + " --list-plugins", t.path());
    ASSERT_EQ(l.code, 0) << l.err;
    EXPECT_TRUE(std::regex_search(l.out, std::regex("reader +plateau +1\\.0 +/.*libcmd_reader_plateau\\.so"))) << l.out;
    auto h = sh(cmd::test::cmdconvert() + " --help-plugin plateau", t.path());
    for (const char* o : {"--plateau.crs", "--plateau.footprint", "--plateau.storey-height", "--plateau.flat-ground",
                          "--plateau.grid-spacing"})
        EXPECT_NE(h.out.find(o), std::string::npos) << o;
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto reader = reg.reader("plateau");
    EXPECT_TRUE(reader->identify(data_dir() / kBldg));
    EXPECT_FALSE(reader->identify(data_dir() / "SOURCE-LICENSE.txt"));
}
