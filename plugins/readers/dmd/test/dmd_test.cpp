// Tests of the DM reader (issue 3). Expected values come from the records
// themselves as documented in DM-FORMAT.md (sheet corners, the 7301 point at
// 632.590 m, contour elevations 578-636 m, H-record counts), from analytic
// geometry, or from dmgen's ground truth (written independently of the
// reader, in Python).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cmdhub/cmd_file.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"
#include "cmdhub/registry.hpp"
#include "cmdhub/report.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"

namespace fs = std::filesystem;
using cmd::Dataset;
using cmd::Feature;

namespace {

fs::path source_dir() {
    const char* s = std::getenv("CMDHUB_SOURCE_DIR");
    return s ? fs::path(s) : fs::path(CMDHUB_TEST_SOURCE_DIR);
}
fs::path data_dir() { return source_dir() / "plugins/readers/dmd/test/data"; }

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<std::string> records_of(const std::string& bytes) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
        std::size_t nl = bytes.find('\n', pos);
        if (nl == std::string::npos) nl = bytes.size();
        std::string r = bytes.substr(pos, nl - pos);
        if (!r.empty() && r.back() == '\r') r.pop_back();
        out.push_back(r);
        pos = nl + 1;
    }
    return out;
}
std::string join_records(const std::vector<std::string>& recs) {
    std::string s;
    for (const auto& r : recs) s += r + "\r\n";
    return s;
}
// The 9-record header group of 02JF613 in front of a slice that has none.
std::string with_613_header(const std::string& slice_file) {
    auto head = records_of(slurp(data_dir() / "02JF613_head.dm.part"));
    head.resize(9);
    return join_records(head) + slurp(data_dir() / slice_file);
}

fs::path scratch() {
    static fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / ("dmd_test_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

// Removes the scratch folder when the test program ends.
class ScratchCleanup : public ::testing::Environment {
public:
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(fs::temp_directory_path() / ("dmd_test_" + std::to_string(::getpid())), ec);
    }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// Runs dmgen (tools/dmgen/dmgen.py); returns its truth JSON.
nlohmann::json dmgen(const std::string& args, const fs::path& out) {
    const fs::path truth = out.string() + ".json";
    const std::string cmdline = "python3 " + (source_dir() / "tools/dmgen/dmgen.py").string() + " " + args +
                                " --output " + out.string() + " --truth " + truth.string() + " > /dev/null";
    if (std::system(cmdline.c_str()) != 0) throw std::runtime_error("dmgen failed: " + cmdline);
    std::ifstream in(truth);
    return nlohmann::json::parse(in);
}

Dataset read(const std::vector<std::string>& paths, const cmd::dm::MapOptions& mo = {},
             cmd::dm::MapStats* st_out = nullptr) {
    std::vector<cmd::dm::File> files;
    for (const auto& p : paths) files.push_back(cmd::dm::parse_file(p));
    cmd::dm::MapStats st;
    Dataset ds = cmd::dm::to_dataset(files, mo, st);
    if (st_out) *st_out = st;
    return ds;
}

const cmd::ShapeLayer& layer(const Dataset& ds, const std::string& name) {
    auto it = ds.shapes.find(name);
    if (it == ds.shapes.end()) throw std::runtime_error("no layer " + name);
    return it->second;
}

const Feature* by_record(const cmd::ShapeLayer& l, std::int64_t record) {
    for (const auto& f : l.features)
        if (f.get_int("record") == record) return &f;
    return nullptr;
}

double abs_area(const cmd::Ring& r) { return std::abs(cmd::signed_area(r)); }

// The error a parse gives, or "" when it succeeds.
std::string parse_error(const std::string& bytes, const std::string& name) {
    try {
        cmd::dm::parse(bytes, name);
    } catch (const cmd::InputError& e) {
        return e.what();
    }
    return "";
}

// An 84-byte record from a shorter text.
std::string rec(std::string s) {
    s.resize(84, ' ');
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------
// Real records (DM-FORMAT 4).

TEST(DmdReal, SheetHeader02JF711) {
    auto f = cmd::dm::parse_file((data_dir() / "02JF711_head.dm.part").string());
    ASSERT_EQ(f.sheets.size(), 1u);
    const auto& h = f.sheets[0].header;
    EXPECT_EQ(h.sheet_id, "02JF711");
    EXPECT_EQ(h.name, "四辻");
    EXPECT_EQ(h.title, "大分市共用空間データ");
    EXPECT_EQ(h.map_level, 1000);
    EXPECT_EQ(h.revisions, 1);
    // Corners in record (b), DM-FORMAT 1.1: 02JF711 = X 7500-9000, Y 44000-46000.
    EXPECT_EQ(h.sw_x, 7500);
    EXPECT_EQ(h.sw_y, 44000);
    EXPECT_EQ(h.ne_x, 9000);
    EXPECT_EQ(h.ne_y, 46000);
    EXPECT_EQ(h.nw_x, 9000);
    EXPECT_EQ(h.se_y, 46000);
    EXPECT_EQ(h.unit_code, 1);
    EXPECT_DOUBLE_EQ(h.unit_m, 0.001);
    EXPECT_EQ(h.record_count, 35428);  // 35437 records - 9 header records
    EXPECT_EQ(h.neighbours[0], "02JF604");
    EXPECT_EQ(h.neighbours[1], "02JF613");
    EXPECT_EQ(h.neighbours[7], "02JF702");
    // H 1100 + E21103 (83 points, 14 records) + H 2100 + E22101 #1-#5.
    ASSERT_EQ(f.sheets[0].elements.size(), 6u);
    const auto& e = f.sheets[0].elements[0];
    EXPECT_EQ(e.code, 1103);
    EXPECT_EQ(e.data_count, 83);
    EXPECT_EQ(e.record_count, 14);
    EXPECT_EQ(e.record, 11);
    ASSERT_EQ(e.points.size(), 83u);
    EXPECT_EQ(e.points[0].x, 352340);
    EXPECT_EQ(e.points[0].y, 0);
    EXPECT_EQ(e.points[82].x, 1041880);
    EXPECT_EQ(e.points[82].y, 2000000);
}

TEST(DmdReal, AxesSwappedToEastNorth) {
    Dataset ds = read({(data_dir() / "02JF711_head.dm.part").string()});
    const auto& l = layer(ds, "code_1103");
    ASSERT_EQ(l.features.size(), 1u);
    const auto& r = l.features[0].parts[0];
    // X (north) 352.340 m, Y (east) 0 from SW (7500, 44000): x = east, y = north.
    EXPECT_NEAR(r.front().x, 44000.0, 1e-9);
    EXPECT_NEAR(r.front().y, 7852.340, 1e-9);
    EXPECT_NEAR(r.back().x, 46000.0, 1e-9);
    EXPECT_NEAR(r.back().y, 8541.880, 1e-9);
    EXPECT_EQ(ds.meta.crs_epsg, 6670);  // zone II, JGD2011
    cmd::dm::MapOptions mo;
    mo.jgd2000 = true;
    EXPECT_EQ(read({(data_dir() / "02JF711_head.dm.part").string()}, mo).meta.crs_epsg, 2444);
}

TEST(DmdReal, SheetHeader02JF613AndSevenDigitX) {
    Dataset ds = read({(data_dir() / "02JF613_head.dm.part").string()});
    const auto& roads = layer(ds, "code_2101");
    ASSERT_EQ(roads.features.size(), 5u);
    const Feature* first = by_record(roads, 11);
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(first->parts[0].size(), 80u);
    // "1106380 634310": X 1106.380 m north of 9000, Y 634.310 m east of 44000.
    EXPECT_NEAR(first->parts[0][0].y, 10106.380, 1e-9);
    EXPECT_NEAR(first->parts[0][0].x, 44634.310, 1e-9);
    EXPECT_EQ(first->get_int("figure_kind"), 15);
    EXPECT_EQ(first->get_text("sheet"), "02JF613");
}

TEST(DmdReal, MainContoursCarryElevations578To636) {
    const std::string bytes = with_613_header("02JF613_contours7102_slice.dm.part");
    const fs::path p = scratch() / "613_contours.dm";
    std::ofstream(p, std::ios::binary) << bytes;
    cmd::dm::MapStats st;
    Dataset ds = read({p.string()}, {}, &st);
    const auto& c = layer(ds, "contours");
    ASSERT_EQ(c.features.size(), 24u);  // #2517-#2540
    std::set<std::int64_t> ids;
    for (const auto& f : c.features) {
        ids.insert(*f.get_int("element_id"));
        const double z = *f.get_real("z");
        EXPECT_GE(z, 578.0);
        EXPECT_LE(z, 636.0);
        EXPECT_NEAR(std::fmod(z, 2.0), 0.0, 1e-9) << "main contours are multiples of 2 m";
        EXPECT_EQ(f.get_text("kind"), "main");
        EXPECT_EQ(f.get_text("z_source"), "sheet");
        for (const auto& n : f.parts[0]) EXPECT_DOUBLE_EQ(n.z, z);
        const auto np = f.parts[0].size();
        EXPECT_GE(np, 2u);
        EXPECT_LE(np, 8u);
    }
    EXPECT_EQ(*ids.begin(), 2517);
    EXPECT_EQ(*ids.rbegin(), 2540);
    EXPECT_EQ(st.contours_with_z, 24);
    // E27102 #2517: 2 points at 634.000 m, (232630, 402530) and (231910, 404940) mm.
    const Feature* f = by_record(c, 10);
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->get_int("element_id"), 2517);
    EXPECT_DOUBLE_EQ(*f->get_real("z"), 634.0);
    EXPECT_EQ(f->get_int("attr_value"), 634000);
    EXPECT_EQ(f->get_int("break_kind"), 1);
    EXPECT_NEAR(f->parts[0][0].x, 44402.530, 1e-9);
    EXPECT_NEAR(f->parts[0][0].y, 9232.630, 1e-9);

    cmd::dm::MapOptions mo;
    mo.ignore_contour_z = true;
    Dataset hidden = read({p.string()}, mo);
    for (const auto& g : layer(hidden, "contours").features) {
        EXPECT_FALSE(g.get_real("z").has_value());
        EXPECT_FALSE(g.get_text("z_source").has_value());
        EXPECT_FALSE(g.parts[0][0].has_z());
    }
}

TEST(DmdReal, TriangulationPointAt632590AndSpotHeightLabels) {
    const fs::path p = scratch() / "613_7300.dm";
    std::ofstream(p, std::ios::binary) << with_613_header("02JF613_layer7300_slice.dm.part");
    Dataset ds = read({p.string()});
    const auto& pts = layer(ds, "elevation_points");
    int control = 0, spot = 0;
    const Feature* tri = nullptr;
    for (const auto& f : pts.features) {
        if (f.cls == "control_point") ++control;
        if (f.cls == "spot_height") ++spot;
        if (f.get_int("code") == 7301 && f.get_int("element_id") == 3) tri = &f;
    }
    EXPECT_EQ(control, 2);
    EXPECT_EQ(spot, 8);  // E57312 #1, 2, 3, 5, 7, 9, 11, 13
    ASSERT_NE(tri, nullptr);
    EXPECT_DOUBLE_EQ(*tri->get_real("z"), 632.590);
    EXPECT_DOUBLE_EQ(tri->parts[0][0].z, 632.590);
    EXPECT_NEAR(tri->parts[0][0].x, 44307.110, 1e-9);
    EXPECT_NEAR(tri->parts[0][0].y, 9444.115, 1e-9);
    // Every height label (E7) agrees to 0.1 m with the E5 that follows it
    // (DM-FORMAT summary), e.g. "577.1" next to 577061 mm.
    const auto& ann = layer(ds, "annotations");
    int checked = 0;
    for (const auto& a : ann.features) {
        const auto code = *a.get_int("code");
        const auto id = *a.get_int("element_id");
        for (const auto& f : pts.features) {
            if (f.get_int("code") != code) continue;
            const auto fid = *f.get_int("element_id");
            // 7301 labels #1, #2 belong to points #3, #4; 7312 label #n to point #n+1.
            if ((code == 7301 && fid == id + 2) || (code == 7312 && fid == id + 1)) {
                EXPECT_NEAR(std::stod(*a.get_text("text")), *f.get_real("z"), 0.05 + 1e-9)
                    << "label " << *a.get_text("text");
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 7);  // 632.6, 625.0, 577.1, 605.0, 598.3, 591.6, 631.1 (#14's point is past the slice)
}

TEST(DmdReal, FirstFifthOf02JF711MatchesLayerHeaderCounts) {
    cmd::dm::MapStats st;
    Dataset ds = read({(data_dir() / "02JF711_records1-6878.dm.part").string()}, {}, &st);
    // Whole layers in the excerpt, with their H counts (DM-FORMAT 4).
    EXPECT_EQ(layer(ds, "code_2101").features.size() + layer(ds, "code_2103").features.size(), 192u);  // H 2100
    // H 3000: 19 elements, 18 面 + 1 線; the 線 is the edge-clipped 3001 #2.
    const auto& b = layer(ds, "buildings");
    ASSERT_EQ(b.features.size(), 19u);
    EXPECT_EQ(st.building_fragments, 1);
    EXPECT_EQ(st.buildings_closed_on_edge, 1);
    std::set<std::int64_t> ids;
    int ordinary = 0, shed = 0;
    for (const auto& f : b.features) {
        ids.insert(*f.get_int("building_id"));
        EXPECT_GT(*f.get_int("building_id"), 0);
        EXPECT_TRUE(cmd::is_closed(f.parts[0]));
        EXPECT_GT(cmd::signed_area(f.parts[0]), 0.0) << "outer rings counter-clockwise";
        if (f.get_text("type") == "ordinary") ++ordinary;
        if (f.get_text("type") == "shed_ordinary") ++shed;
    }
    EXPECT_EQ(ids.size(), 19u);
    EXPECT_EQ(ordinary, 14);
    EXPECT_EQ(shed, 5);
    // E23001 #2 ends twice on X = 1500000 (the north edge, 9000 m): closed
    // along it. Its ring, by hand (mm): (1500000,598300) (1499630,598770)
    // (1494220,594520) (1498290,589340) (1500000,590680), back along the edge.
    const Feature* clipped = by_record(b, 972);
    ASSERT_NE(clipped, nullptr);
    EXPECT_EQ(clipped->get_int("clipped"), 1);
    const double xs[] = {598.300, 598.770, 594.520, 589.340, 590.680};
    const double ys[] = {1500.000, 1499.630, 1494.220, 1498.290, 1500.000};
    double a2 = 0;
    for (int k = 0; k < 5; ++k) a2 += xs[k] * ys[(k + 1) % 5] - xs[(k + 1) % 5] * ys[k];
    EXPECT_NEAR(abs_area(clipped->parts[0]), std::abs(a2) / 2, 1e-6);
    for (const auto& n : clipped->parts[0]) EXPECT_LE(n.y, 9000.0 + 1e-9);
    // H 6100: 1883 slope lines; H 7100's first 337 index contours, with z.
    std::size_t slopes = 0;
    for (const auto& [name, l] : ds.shapes)
        if (name.rfind("code_61", 0) == 0) slopes += l.features.size();
    EXPECT_EQ(slopes, 1883u);
    const auto& c = layer(ds, "contours");
    EXPECT_EQ(c.features.size(), 337u);
    for (const auto& f : c.features) {
        EXPECT_EQ(f.get_text("kind"), "index");
        const double z = *f.get_real("z");
        // Index contours at multiples of 10 m, except 図形区分 10 (515, 575 m; DM-FORMAT 2.1).
        if (f.get_int("figure_kind") == 0) EXPECT_NEAR(std::fmod(z, 10.0), 0.0, 1e-9) << z;
    }
    // E6 direction elements: 7 of 4219 (H 4200) and 1 of 5241 as 2-point lines;
    // 4219 has an E1 as well, so its layers are split by geometry.
    EXPECT_EQ(layer(ds, "code_4219_polyline").features.size(), 7u);
    EXPECT_EQ(layer(ds, "code_4219_polygon").features.size(), 1u);
    EXPECT_EQ(layer(ds, "annotations").features.size(), 23u);  // the 7101 labels (H 7100: 注記 23)
    EXPECT_EQ(ds.meta.crs_epsg, 6670);
}

// The two real sheets side by side (02JF613's south neighbour is 02JF711,
// record (c)): one Dataset in zone II; 711's clipped building has no partner
// in 613's excerpt, so it is still closed along the edge.
TEST(DmdReal, TwoRealSheetsReadTogether) {
    cmd::dm::MapStats st;
    Dataset ds = read({(data_dir() / "02JF711_records1-6878.dm.part").string(),
                       (data_dir() / "02JF613_head.dm.part").string()},
                      {}, &st);
    EXPECT_EQ(ds.meta.crs_epsg, 6670);
    EXPECT_EQ(layer(ds, "buildings").features.size(), 19u);
    EXPECT_EQ(st.buildings_closed_on_edge, 1);
    EXPECT_EQ(st.buildings_joined, 0);
    EXPECT_EQ(layer(ds, "code_2101").features.size(), 189u + 5u);
    const auto f = cmd::dm::parse_file((data_dir() / "02JF613_head.dm.part").string());
    EXPECT_EQ(f.sheets[0].header.neighbours[5], "02JF711");  // S
    EXPECT_EQ(f.sheets[0].header.sw_x, 9000);                 // = 02JF711's north edge
}

// ---------------------------------------------------------------------------
// Tolerated variants (DM-FORMAT 1.1).

TEST(DmdTolerance, BomLfOnlyAndEofMarkParseAlike) {
    const std::string orig = slurp(data_dir() / "02JF711_head.dm.part");
    std::string lf;
    for (char c : orig)
        if (c != '\r') lf += c;
    const auto ref = cmd::dm::parse(orig, "orig");
    for (const std::string& variant : {"\xEF\xBB\xBF" + orig, lf, orig + "\x1A", "\xEF\xBB\xBF" + lf + "\x1A",
                                       orig.substr(0, orig.size() - 2)}) {
        const auto f = cmd::dm::parse(variant, "variant");
        ASSERT_EQ(f.sheets.size(), 1u);
        ASSERT_EQ(f.sheets[0].elements.size(), ref.sheets[0].elements.size());
        EXPECT_EQ(f.records, ref.records);
        const auto& a = f.sheets[0].elements[0].points;
        const auto& b = ref.sheets[0].elements[0].points;
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].x, b[k].x);
    }
    EXPECT_TRUE(cmd::dm::parse("\xEF\xBB\xBF" + orig, "v").had_bom);
    EXPECT_TRUE(cmd::dm::parse(lf, "v").lf_only);
    EXPECT_TRUE(cmd::dm::parse(orig + "\x1A", "v").had_eof_mark);
}

TEST(DmdTolerance, GridHeadersAndAttributeElementsSkippedByCount) {
    auto recs = records_of(slurp(data_dir() / "02JF711_head.dm.part"));
    const auto ref = cmd::dm::parse(join_records(recs), "ref");
    // Before H 2100 (record 26): a G header announcing 2 records, then an E8
    // with 1 attribute record; the junk inside them must not be parsed.
    std::vector<std::string> extra = {rec("G 7511" + std::string(25, ' ') + "   2"), rec("E1 not a record"),
                                      rec("M also not a record"),
                                      rec("E88101 0   0   1 2 00350 00   0   1"), rec("H junk")};
    recs.insert(recs.begin() + 25, extra.begin(), extra.end());
    const auto f = cmd::dm::parse(join_records(recs), "with_g.dm");
    ASSERT_EQ(f.sheets.size(), 1u);
    EXPECT_EQ(f.sheets[0].elements.size(), ref.sheets[0].elements.size() + 1);  // + the E8
    EXPECT_EQ(f.sheets[0].skipped_records, 3 + 1);
    EXPECT_EQ(f.sheets[0].elements.back().points.size(), ref.sheets[0].elements.back().points.size());
}

// ---------------------------------------------------------------------------
// Malformed input: one line naming file and record number, no crash.

class DmdMalformed : public ::testing::Test {
protected:
    std::vector<std::string> recs = records_of(slurp(data_dir() / "02JF711_head.dm.part"));
    void expect(const std::vector<std::string>& r, const std::string& record, const std::string& problem) {
        const std::string msg = parse_error(join_records(r), "bad.dm");
        ASSERT_FALSE(msg.empty()) << "no error for: " << problem;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        EXPECT_EQ(msg.rfind("bad.dm: record " + record + ": ", 0), 0u) << msg;
        EXPECT_NE(msg.find(problem), std::string::npos) << msg;
    }
};

TEST_F(DmdMalformed, TruncatedElement) {
    // E21103 at record 11 needs 14 coordinate records; cut after 5.
    recs.resize(16);
    expect(recs, "11", "announces 14 following records, but the file ends after 5");
}

TEST_F(DmdMalformed, CountBeyondEndOfFile) {
    // Last element E22101 #5 (record 63, 5 records): ask for 9999.
    ASSERT_EQ(recs[62].substr(0, 6), "E22101");
    recs[62].replace(31, 4, "9999");
    expect(recs, "63", "announces 9999 following records");
}

TEST_F(DmdMalformed, RecordCountNotMatchingDataCount) {
    recs[10].replace(31, 4, "  13");  // 83 points need 14 records
    expect(recs, "11", "record count 13 does not match data count 83");
}

TEST_F(DmdMalformed, NonNumericField) {
    recs[10].replace(27, 4, "  8x");
    expect(recs, "11", "data count (bytes 27-30) is not a number: '  8x'");
    recs = records_of(slurp(data_dir() / "02JF711_head.dm.part"));
    recs[13].replace(14, 7, "  3a431");  // a coordinate
    expect(recs, "14", "coordinate X (bytes 14-20) is not a number");
}

TEST_F(DmdMalformed, WrongRecordLength) {
    recs[20].pop_back();
    expect(recs, "21", "record is 83 bytes long, a DM record has 84");
    recs = records_of(slurp(data_dir() / "02JF711_head.dm.part"));
    recs[3] += "  ";
    expect(recs, "4", "record is 86 bytes long");
}

TEST_F(DmdMalformed, UnknownRecordType) {
    ASSERT_EQ(recs[25].substr(0, 2), "H ");
    recs[25][0] = 'Q';
    expect(recs, "26", "unknown record type 'Q '");
}

TEST_F(DmdMalformed, CoordinatesOutsideTheSheet) {
    // 2D slot 2 of record 12 (E21103's first coordinate record): X = 9,999,999 mm.
    recs[11].replace(14, 7, "9999999");
    expect(recs, "12", "point 2 (X 9999.999 m, Y 8.440 m from the south-west corner) lies outside the sheet");
    // 1.5 m beyond the north edge: refused by default, taken with a 2 m tolerance.
    recs[11].replace(14, 7, "1501500");
    expect(recs, "12", "point 2 (X 1501.500 m");
    EXPECT_EQ(cmd::dm::parse(join_records(recs), "bad.dm", 2.0).sheets[0].elements[0].points[1].x, 1501500);
}

TEST_F(DmdMalformed, TruncatedHeaderAndUnknownUnit) {
    std::vector<std::string> head(recs.begin(), recs.begin() + 5);
    expect(head, "5", "the file ends inside the sheet header group");
    recs[1].replace(44, 3, "  7");
    expect(recs, "2", "unknown coordinate unit code 7");
    EXPECT_NE(parse_error("", "empty.dm").find("empty.dm: empty file"), std::string::npos);
}

// ---------------------------------------------------------------------------
// E3 circles and E4 arcs, densified; checked against the analytic circle.

TEST(DmdGeometry, CirclesAndArcsKeptAndDensified) {
    auto head = records_of(slurp(data_dir() / "02JF613_head.dm.part"));
    head.resize(9);
    // Circle through (X,Y) = (100,110), (110,100), (100,90) m: centre (100,100), r = 10.
    head.push_back(rec("H 5200 0   0   0 1    2"));
    head.push_back(rec("E35201 0   0   1 2 02350 00   3   1      0      0      0"));
    head.push_back(rec(" 100000 110000 110000 100000 100000  90000      0      0      0      0      0      0"));
    // Arc from (200,100) through (210,110) to (200,120): centre (200,110), r = 10, half circle.
    head.push_back(rec("E45201 0   0   2 2 02350 00   3   1      0      0      0"));
    head.push_back(rec(" 200000 100000 210000 110000 200000 120000      0      0      0      0      0      0"));
    const fs::path p = scratch() / "circles.dm";
    std::ofstream(p, std::ios::binary) << join_records(head);
    cmd::dm::MapOptions mo;
    mo.arc_step_deg = 10;
    cmd::dm::MapStats st;
    Dataset ds = read({p.string()}, mo, &st);
    EXPECT_EQ(st.circles, 1);
    EXPECT_EQ(st.arcs, 1);
    const auto& l = layer(ds, "code_5201");
    ASSERT_EQ(l.features.size(), 2u);
    const auto& circle = l.features[0];
    EXPECT_EQ(circle.get_text("shape"), "circle");
    EXPECT_NEAR(*circle.get_real("center_x"), 44100.0, 1e-6);  // east
    EXPECT_NEAR(*circle.get_real("center_y"), 9100.0, 1e-6);   // north
    EXPECT_NEAR(*circle.get_real("radius"), 10.0, 1e-9);
    const auto& cr = circle.parts[0];
    EXPECT_TRUE(cmd::is_closed(cr, 1e-9));
    EXPECT_EQ(cr.size(), 37u);  // 360 degrees in 10-degree steps, closed
    for (const auto& n : cr) EXPECT_NEAR(std::hypot(n.x - 44100.0, n.y - 9100.0), 10.0, 1e-9);
    // Area of the inscribed 36-gon: (n/2) r^2 sin(2 pi / n).
    EXPECT_NEAR(abs_area(cr), 18 * 100 * std::sin(2 * M_PI / 36), 1e-6);
    const auto& arc = l.features[1];
    EXPECT_EQ(arc.get_text("shape"), "arc");
    const auto& ar = arc.parts[0];
    EXPECT_EQ(ar.size(), 19u);  // 180 degrees in 10-degree steps
    EXPECT_NEAR(ar.front().x, 44100.0, 1e-9);
    EXPECT_NEAR(ar.front().y, 9200.0, 1e-9);
    EXPECT_NEAR(ar.back().x, 44120.0, 1e-9);
    EXPECT_NEAR(ar.back().y, 9200.0, 1e-9);
    for (const auto& n : ar) {
        EXPECT_NEAR(std::hypot(n.x - 44110.0, n.y - 9200.0), 10.0, 1e-9);
        EXPECT_GE(n.y, 9200.0 - 1e-9) << "the arc bulges north, through its middle point";
    }
}

TEST(DmdGeometry, ThreeDimensionalRecordsAndMultiRecordAnnotations) {
    auto head = records_of(slurp(data_dir() / "02JF613_head.dm.part"));
    head.resize(9);
    head.push_back(rec("H 7100 0   0   0 1    2"));
    // A 3D main contour (実データ区分 3): 5 points, 4 per 21-byte slot record, z = 612.5 m.
    head.push_back(rec("E27102 0   0   1 2 03350 00   5   2      0      0"));
    head.push_back(rec(" 100000 200000 612500 110000 210000 612500 120000 220000 612500 130000 230000 612500"));
    head.push_back(rec(" 140000 240000 612500"));
    // An annotation of 40 full-width characters (注記区分 1): 80 bytes over 2 records.
    std::string text;
    for (int k = 0; k < 40; ++k) text += "\x82\xA0";  // あ in Shift_JIS
    head.push_back(rec("E77101 0   0   2 2 04351 00  40   2 500000 600000"));
    head.push_back(rec("0      0   20    0 4" + text.substr(0, 64)));
    head.push_back(rec("0      0   20    0 4" + text.substr(64)));
    const fs::path p = scratch() / "threed.dm";
    std::ofstream(p, std::ios::binary) << join_records(head);
    Dataset ds = read({p.string()});
    const auto& c = layer(ds, "contours");
    ASSERT_EQ(c.features.size(), 1u);
    const auto& r = c.features[0].parts[0];
    ASSERT_EQ(r.size(), 5u);
    EXPECT_NEAR(r[4].x, 44240.0, 1e-9);
    EXPECT_NEAR(r[4].y, 9140.0, 1e-9);
    for (const auto& n : r) EXPECT_DOUBLE_EQ(n.z, 612.5);
    EXPECT_DOUBLE_EQ(*c.features[0].get_real("z"), 612.5);
    EXPECT_FALSE(c.features[0].get_int("attr_value").has_value());  // blank 属性数値
    const auto& a = layer(ds, "annotations");
    ASSERT_EQ(a.features.size(), 1u);
    std::string want;
    for (int k = 0; k < 40; ++k) want += "あ";
    EXPECT_EQ(a.features[0].get_text("text"), want);
    EXPECT_EQ(a.features[0].get_int("char_size"), 20);
}

// ---------------------------------------------------------------------------
// Generated sheets against dmgen's ground truth.

TEST(DmdGenerated, RoundTripWithinOneCoordinateUnit) {
    const fs::path p = scratch() / "gen.dm";
    const auto truth = dmgen("--sheet 09LD013 --truth-vertices --seed 3", p);
    cmd::dm::MapStats st;
    Dataset ds = read({p.string()}, {}, &st);
    const double unit = truth["sheet"]["unit_m"];
    const auto& c = layer(ds, "contours");
    ASSERT_EQ(c.features.size(), truth["contours"].size());
    std::size_t vertices = 0;
    for (const auto& tc : truth["contours"]) {
        const Feature* f = by_record(c, tc["record"]);
        ASSERT_NE(f, nullptr) << tc["record"];
        EXPECT_NEAR(*f->get_real("z"), tc["z"].get<double>(), unit);
        EXPECT_EQ(f->get_int("code"), tc["code"].get<int>());
        const auto& tv = tc["vertices"];
        ASSERT_EQ(f->parts[0].size(), tv.size());
        for (std::size_t k = 0; k < tv.size(); ++k) {
            EXPECT_LE(std::abs(f->parts[0][k].x - tv[k][0].get<double>()), unit);
            EXPECT_LE(std::abs(f->parts[0][k].y - tv[k][1].get<double>()), unit);
            ++vertices;
        }
    }
    EXPECT_GT(vertices, 1000u);
    const auto& pts = layer(ds, "elevation_points");
    ASSERT_EQ(pts.features.size(), truth["points"].size());
    for (const auto& tp : truth["points"]) {
        const Feature* f = by_record(pts, tp["record"]);
        ASSERT_NE(f, nullptr);
        EXPECT_NEAR(f->parts[0][0].x, tp["x"].get<double>(), unit);
        EXPECT_NEAR(f->parts[0][0].y, tp["y"].get<double>(), unit);
        EXPECT_NEAR(*f->get_real("z"), tp["z"].get<double>(), unit);
    }
    // Buildings: one polygon each; inside ones with the true area, clipped
    // ones closed along the sheet edge with the area of the clipped truth.
    const auto& b = layer(ds, "buildings");
    ASSERT_EQ(b.features.size(), truth["buildings"].size());
    int clipped = 0;
    for (const auto& tb : truth["buildings"]) {
        const Feature* f = by_record(b, tb["elements"][0]["record"]);
        ASSERT_NE(f, nullptr);
        EXPECT_EQ(f->get_text("type"), tb["type"].get<std::string>());
        double perimeter = 0;
        const auto& r = f->parts[0];
        for (std::size_t k = 1; k < r.size(); ++k) perimeter += std::hypot(r[k].x - r[k - 1].x, r[k].y - r[k - 1].y);
        // Rounding each vertex by at most half a unit moves the area by at most perimeter * unit.
        EXPECT_NEAR(abs_area(r), tb["clipped_area"].get<double>(), perimeter * unit) << tb["id"];
        if (tb["in_sheet"] == "clipped") {
            ++clipped;
            EXPECT_EQ(f->get_int("clipped"), 1);
        }
    }
    EXPECT_GT(clipped, 0);
    EXPECT_EQ(st.buildings_closed_on_edge, clipped);
    EXPECT_EQ(st.buildings_closed_straight, 0);
    // Full-width building names (8131, Shift_JIS) decode: "建物" + digits.
    int names = 0;
    for (const auto& a : layer(ds, "annotations").features)
        if (a.get_int("code") == 8131) {
            EXPECT_EQ(a.get_text("text")->rfind("建物", 0), 0u);
            ++names;
        }
    EXPECT_GT(names, 0);
}

TEST(DmdGenerated, CentimetreUnitAndContoursWithoutZ) {
    const fs::path p = scratch() / "gen_cm.dm";
    const auto truth = dmgen("--sheet 09LD013 --unit cm --no-contour-z --lf --bom --eof-mark --seed 4", p);
    cmd::dm::MapStats st;
    Dataset ds = read({p.string()}, {}, &st);
    EXPECT_EQ(st.contours_with_z, 0);
    EXPECT_EQ(static_cast<std::size_t>(st.contours_without_z), truth["contours"].size());
    for (const auto& f : layer(ds, "contours").features) EXPECT_FALSE(f.get_real("z").has_value());
    for (const auto& tp : truth["points"]) {
        const Feature* f = by_record(layer(ds, "elevation_points"), tp["record"]);
        ASSERT_NE(f, nullptr);
        EXPECT_NEAR(f->parts[0][0].x, tp["x"].get<double>(), 0.01);
        EXPECT_NEAR(*f->get_real("z"), tp["z"].get<double>(), 0.01);
    }
}

// Two adjacent sheets of one town: outlines cut by the shared edge become one
// polygon with the true area; contours cut there are joined.
TEST(DmdGenerated, TwoSheetsJoinAcrossTheSharedEdge) {
    const fs::path a = scratch() / "09LD013.dm", b = scratch() / "09LD014.dm";
    // 09LD013 and 09LD014 are the SW and SE quarters of 1/5000 sheet 09LD01.
    const std::string town = "--town -36000 -33000 -32000 -31500 --seed 7 --edge-buildings 4 --buildings 30";
    const auto ta = dmgen("--sheet 09LD013 " + town, a);
    const auto tb = dmgen("--sheet 09LD014 " + town, b);
    const double shared_x = ta["sheet"]["east"].get<double>();
    ASSERT_EQ(shared_x, tb["sheet"]["west"].get<double>());
    cmd::dm::MapStats st;
    Dataset ds = read({a.string(), b.string()}, {}, &st);

    std::map<int, nlohmann::json> truth_b;  // every building of the two sheets, by id
    for (const auto* t : {&ta, &tb})
        for (const auto& x : (*t)["buildings"]) truth_b[x["id"].get<int>()] = x;
    const auto& bl = layer(ds, "buildings");
    EXPECT_EQ(bl.features.size(), truth_b.size());
    int across = 0, crossing = 0;
    for (const auto& [id, t] : truth_b) {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (const auto& p : t["ring"]) {
            xmin = std::min(xmin, p[0].get<double>());
            xmax = std::max(xmax, p[0].get<double>());
            ymin = std::min(ymin, p[1].get<double>());
            ymax = std::max(ymax, p[1].get<double>());
        }
        const bool on_shared = xmin < shared_x && xmax > shared_x;
        const bool in_union = xmin > -36000 && xmax < -32000 && ymin > -33000 && ymax < -31500;
        if (on_shared) ++crossing;
        if (!(on_shared && in_union)) continue;
        ++across;
        // Find the polygon holding the truth's centroid.
        double cx = 0, cy = 0;
        for (const auto& p : t["ring"]) cx += p[0].get<double>(), cy += p[1].get<double>();
        cx /= t["ring"].size();
        cy /= t["ring"].size();
        int hits = 0;
        for (const auto& f : bl.features) {
            if (!cmd::contains(f.parts, cx, cy)) continue;
            ++hits;
            EXPECT_GE(f.get_int("joined_parts").value_or(0), 2);
            EXPECT_EQ(f.get_int("clipped"), 0);
            EXPECT_NEAR(abs_area(f.parts[0]), t["area"].get<double>(), 0.05) << id;
        }
        EXPECT_EQ(hits, 1) << "building " << id << " must be one polygon";
    }
    EXPECT_GE(across, 3);
    EXPECT_EQ(st.buildings_joined, crossing);
    std::set<std::int64_t> ids;
    for (const auto& f : bl.features) ids.insert(*f.get_int("building_id"));
    EXPECT_EQ(ids.size(), bl.features.size());

    // No contour ends on the shared edge once joined (the terrain is continuous).
    const auto ends_on_shared = [&](const Dataset& d) {
        int n = 0;
        for (const auto& f : layer(d, "contours").features)
            for (const auto* e : {&f.parts[0].front(), &f.parts[0].back()})
                if (std::abs(e->x - shared_x) < 0.01 && e->y > -33000 + 0.01 && e->y < -31500 - 0.01) ++n;
        return n;
    };
    EXPECT_GT(ends_on_shared(read({a.string()})), 0);
    EXPECT_EQ(ends_on_shared(ds), 0);
    EXPECT_GT(st.contour_fragments_joined, 0);
}

// dmgen places a sheet by its id like the real data (DM-FORMAT 1.1):
// 02JF613 is X 9000-10500, Y 44000-46000; 02JF711 is X 7500-9000.
TEST(DmdGenerated, SheetIdsGiveTheDocumentedCorners) {
    for (auto [id, sw_x] : {std::pair<const char*, int>{"02JF613", 9000}, {"02JF711", 7500}}) {
        const fs::path p = scratch() / (std::string(id) + ".dm");
        dmgen(std::string("--sheet ") + id + " --buildings 3 --spot-heights 2 --grid 10", p);
        const auto f = cmd::dm::parse_file(p.string());
        const auto& h = f.sheets.at(0).header;
        EXPECT_EQ(h.sheet_id, id);
        EXPECT_EQ(h.sw_x, sw_x);
        EXPECT_EQ(h.ne_x, sw_x + 1500);
        EXPECT_EQ(h.sw_y, 44000);
        EXPECT_EQ(h.ne_y, 46000);
        EXPECT_EQ(h.name, "合成図郭");
        // (b)[37,44) counts the records after the header group.
        EXPECT_EQ(h.record_count, f.records - 6);
        EXPECT_EQ(read({p.string()}).meta.crs_epsg, 6670);
    }
}

TEST(DmdGenerated, SheetsOfDifferentZonesRefused) {
    const fs::path a = scratch() / "z9.dm", b = scratch() / "z10.dm";
    dmgen("--sheet 09LD013 --buildings 2 --spot-heights 1", a);
    dmgen("--sheet 10LD013 --buildings 2 --spot-heights 1", b);
    try {
        read({a.string(), b.string()});
        FAIL() << "no error";
    } catch (const cmd::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("zone 10"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------
// Through the plugin registry, as cmdconvert uses it.

TEST(DmdPlugin, LoadsAndReportsThroughTheRegistry) {
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto rec = reg.describe("dmd");
    EXPECT_EQ(rec.info.kind, cmd::PluginKind::Reader);
    std::set<std::string> opts;
    for (const auto& o : rec.options) opts.insert(o.name);
    EXPECT_TRUE(opts.count("ignore-contour-z"));
    EXPECT_TRUE(opts.count("datum"));
    auto reader = reg.reader("dmd");
    EXPECT_TRUE(reader->identify(data_dir() / "02JF711_head.dm.part"));
    EXPECT_FALSE(reader->identify(source_dir() / "plugins/readers/dmd/CMakeLists.txt"));
    cmd::OptionSet os("dmd");
    reader->declare_options(os);
    os.set("datum", "JGD2000");
    os.set("grid-spacing", "50");  // coarse: the grids are tested in DmdTerrain
    cmd::Report report;
    report.quiet = true;
    cmd::Context ctx{report};
    Dataset ds = reader->read({data_dir() / "02JF711_records1-6878.dm.part"}, ctx);
    EXPECT_EQ(ds.meta.crs_epsg, 2444);  // JGD2000 zone II, as the sample's geojson
    ASSERT_EQ(ds.meta.provenance.size(), 1u);
    EXPECT_NE(ds.meta.provenance[0].options.find("datum=JGD2000"), std::string::npos);
    EXPECT_EQ(ds.meta.extra.at("dmd.sheets"), "02JF711");
    EXPECT_EQ(ds.meta.extra.at("dmd.map_level"), "1000");
    EXPECT_EQ(ds.meta.extra.at("dmd.unit_m"), "0.001");
    const auto& j = report.json["dmd"];
    EXPECT_EQ(j["records"].get<int>(), 6878);
    EXPECT_EQ(j["buildings"]["polygons"].get<int>(), 19);
    EXPECT_EQ(j["layers"]["contours"].get<int>(), 337);
    // Every contour carries its stored z: nothing to infer; the grids are made.
    EXPECT_EQ(j["inference"]["N0"].get<int>(), 0);
    EXPECT_EQ(j["inference"]["mode"].get<std::string>(), "paper");
    EXPECT_TRUE(j["grid"]["made"].get<bool>());
    EXPECT_EQ(ds.grids.at("elevation").spec.nx, 40u);
    EXPECT_EQ(ds.grids.at("building_height").spec.ny, 30u);
    EXPECT_EQ(j["buildings"]["buildings"].get<int>(), 19);

    cmd::OptionSet bad("dmd");
    auto r2 = reg.reader("dmd");
    r2->declare_options(bad);
    bad.set("datum", "WGS84");
    EXPECT_THROW(r2->read({data_dir() / "02JF711_head.dm.part"}, ctx), cmd::Error);
}

// ---------------------------------------------------------------------------
// End to end: cmdconvert --from dmd, checked with GDAL's ogrinfo.

namespace {

struct Run {
    int code;
    std::string out, err;
};

Run sh(const std::string& cmdline) {
    const std::string o = (scratch() / "stdout.txt").string(), e = (scratch() / "stderr.txt").string();
    const int st = std::system((cmdline + " >" + o + " 2>" + e).c_str());
    Run r{WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
    fs::remove(o);
    fs::remove(e);
    return r;
}

std::string cmdconvert() {
    const char* b = std::getenv("CMDHUB_BINARY_DIR");
    return b ? std::string(b) + "/bin/cmdconvert" : std::string();
}

}  // namespace

TEST(DmdCli, ToGeojsonReadByOgrinfoWithTheCrs) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const fs::path out = scratch() / "gj711";
    const fs::path report = scratch() / "gj711.json";
    auto r = sh(cmdconvert() + " --from dmd --to geojson --input " +
                (data_dir() / "02JF711_records1-6878.dm.part").string() + " --output " + out.string() +
                " --report " + report.string() + " --dmd.grid-spacing none");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("dmd: buildings 19"), std::string::npos) << r.out;
    auto b = sh("ogrinfo -ro -so -al " + (out / "buildings.geojson").string());
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_NE(b.out.find("Feature Count: 19"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("Polygon"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("JGD2011 / Japan Plane Rectangular CS II"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("building_id: Integer"), std::string::npos) << b.out;
    auto c = sh("ogrinfo -ro -so -al " + (out / "contours.geojson").string());
    EXPECT_NE(c.out.find("Feature Count: 337"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("z: Real"), std::string::npos) << c.out;
    // Extent: x = east 44000-46000, y = north 7500-9000 (the sheet, DM-FORMAT 1.1).
    auto e = sh("ogrinfo -ro -so -al " + (out / "code_1103.geojson").string());
    EXPECT_NE(e.out.find("Feature Count: 1"), std::string::npos) << e.out;
    EXPECT_NE(e.out.find("Extent: (44000.000000, "), std::string::npos) << e.out;
    std::ifstream rin(report);
    const auto j = nlohmann::json::parse(rin);
    EXPECT_EQ(j["dmd"]["crs_epsg"].get<int>(), 6670);

    // JGD2000, and a bare flag for ignore-contour-z.
    const fs::path out2 = scratch() / "gj711_2000";
    r = sh(cmdconvert() + " --from dmd --to geojson --input " +
           (data_dir() / "02JF711_records1-6878.dm.part").string() + " --output " + out2.string() +
           " --dmd.datum JGD2000 --dmd.ignore-contour-z --dmd.inference none --dmd.grid-spacing none");
    ASSERT_EQ(r.code, 0) << r.err;
    auto c2 = sh("ogrinfo -ro -so -al " + (out2 / "contours.geojson").string());
    EXPECT_NE(c2.out.find("JGD2000 / Japan Plane Rectangular CS II"), std::string::npos) << c2.out;
    auto z = sh("ogrinfo -ro -q -dialect SQLite -sql \"SELECT COUNT(*) AS n FROM contours WHERE z IS NOT NULL\" " +
                (out2 / "contours.geojson").string());
    EXPECT_NE(z.out.find("n (Integer) = 0"), std::string::npos) << z.out << z.err;
}

TEST(DmdCli, FolderOfSheetsToCmdFile) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const fs::path dir = scratch() / "town";
    fs::create_directories(dir);
    const std::string town = "--town -36000 -33000 -32000 -31500 --seed 11 --buildings 10 --spot-heights 3";
    const auto ta = dmgen("--sheet 09LD013 " + town, dir / "09LD013.dm");
    const auto tb = dmgen("--sheet 09LD014 " + town, dir / "09LD014.dm");
    // The truth files stay beside the sheets: a folder gives only its *.dm files.
    const fs::path out = scratch() / "town.h5", rep = scratch() / "town.json";
    auto r = sh(cmdconvert() + " --from dmd --to cmd --input " + dir.string() + " --output " + out.string() +
                " --dmd.grid-spacing 25 --dmd.truth " + (dir / "09LD013.dm.json").string() + " --dmd.truth " +
                (dir / "09LD014.dm.json").string() + " --report " + rep.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("sheets 09LD013,09LD014"), std::string::npos) << r.out;
    std::set<int> ids;
    for (const auto* t : {&ta, &tb})
        for (const auto& x : (*t)["buildings"]) ids.insert(x["id"].get<int>());
    // The CMD file holds one polygon per building of the town, ids unique, zone IX.
    const Dataset back = cmd::read_cmd_file(out);
    EXPECT_EQ(back.meta.crs_epsg, 6677);
    // One grid over both sheets (4 x 1.5 km at 25 m), kept by the CMD file.
    ASSERT_TRUE(back.grids.count("elevation"));
    EXPECT_EQ(back.grids.at("elevation").spec.nx, 160u);
    EXPECT_EQ(back.grids.at("elevation").spec.ny, 60u);
    EXPECT_TRUE(back.grids.count("building_height"));
    // Both truth files are used: every contour feature (a piece joined across
    // the edge by its first element) has its true z; the grid is scored.
    std::ifstream rin(rep);
    const auto jr = nlohmann::json::parse(rin);
    EXPECT_EQ(jr["dmd"]["inference"]["truth_contours"].get<std::size_t>(), layer(back, "contours").features.size());
    EXPECT_EQ(jr["dmd"]["inference"]["truth_source"].get<std::string>(), "dmgen truth");
    EXPECT_GT(jr["dmd"]["grid"]["error"]["cells_all"].get<std::size_t>(), 0u);
    const auto& bl = layer(back, "buildings");
    EXPECT_EQ(bl.features.size(), ids.size());
    std::set<std::int64_t> got;
    for (const auto& f : bl.features) got.insert(*f.get_int("building_id"));
    EXPECT_EQ(got.size(), bl.features.size());
    EXPECT_EQ(layer(back, "contours").features.size(), layer(read({(dir / "09LD013.dm").string(),
                                                                    (dir / "09LD014.dm").string()}),
                                                               "contours").features.size());
}

TEST(DmdCli, BadSheetGivesOneLineAndNoOutput) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    auto recs = records_of(slurp(data_dir() / "02JF711_head.dm.part"));
    recs[11].replace(14, 7, "9999999");
    const fs::path bad = scratch() / "bad_outside.dm";
    std::ofstream(bad, std::ios::binary) << join_records(recs);
    const fs::path out = scratch() / "bad_out";
    auto r = sh(cmdconvert() + " --from dmd --to geojson --input " + bad.string() + " --output " + out.string());
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("bad_outside.dm: record 12: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lies outside the sheet"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------
// Issue 4: contour inference, elevation grid and building grids in the reader.
// Truth: dmgen's ground-truth JSON (true z per contour record, the analytic
// terrain, building rings and heights) and the z stored in real sheets.

namespace {

// The reader through the registry with --dmd.* options, as cmdconvert runs it.
Dataset read_with(const std::vector<fs::path>& inputs, const std::vector<std::pair<std::string, std::string>>& opts,
                  nlohmann::json* report_out = nullptr) {
    cmd::PluginRegistry reg(cmd::PluginRegistry::default_search_path({}));
    auto reader = reg.reader("dmd");
    cmd::OptionSet os("dmd");
    reader->declare_options(os);
    for (const auto& [k, v] : opts) os.set(k, v);
    cmd::Report report;
    report.quiet = true;
    cmd::Context ctx{report};
    Dataset ds = reader->read(inputs, ctx);
    if (report_out) *report_out = report.json;
    return ds;
}

// dmgen.py's Terrain.z, written again from the truth file's formula.
double truth_z(const nlohmann::json& t, double x, double y) {
    const auto& p = t["terrain"];
    const double u = x - p["x_ref"].get<double>(), v = y - p["y_ref"].get<double>();
    double z = p["z0"].get<double>() + p["slope_east"].get<double>() * u + p["slope_north"].get<double>() * v;
    for (const auto& h : p["hills"]) {
        const double dx = u - h["hx"].get<double>(), dy = v - h["hy"].get<double>(), s = h["s"].get<double>();
        if (dx * dx + dy * dy < 50 * s * s) z += h["A"].get<double>() * std::exp(-(dx * dx + dy * dy) / (2 * s * s));
    }
    return z;
}

// Even-odd crossing test, independent of the core's.
bool inside_ring(const nlohmann::json& ring, double x, double y) {
    bool in = false;
    const std::size_t n = ring.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const double xi = ring[i][0], yi = ring[i][1], xj = ring[j][0], yj = ring[j][1];
        if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
}

// An ESRI ASCII grid as the raster writer writes it.
struct Asc {
    std::size_t ncols = 0, nrows = 0;
    double xll = 0, yll = 0, cell = 0, nodata = -9999;
    std::vector<double> v;  // row-major from the north
};
Asc read_asc(const fs::path& p) {
    std::ifstream in(p);
    Asc a;
    std::string key;
    for (int k = 0; k < 6; ++k) {
        in >> key;
        for (auto& c : key) c = char(std::tolower(static_cast<unsigned char>(c)));
        if (key == "ncols") in >> a.ncols;
        else if (key == "nrows") in >> a.nrows;
        else if (key == "xllcorner" || key == "xllcenter") in >> a.xll;
        else if (key == "yllcorner" || key == "yllcenter") in >> a.yll;
        else if (key == "cellsize") in >> a.cell;
        else if (key == "nodata_value") in >> a.nodata;
    }
    a.v.resize(a.ncols * a.nrows);
    for (auto& x : a.v) in >> x;
    return a;
}

}  // namespace

// Generated sheets without contour z (the paper's tiles): zero wrong labels
// in both modes, R above a stated bound, extended labels at least as many.
TEST(DmdTerrain, GeneratedSheetsWithoutZLabelledRightInBothModes) {
    struct Case {
        std::string args;
        double min_r_paper;
    };
    const std::vector<Case> cases = {
        // Bounds: the default sheet (one 30 m hill) labels most contours; a second
        // hill and a hollow leave contours that no point and no clean segment reach.
        {"--sheet 09LD013 --no-contour-z --seed 21", 70.0},
        {"--sheet 09LD013 --no-contour-z --seed 22 --hill 600 500 40 200 --hill 1500 900 -15 150 --spot-heights 20",
         40.0},
    };
    int k = 0;
    for (const auto& c : cases) {
        const fs::path p = scratch() / ("inf" + std::to_string(k++) + ".dm");
        const auto truth = dmgen(c.args, p);
        ASSERT_FALSE(truth["contour_z_written"].get<bool>());
        std::size_t n_paper = 0;
        for (const std::string mode : {"paper", "extended"}) {
            nlohmann::json rep;
            Dataset ds = read_with({p}, {{"inference", mode}, {"grid-spacing", "none"}, {"truth", p.string() + ".json"}},
                                   &rep);
            const auto& j = rep["dmd"]["inference"];
            SCOPED_TRACE(c.args + " " + mode + ": " + j.dump());
            EXPECT_EQ(j["wrong_labels"].get<int>(), 0);
            EXPECT_EQ(j["truth_contours"].get<std::size_t>(), truth["contours"].size());
            EXPECT_GT(j["N"].get<std::size_t>(), 0u);
            EXPECT_GT(j["R_percent"].get<double>(), c.min_r_paper);
            EXPECT_EQ(j["dz"].get<double>(), 2.0);  // map level 2500, no contour carries z
            EXPECT_EQ(j["dz_source"].get<std::string>(), "map level");
            std::cout << "[ figures  ] " << mode << " N0 " << j["N0"] << " N " << j["N"] << " R "
                      << j["R_percent"] << " % wrong " << j["wrong_labels"] << "\n";
            // Independently of the report: every inferred z is the truth's for its record.
            std::map<std::int64_t, double> tz;
            for (const auto& e : truth["contours"]) tz[e["record"].get<std::int64_t>()] = e["z"].get<double>();
            std::size_t inferred = 0;
            for (const auto& f : layer(ds, "contours").features) {
                if (f.get_text("z_source") != std::optional<std::string>("inferred")) continue;
                ++inferred;
                ASSERT_TRUE(f.get_real("z"));
                EXPECT_EQ(*f.get_real("z"), tz.at(*f.get_int("record"))) << "record " << *f.get_int("record");
            }
            EXPECT_GT(inferred, 0u);
            if (mode == "paper") n_paper = j["N"].get<std::size_t>();
            else EXPECT_GE(j["N"].get<std::size_t>(), n_paper);
        }
    }
}

// Real records read with their stored z hidden: zero wrong labels; R reported.
TEST(DmdTerrain, RealExcerptsWithStoredZHiddenGiveNoWrongLabel) {
    const fs::path p613 = scratch() / "real613.dm";
    {
        auto head = records_of(slurp(data_dir() / "02JF613_head.dm.part"));
        head.resize(9);
        std::ofstream(p613, std::ios::binary)
            << join_records(head) + slurp(data_dir() / "02JF613_layer7300_slice.dm.part") +
                   slurp(data_dir() / "02JF613_contours7102_slice.dm.part");
    }
    struct Case {
        fs::path file;
        std::string dz;
    };
    // (dz "": not given, estimated)
    for (const auto& c : {Case{data_dir() / "02JF711_records1-6878.dm.part", ""},
                          Case{data_dir() / "02JF711_records1-6878.dm.part", "2"}, Case{p613, ""}, Case{p613, "2"}}) {
        for (const std::string mode : {"paper", "extended"}) {
            nlohmann::json rep;
            std::vector<std::pair<std::string, std::string>> opts = {
                {"ignore-contour-z", "true"}, {"inference", mode}, {"grid-spacing", "none"}};
            if (!c.dz.empty()) opts.push_back({"dz", c.dz});
            Dataset ds = read_with({c.file}, opts, &rep);
            const auto& j = rep["dmd"]["inference"];
            SCOPED_TRACE(c.file.filename().string() + " dz " + c.dz + " " + mode + ": " + j.dump());
            EXPECT_EQ(j["truth_source"].get<std::string>(), "stored z (--dmd.ignore-contour-z)");
            // Every contour with a stored 属性数値 is compared (truth wired through).
            std::size_t stored = 0;
            for (const auto& f : layer(ds, "contours").features) stored += f.get_int("attr_value").value_or(0) != 0;
            EXPECT_GT(stored, 0u);
            EXPECT_EQ(j["truth_contours"].get<std::size_t>(), stored);
            EXPECT_EQ(j["wrong_labels"].get<int>(), 0);
            EXPECT_EQ(j["N0"].get<std::size_t>(), j["contours"].get<std::size_t>());
            std::cout << "[ figures  ] " << c.file.filename().string() << " dz " << j["dz"] << " (" << j["dz_source"]
                      << ") " << mode << ": N0 " << j["N0"] << " N " << j["N"] << " R " << j["R_percent"]
                      << " % wrong " << j["wrong_labels"] << " of " << j["truth_compared"] << "\n";
            // Against the stored numbers themselves (attr_value x 1 mm, DM-FORMAT 2.4).
            for (const auto& f : layer(ds, "contours").features)
                if (f.get_text("z_source") == std::optional<std::string>("inferred"))
                    EXPECT_NEAR(*f.get_real("z"), double(*f.get_int("attr_value")) * 0.001, 1e-9);
        }
    }
}

// End to end: --to raster gives elevation.asc that gdalinfo reads with the
// sheet's CRS, and its RMS error against the analytic terrain is below
// 0.145 m (issue 4: GMT surface's 0.145 m with tension at the edges; ours must
// be at least as accurate); --to geojson shows the inferred z of a sheet
// without contour z.
TEST(DmdTerrain, RasterAndGeojsonEndToEnd) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const fs::path p = scratch() / "e2e.dm";
    // 800 x 600 m, all land (the sea below every contour), contours every 2 m.
    const std::string terrain = "--sheet 09LD013 --size 600 800 --seed 31 --sea-level -100 --z0 10 "
                                "--hill 400 300 25 150 --spot-heights 6";
    const auto truth = dmgen(terrain, p);
    const fs::path pn = scratch() / "e2e_noz.dm";
    dmgen(terrain + " --no-contour-z", pn);
    const fs::path out = scratch() / "e2e_raster", rep = scratch() / "e2e.json";
    auto r = sh(cmdconvert() + " --from dmd --to raster --input " + p.string() + " --output " + out.string() +
                " --dmd.truth " + p.string() + ".json --report " + rep.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("dmd: contour inference: N0 0, N 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dmd: elevation grid 160 x 120 at 5 m, tension"), std::string::npos) << r.out;
    auto g = sh("gdalinfo " + (out / "elevation.asc").string());
    ASSERT_EQ(g.code, 0) << g.err;
    EXPECT_NE(g.out.find("Size is 160, 120"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("JGD2011 / Japan Plane Rectangular CS IX"), std::string::npos) << g.out;
    EXPECT_TRUE(fs::exists(out / "building_height.asc"));
    EXPECT_TRUE(fs::exists(out / "building_height.prj"));
    // RMS and max over every cell centre, from the file and the truth's formula.
    const Asc a = read_asc(out / "elevation.asc");
    ASSERT_EQ(a.ncols, 160u);
    ASSERT_EQ(a.nrows, 120u);
    EXPECT_DOUBLE_EQ(a.xll, truth["sheet"]["west"].get<double>());
    EXPECT_DOUBLE_EQ(a.yll, truth["sheet"]["south"].get<double>());
    double s2 = 0, mx = 0;
    for (std::size_t row = 0; row < a.nrows; ++row)
        for (std::size_t col = 0; col < a.ncols; ++col) {
            const double x = a.xll + (double(col) + 0.5) * a.cell, y = a.yll + (double(a.nrows - 1 - row) + 0.5) * a.cell;
            const double e = a.v[row * a.ncols + col] - truth_z(truth, x, y);
            s2 += e * e;
            mx = std::max(mx, std::abs(e));
        }
    const double rms = std::sqrt(s2 / double(a.v.size()));
    std::cout << "[ figures  ] elevation.asc vs analytic terrain: RMS " << rms << " m, max " << mx << " m\n";
    EXPECT_LT(rms, 0.145);
    EXPECT_LT(mx, 2.8);  // GMT's worst error there
    std::ifstream rin(rep);
    const auto j0 = nlohmann::json::parse(rin);
    EXPECT_NEAR(j0["dmd"]["grid"]["error"]["rms_all"].get<double>(), rms, 0.01);  // float storage in the file

    const fs::path gj = scratch() / "e2e_geojson", rep2 = scratch() / "e2e_noz.json";
    r = sh(cmdconvert() + " --from dmd --to geojson --input " + pn.string() + " --output " + gj.string() +
           " --dmd.grid-spacing none --dmd.truth " + pn.string() + ".json --report " + rep2.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrong labels 0 of "), std::string::npos) << r.out;
    std::ifstream rin2(rep2);
    const auto j = nlohmann::json::parse(rin2);
    EXPECT_EQ(j["dmd"]["inference"]["wrong_labels"].get<int>(), 0);
    ASSERT_EQ(r.code, 0) << r.err;
    auto c = sh("ogrinfo -ro -q -dialect SQLite -sql \"SELECT COUNT(*) AS n FROM contours WHERE z_source = "
                "'inferred' AND z IS NOT NULL\" " + (gj / "contours.geojson").string());
    ASSERT_EQ(c.code, 0) << c.err;
    const auto at = c.out.find("n (Integer) = ");
    ASSERT_NE(at, std::string::npos) << c.out;
    const int n_inferred = std::stoi(c.out.substr(at + 14));
    EXPECT_EQ(n_inferred, j["dmd"]["layers"]["contours"].get<int>() -
                              [&] {
                                  int unl = 0;
                                  auto u = sh("ogrinfo -ro -q -dialect SQLite -sql \"SELECT COUNT(*) AS n FROM contours "
                                              "WHERE z IS NULL\" " + (gj / "contours.geojson").string());
                                  const auto k = u.out.find("n (Integer) = ");
                                  if (k != std::string::npos) unl = std::stoi(u.out.substr(k + 14));
                                  return unl;
                              }());
    EXPECT_GT(n_inferred, 0);
    auto s = sh("ogrinfo -ro -so -al " + (gj / "contours.geojson").string());
    EXPECT_NE(s.out.find("z_source: String"), std::string::npos) << s.out;
    EXPECT_NE(s.out.find("z: Real"), std::string::npos) << s.out;
}

// Issue 18 item 7, no invented sea floor: a generated sheet whose ground dips
// below the sea (a bay, coastline code 5106 drawn by dmgen at z = 0), gridded
// without and with the coastline. Without it the spline carries the land into
// the bay and stands some sea cells above the water; with it the coastline is
// a row of samples at the still-water level, every cell beyond it is sea at
// that level and marked 3 in elevation_source, and the land is no less
// accurate. Truth: dmgen's analytic terrain (its sea floor is not in the data).
TEST(DmdTerrain, CoastlineGivesStillWaterSeaNotExtrapolatedGround) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const fs::path p = scratch() / "bay.dm";
    const auto truth = dmgen("--sheet 09LD013 --size 800 1000 --seed 5 --z0 3 --slope-east 0.015 --slope-north 0 "
                             "--hill 650 450 35 130 --hill 120 380 -14 160 --spot-heights 8",
                             p);
    ASSERT_GT(truth["coastline_elements"].get<int>(), 0);
    struct Figures {
        double max_land = 0, max_sea = 0;
        std::size_t land_off_1m = 0, sea_above_water = 0, deep_sea_unmarked = 0, land_marked_sea = 0,
                    sea_not_at_level = 0, sea_cells = 0;
    };
    auto run = [&](const std::string& coastline) {
        const fs::path out = scratch() / ("bay_" + coastline);
        auto r = sh(cmdconvert() + " --from dmd --to raster --input " + p.string() + " --output " + out.string() +
                    " --dmd.coastline " + coastline);
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.out.find("dmd: elevation source: "), std::string::npos) << r.out;
        const Asc e = read_asc(out / "elevation.asc"), src = read_asc(out / "elevation_source.asc");
        EXPECT_EQ(src.v.size(), e.v.size());
        Figures f;
        for (std::size_t row = 0; row < e.nrows; ++row)
            for (std::size_t col = 0; col < e.ncols; ++col) {
                const double x = e.xll + (double(col) + 0.5) * e.cell, y = e.yll + (double(e.nrows - 1 - row) + 0.5) * e.cell;
                const std::size_t k = row * e.ncols + col;
                const double t = truth_z(truth, x, y), d = std::abs(e.v[k] - t);
                const bool marked = src.v[k] == 3;
                if (t < 0) {
                    f.max_sea = std::max(f.max_sea, d);
                    f.sea_above_water += e.v[k] > 0;
                    f.deep_sea_unmarked += t < -1 && !marked;
                } else {
                    f.max_land = std::max(f.max_land, d);
                    f.land_off_1m += d > 1;
                }
                f.land_marked_sea += t > 0.5 && marked;
                f.sea_cells += marked;
                f.sea_not_at_level += marked && e.v[k] != 0;
            }
        std::cout << "[ coast " << coastline << " ] land: max error " << f.max_land << " m, " << f.land_off_1m
                  << " cells off by > 1 m; sea (truth below 0): max error " << f.max_sea << " m, "
                  << f.sea_above_water << " cells above the water; " << f.sea_cells << " cells marked sea\n";
        return f;
    };
    const Figures before = run("false"), after = run("true");
    // Before: ground invented above the water in the bay, nothing marked sea.
    EXPECT_GT(before.sea_above_water, 0u);
    EXPECT_EQ(before.sea_cells, 0u);
    // After: no sea cell above the water; every cell a metre or more below it
    // marked sea, at the still-water level; no cell half a metre above it marked sea.
    EXPECT_EQ(after.sea_above_water, 0u);
    EXPECT_EQ(after.deep_sea_unmarked, 0u);
    EXPECT_EQ(after.sea_not_at_level, 0u);
    EXPECT_EQ(after.land_marked_sea, 0u);
    EXPECT_GT(after.sea_cells, 0u);
    // The land: the shore samples make it no worse, and within GMT's worst error of issue 4.
    EXPECT_LE(after.max_land, before.max_land);
    EXPECT_LE(after.land_off_1m, before.land_off_1m);
    EXPECT_LT(after.max_land, 2.8);
}

// building_height at cell centres inside the true footprints is the truth's
// height (dmgen floors x floor height); outside every footprint it is 0.
TEST(DmdTerrain, BuildingGridMatchesTheTruthHeights) {
    const fs::path p = scratch() / "bld.dm";
    struct Case {
        std::string gen;
        std::vector<std::pair<std::string, std::string>> opts;
        bool sheds_skipped;
    };
    const std::vector<Case> cases = {
        // The reader's default table: 2, 3, 1, 1 floors of 3 m.
        {"--type-floors ordinary:2,solid:3,shed_ordinary:1,shed_solid:1", {}, false},
        // Floor height 3.5 m, solid buildings of 6 floors given by an inline table, sheds skipped.
        {"--floor-height 3.5 --type-floors ordinary:2,solid:6,shed_ordinary:1,shed_solid:1",
         {{"floor-height", "3.5"}, {"type-heights", "solid=21"}, {"sheds", "skip"}},
         true},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.gen);
        const auto truth = dmgen("--sheet 09LD013 --size 600 800 --seed 41 --buildings 60 --edge-buildings 3 " + c.gen, p);
        auto opts = c.opts;
        opts.push_back({"grid-spacing", "2"});
        opts.push_back({"grid-method", "nearest"});  // the elevation grid is not under test here
        opts.push_back({"inference", "none"});
        opts.push_back({"truth", p.string() + ".json"});
        nlohmann::json rep;
        Dataset ds = read_with({p}, opts, &rep);
        const auto& h = ds.grids.at("building_height");
        const auto& id = ds.grids.at("building_id");
        ASSERT_EQ(h.spec.nx, 400u);
        ASSERT_EQ(h.spec.ny, 300u);
        const double W = truth["sheet"]["west"], S = truth["sheet"]["south"], E = truth["sheet"]["east"],
                     N = truth["sheet"]["north"];
        std::vector<std::array<double, 4>> bbox;
        for (const auto& b : truth["buildings"]) {
            std::array<double, 4> bb{1e300, 1e300, -1e300, -1e300};
            for (const auto& q : b["ring"]) {
                bb[0] = std::min(bb[0], q[0].get<double>()); bb[1] = std::min(bb[1], q[1].get<double>());
                bb[2] = std::max(bb[2], q[0].get<double>()); bb[3] = std::max(bb[3], q[1].get<double>());
            }
            bbox.push_back(bb);
        }
        std::size_t in_cells = 0, wrong = 0, outside_nonzero = 0, sheds = 0;
        for (std::size_t jj = 0; jj < h.spec.ny; ++jj)
            for (std::size_t ii = 0; ii < h.spec.nx; ++ii) {
                const double x = h.spec.xc(ii), y = h.spec.yc(jj);
                const nlohmann::json* hit = nullptr;
                for (std::size_t k = 0; k < bbox.size(); ++k)
                    if (x > W && x < E && y > S && y < N && x >= bbox[k][0] && x <= bbox[k][2] && y >= bbox[k][1] &&
                        y <= bbox[k][3] && inside_ring(truth["buildings"][k]["ring"], x, y))
                        hit = &truth["buildings"][k];
                if (!hit) {
                    if (h.at(ii, jj) != 0.0f) ++outside_nonzero;
                    continue;
                }
                ++in_cells;
                const bool shed = (*hit)["type"].get<std::string>().rfind("shed_", 0) == 0;
                sheds += shed;
                const double want = (shed && c.sheds_skipped) ? 0.0 : (*hit)["height"].get<double>();
                if (std::abs(h.at(ii, jj) - want) > 1e-4) ++wrong;
                if (want > 0 && id.at(ii, jj) <= 0) ++wrong;
            }
        EXPECT_GT(in_cells, 1000u);  // enough of the grid is covered for the test to mean something
        EXPECT_GT(sheds, 0u);
        EXPECT_EQ(wrong, 0u);
        EXPECT_EQ(outside_nonzero, 0u);
        const auto& bt = rep["dmd"]["buildings"]["truth"];
        EXPECT_EQ(bt["cells"].get<std::size_t>(), in_cells);
        EXPECT_EQ(bt["cells_with_truth_height"].get<std::size_t>(), in_cells);
        EXPECT_EQ(rep["dmd"]["buildings"]["polygons"].get<std::size_t>(), truth["buildings"].size());
    }
}

// The whole pipeline: a DM sheet to the particle city model.
TEST(DmdTerrain, SheetToParticlesEndToEnd) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const fs::path p = scratch() / "city.dm";
    const auto truth = dmgen("--sheet 09LD013 --size 300 400 --no-contour-z --seed 51 --buildings 15 --edge-buildings 1 "
                             "--hill 250 150 12 100",
                             p);
    const double W = truth["sheet"]["west"], S = truth["sheet"]["south"];
    const fs::path out = scratch() / "city.h5";
    std::ostringstream box;
    box << W << "," << S << "," << W + 100 << "," << S + 300 << ",3";
    auto r = sh(cmdconvert() + " --from dmd --to particles --input " + p.string() + " --output " + out.string() +
                " --dmd.grid-spacing 2 --particles.d0 2 --particles.fluid-box " + box.str());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("dmd: elevation grid 200 x 150 at 2 m"), std::string::npos) << r.out;
    const auto at = r.out.find("particles: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    std::cout << "[ figures  ] " << line << "\n";
    EXPECT_NE(line.find(" boundary + "), std::string::npos) << line;
    EXPECT_NE(line.find(" fluid = "), std::string::npos) << line;
    EXPECT_EQ(line.find(" + 0 fluid"), std::string::npos) << line;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_TRUE(fs::exists(out.string() + ".xmf"));
}

TEST(DmdTerrain, BadOptionsGiveOneClearLine) {
    ASSERT_TRUE(!cmdconvert().empty() && fs::exists(cmdconvert())) << "cmdconvert not built: " << cmdconvert();
    const std::string in = (data_dir() / "02JF711_head.dm.part").string();
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--dmd.inference smart", "option inference: 'smart' is not paper, extended or none"},
        {"--dmd.dz -2", "option dz: must be a positive number"},
        // Issue 15: 0 is a value, not "estimate it" (that is leaving the option out).
        {"--dmd.dz 0", "option dz: must be a positive number of metres (leave it out to estimate it)"},
        {"--dmd.zone 0", "option zone: 0 is not a zone 1-19 (leave it out to take it from the sheet id)"},
        {"--dmd.grid-spacing 0", "option grid-spacing: must be > 0 m, or none for no grids"},
        {"--dmd.grid-method kriging", "option grid-method: 'kriging' is not nearest, mincurv or tension"},
        {"--dmd.grid-spacing fine", "grid-spacing: 'fine' is not a finite number"},
        {"--dmd.grid-spacing -5", "option grid-spacing: must be > 0 m"},
        {"--dmd.tension 1.5", "option tension: must be in [0, 1]"},
        {"--dmd.grid-spacing 0.001", "option grid-spacing: 0.001 m over 2000 x 1500 m gives 3e+12 cells (more than 10^8)"},
        {"--dmd.extent 1,2,3", "option extent: '1,2,3' is not xmin,ymin,xmax,ymax"},
        {"--dmd.extent 10,0,5,5", "needs xmax > xmin"},
        {"--dmd.floor-height 0", "option floor-height: must be > 0 m"},
        {"--dmd.type-heights ordinary=tall", "option type-heights: --dmd.type-heights:1: height of 'ordinary'"},
        {"--dmd.type-heights nosuchfile", "option type-heights: 'nosuchfile' is neither a file nor"},
        {"--dmd.sheds maybe", "option sheds: 'maybe' is not solid or skip"},
        {"--dmd.truth /nonexistent/t.json", "option truth: cannot open /nonexistent/t.json"},
        {"--dmd.truth " + in, "not a dmgen truth file"},
    };
    for (const auto& [opt, msg] : cases) {
        const fs::path out = scratch() / "bad_opt_out";
        auto r = sh(cmdconvert() + " --from dmd --to raster --input " + in + " --output " + out.string() + " " + opt);
        EXPECT_NE(r.code, 0) << opt;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << opt << ": " << r.err;
        EXPECT_NE(r.err.find(msg), std::string::npos) << opt << ": " << r.err;
        EXPECT_FALSE(fs::exists(out)) << opt;
    }
    auto h = sh(cmdconvert() + " --help-plugin dmd");
    ASSERT_EQ(h.code, 0);
    for (const char* o : {"inference", "dz", "grid-method", "grid-spacing", "tension", "tension-edges-only", "extent",
                          "floor-height", "type-heights", "sheds", "truth"})
        EXPECT_NE(h.out.find(std::string("--dmd.") + o + " <"), std::string::npos) << o << "\n" << h.out;
}

// No point with z and no contour z: nothing can be labelled; the result is an
// empty labelling and no elevation grid, said in the report, not an error.
TEST(DmdTerrain, NothingWithZGivesAReportedEmptyResult) {
    const fs::path p = scratch() / "noz.dm";
    dmgen("--sheet 09LD013 --size 600 800 --no-contour-z --spot-heights 0 --control-points 0 --seed 61", p);
    nlohmann::json rep;
    Dataset ds = read_with({p}, {}, &rep);
    const auto& j = rep["dmd"];
    EXPECT_GT(j["inference"]["N0"].get<int>(), 0);
    EXPECT_EQ(j["inference"]["N"].get<int>(), 0);
    EXPECT_FALSE(j["grid"]["made"].get<bool>());
    EXPECT_EQ(j["grid"]["reason"].get<std::string>(), "too few samples with z");
    EXPECT_FALSE(ds.grids.count("elevation"));
    EXPECT_TRUE(ds.grids.count("building_height"));
    bool warned = false;
    for (const auto& l : rep["summary"]) warned |= l.get<std::string>().find("warning: no elevation grid") != std::string::npos;
    EXPECT_TRUE(warned) << rep["summary"].dump();
}
