// Several sources, one model (cmdhub/merge.hpp): the rank rules, resampling
// onto the model's cells, the building union, and the refusals. Expected
// values follow from the rules and the synthetic inputs, cell by cell.
#include <gtest/gtest.h>

#include <cmath>

#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"

using namespace cmd;
namespace es = cmd::elevation_source;

namespace {

// A terrain source on 10 x 10 cells of 5 m from (1000, 2000): land (code 1,
// z = 10 + 0.01 x) in columns 0-5, sea surface (code 3, z = 0) in 6-9, and
// no data in cell (0, 9).
Dataset terrain_source() {
    Dataset d;
    d.meta.crs_epsg = 6676;
    GridSpec s{1000, 2000, 5, 5, 10, 10};
    GridLayer e("elevation", s, 0.0f), c(es::kLayer, s, 0.0f);
    c.units = "1";
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 10; ++i) {
            const bool land = i <= 5;
            e.at(i, j) = land ? float(10 + 0.01 * s.xc(i)) : 0.0f;
            c.at(i, j) = land ? es::Data : es::WaterLevel;
        }
    e.at(0, 9) = e.nodata;
    c.at(0, 9) = es::NoData;
    d.grids["elevation"] = e;
    d.grids[es::kLayer] = c;
    return d;
}

// A bathymetry source without an elevation_source layer... given codes 4 on
// 10 m cells over a larger area: z = -(x - 1000) / 10.
Dataset bathymetry_source() {
    Dataset d;
    d.meta.crs_epsg = 6676;
    GridSpec s{980, 1980, 10, 10, 9, 9};
    GridLayer e("elevation", s, 0.0f), c(es::kLayer, s, float(es::Bathymetry));
    c.units = "1";
    for (std::size_t j = 0; j < s.ny; ++j)
        for (std::size_t i = 0; i < s.nx; ++i) e.at(i, j) = float(-(s.xc(i) - 1000) / 10);
    d.grids["elevation"] = e;
    d.grids[es::kLayer] = c;
    return d;
}

Feature building(double x0, double y0, double w, std::optional<double> h, std::int64_t id) {
    Feature f;
    f.cls = "building";
    f.parts = {{{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + w}, {x0, y0 + w}, {x0, y0}}};
    f.attributes["building_id"] = id;
    if (h) f.attributes["height"] = *h;
    else f.attributes["height"] = std::monostate{};
    return f;
}

// The value bilinear resampling must give at (x, y) from the 10 m source
// above: z is linear in x, so bilinear interpolation is exact.
double bathy_z(double x) { return -(x - 1000) / 10; }

}  // namespace

TEST(Merge, RanksDataOverBathymetryOverWaterLevelOverNoData) {
    std::vector<Source> src{{"terrain", terrain_source()}, {"bathy", bathymetry_source()}};
    MergeResult r = merge_sources(src, {});
    const GridLayer& e = r.data.grids.at("elevation");
    const GridLayer& c = r.data.grids.at(es::kLayer);
    ASSERT_EQ(e.spec, (GridSpec{1000, 2000, 5, 5, 10, 10}));  // the first source's cells
    std::size_t land = 0, sea = 0;
    for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 10; ++i) {
            const double x = e.spec.xc(i);
            if (i <= 5 && !(i == 0 && j == 9)) {
                EXPECT_EQ(c.at(i, j), es::Data);
                EXPECT_FLOAT_EQ(e.at(i, j), float(10 + 0.01 * x));
                ++land;
            } else {  // the sea surface and the no-data cell get the bed
                EXPECT_EQ(c.at(i, j), es::Bathymetry) << i << "," << j;
                EXPECT_NEAR(e.at(i, j), bathy_z(x), 1e-4) << i << "," << j;
                ++sea;
            }
        }
    EXPECT_EQ(land, 59u);
    EXPECT_EQ(sea, 41u);
    const auto& s1 = r.report["sources"][1];
    EXPECT_EQ(s1["cells_taken"].get<int>(), 41);
    EXPECT_EQ(s1["over"]["water_level"].get<int>(), 40);
    EXPECT_EQ(s1["over"]["no_data"].get<int>(), 1);
    EXPECT_EQ(s1["over"]["data"].get<int>(), 0);
    EXPECT_EQ(r.report["cells"]["bathymetry"].get<int>(), 41);
    EXPECT_EQ(r.report["cells"]["no_data"].get<int>(), 0);
    // Bathymetry at x > 1000 is below 0 (the water level it replaced): no warning.
    EXPECT_EQ(s1["bathymetry_above_water_level"].get<int>(), 0);
    for (const auto& l : r.lines) EXPECT_EQ(l.find("warning"), std::string::npos) << l;
    // Building grids are always made on the model's cells.
    EXPECT_EQ(r.data.grids.at("building_height").spec, e.spec);
}

TEST(Merge, OrderDecidesTheGridNotWhoWinsOnLand) {
    std::vector<Source> src{{"bathy", bathymetry_source()}, {"terrain", terrain_source()}};
    MergeResult r = merge_sources(src, {});
    const GridLayer& e = r.data.grids.at("elevation");
    const GridLayer& c = r.data.grids.at(es::kLayer);
    ASSERT_EQ(e.spec, (GridSpec{980, 1980, 10, 10, 9, 9}));
    // A 10 m cell whose centre lies in the terrain's land columns (x < 1030) takes the terrain.
    for (std::size_t j = 0; j < 9; ++j)
        for (std::size_t i = 0; i < 9; ++i) {
            const double x = e.spec.xc(i), y = e.spec.yc(j);
            const bool in_terrain = x > 1000 && x < 1050 && y > 2000 && y < 2050;
            const bool land = in_terrain && x < 1030 && !(x < 1005 && y > 2045);
            EXPECT_EQ(c.at(i, j), land ? es::Data : es::Bathymetry) << x << "," << y;
        }
}

TEST(Merge, WaterLevelFillsOnlyNoDataAndExtrapolated) {
    Dataset a = terrain_source(), b = terrain_source();
    // b: everything extrapolated at 99 m except one water-level cell.
    for (auto& v : b.grids.at(es::kLayer).values) v = es::Extrapolated;
    for (auto& v : b.grids.at("elevation").values) v = 99;
    MergeResult r = merge_sources({{"b", b}, {"a", a}}, {});
    const GridLayer& c = r.data.grids.at(es::kLayer);
    const GridLayer& e = r.data.grids.at("elevation");
    EXPECT_EQ(c.at(0, 9), es::Extrapolated);  // a has no data there
    EXPECT_EQ(e.at(0, 9), 99.0f);
    EXPECT_EQ(c.at(7, 0), es::WaterLevel);  // a's sea surface beats b's extrapolation
    EXPECT_EQ(e.at(7, 0), 0.0f);
    EXPECT_EQ(c.at(2, 2), es::Data);
    bool warned = false;
    for (const auto& l : r.lines) warned = warned || l.find("warning: 40 of 100 cells (40.00 %) are water") == 7;
    EXPECT_TRUE(warned);
}

TEST(Merge, SourcesWithoutCodesCountAsDataWhereTheyHaveValues) {
    Dataset a = terrain_source();
    a.grids.erase(es::kLayer);
    const GridLayer c = elevation_codes(a);
    EXPECT_EQ(c.at(0, 9), es::NoData);
    EXPECT_EQ(c.at(8, 0), es::Data);  // without codes the sea surface is data
}

TEST(Merge, DifferentOrMissingCrsRefused) {
    Dataset a = terrain_source(), b = bathymetry_source();
    b.meta.crs_epsg = 6677;
    try {
        merge_sources({{"fgd (x.xml)", a}, {"gdal (b.tif)", b}}, {});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(),
                     "merge: gdal (b.tif) is in EPSG:6677, fgd (x.xml) in EPSG:6676; give every reader the same "
                     "target CRS (cmdconvert --crs EPSG:N)");
    }
    b.meta.crs_epsg = 0;
    EXPECT_THROW(merge_sources({{"a", a}, {"b", b}}, {}), InputError);
}

TEST(Merge, GridSpacingOptionCoversTheUnion) {
    MergeOptions o;
    o.grid_spacing = 20;
    MergeResult r = merge_sources({{"terrain", terrain_source()}, {"bathy", bathymetry_source()}}, o);
    const auto& s = r.data.grids.at("elevation").spec;
    EXPECT_EQ(s, (GridSpec{980, 1980, 20, 20, 5, 5}));  // [980, 1070] grown to multiples of 20
}

TEST(Merge, BuildingsUnitedMeasuredHeightWinsRenumbered) {
    Dataset a = terrain_source(), b;
    b.meta.crs_epsg = 6676;
    auto& ba = a.shape("buildings", GeometryType::Polygon);
    ba.features = {building(1002, 2002, 8, std::nullopt, 7), building(1020, 2020, 6, std::nullopt, 8)};
    ba.features[1].attributes["name"] = std::string("gsi");
    auto& bb = b.shape("buildings", GeometryType::Polygon);
    bb.features = {building(1003, 2003, 6, 12.5, 1), building(1035, 2035, 5, 9.0, 2)};
    bb.features[0].attributes["name"] = std::int64_t(42);
    for (int order = 0; order < 2; ++order) {
        std::vector<Source> src{{"fgd", a}, {"plateau", b}};
        if (order) std::swap(src[0], src[1]);
        MergeResult r = merge_sources(src, {});
        const auto& L = r.data.shapes.at("buildings");
        ASSERT_EQ(L.features.size(), 3u) << order;
        std::map<std::string, int> per_source;
        for (std::size_t k = 0; k < L.features.size(); ++k) {
            const auto& f = L.features[k];
            EXPECT_EQ(f.get_int("building_id"), std::int64_t(k + 1));
            per_source[*f.get_text("source")]++;
            // The GSI outline at (1002, 2002) without a height gave way to the measured one.
            if (*f.get_text("source") == "fgd") EXPECT_EQ(f.get_int("source_building_id"), 8);
        }
        EXPECT_EQ(per_source["fgd"], 1);
        EXPECT_EQ(per_source["plateau"], 2);
        EXPECT_NO_THROW(L.schema());  // name: text and integer -> text
        EXPECT_EQ(L.schema().at("name"), AttributeType::Text);
        EXPECT_EQ(r.report["buildings"]["dropped_overlapping"].get<int>(), 1);
        // The measured building holds its cells at 12.5 m: (1003..1009, 2003..2009) covers
        // the 5 m cell centres at (1007.5, 2007.5) only.
        const auto& h = r.data.grids.at("building_height");
        EXPECT_FLOAT_EQ(h.at(1, 1), 12.5f);
        EXPECT_FLOAT_EQ(h.at(0, 0), 0.0f);
        // The GSI outline at (1020..1026)^2 has no height: type table, unknown type = 2 floors of 3 m.
        EXPECT_FLOAT_EQ(h.at(4, 4), 6.0f);
    }
}

TEST(Merge, OtherLayersConcatenatedOrRenamed) {
    Dataset a = terrain_source(), b = bathymetry_source();
    a.shape("coastline", GeometryType::Polyline).features.resize(2);
    b.shape("coastline", GeometryType::Polyline).features.resize(1);
    b.shape("tsunami_inundation", GeometryType::Polygon).features.resize(3);
    a.grids["max_depth"] = GridLayer("max_depth", a.grids.at("elevation").spec);
    b.grids["max_depth"] = GridLayer("max_depth", b.grids.at("elevation").spec);
    MergeResult r = merge_sources({{"a", a}, {"b", b}}, {});
    EXPECT_EQ(r.data.shapes.at("coastline").features.size(), 3u);
    EXPECT_EQ(r.data.shapes.at("tsunami_inundation").features.size(), 3u);
    EXPECT_EQ(r.data.grids.at("max_depth").spec, a.grids.at("elevation").spec);
    EXPECT_EQ(r.data.grids.at("max_depth_2").spec, b.grids.at("elevation").spec);
}

TEST(Resample, BilinearExactOnALinearFieldNearestHoldsTheCell) {
    GridLayer g("elevation", GridSpec{0, 0, 10, 10, 20, 20});
    for (std::size_t j = 0; j < 20; ++j)
        for (std::size_t i = 0; i < 20; ++i) g.at(i, j) = float(3 + 0.5 * g.spec.xc(i) - 0.25 * g.spec.yc(j));
    const GridSpec d{12, 7, 3, 3, 50, 50};
    const GridLayer b = resample(g, d, Resampling::Bilinear);
    const GridLayer n = resample(g, d, Resampling::Nearest);
    for (std::size_t j = 0; j < d.ny; ++j)
        for (std::size_t i = 0; i < d.nx; ++i) {
            const double x = d.xc(i), y = d.yc(j);
            const bool interior = x >= 5 && x <= 195 && y >= 5 && y <= 195;
            if (interior) EXPECT_NEAR(b.at(i, j), 3 + 0.5 * x - 0.25 * y, 1e-4) << x << "," << y;
            const std::size_t ci = std::size_t(x / 10), cj = std::size_t(y / 10);
            EXPECT_EQ(n.at(i, j), g.at(ci, cj));
        }
    // Outside the source: nodata; beside a nodata cell: the others' weights.
    const GridLayer o = resample(g, GridSpec{180, 180, 20, 20, 2, 2}, Resampling::Bilinear);
    EXPECT_TRUE(o.is_nodata(o.at(1, 1)));
    EXPECT_FALSE(o.is_nodata(o.at(0, 0)));
    EXPECT_EQ(resample(g, g.spec, Resampling::Bilinear).values, g.values);
}

TEST(Resample, AlignedGridSpecs) {
    EXPECT_EQ(aligned_grid_spec(1.2, -7.9, 23.1, 9.5, 5, true), (GridSpec{5, -5, 5, 5, 3, 2}));
    EXPECT_EQ(aligned_grid_spec(1.2, -7.9, 23.1, 9.5, 5, false), (GridSpec{0, -10, 5, 5, 5, 4}));
    EXPECT_EQ(aligned_grid_spec(0, 0, 10, 10, 5, true), (GridSpec{0, 0, 5, 5, 2, 2}));
    EXPECT_THROW(aligned_grid_spec(0.5, 0, 4.5, 10, 5, true), InputError);
    EXPECT_THROW(aligned_grid_spec(0, 0, 10, 10, 0, true), OptionError);
}

TEST(Merge, InteriorPointOfAConcavePolygon) {
    // A U shape whose centroid lies in the notch.
    const std::vector<Ring> u{{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 5}, {10, 5}, {10, 30}, {0, 30}}};
    const Node p = interior_point(u);
    EXPECT_TRUE(contains(u, p.x, p.y)) << p.x << "," << p.y;
}
