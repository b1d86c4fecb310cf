// The gdal reader's work: rasters through GDAL's warper (gdalwarp's code,
// PROJ inside), vectors through OGR with a coordinate transformation.
#include "gdal_read.hpp"

#include <cpl_conv.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gdal_utils.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/merge.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"
#include "gdal_support.hpp"

namespace cmd::gdal {

namespace es = cmd::elevation_source;

std::optional<double> leading_number(const std::string& s) {
    const char* p = s.c_str();
    while (*p == ' ' || *p == '\t') ++p;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::optional<std::string> hstore_value(const std::string& tags, const std::string& key) {
    const std::string k = "\"" + key + "\"=>\"";
    const auto a = tags.find(k);
    if (a == std::string::npos) return std::nullopt;
    const auto b = tags.find('"', a + k.size());
    if (b == std::string::npos) return std::nullopt;
    return tags.substr(a + k.size(), b - a - k.size());
}

namespace {

struct DsCloser {
    void operator()(GDALDatasetH d) const { GDALClose(d); }
};
using Ds = std::unique_ptr<void, DsCloser>;

std::string lower(std::string s) {
    for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The resolution GDAL suggests for the raster in the target CRS, rounded to
// two significant digits (463.2 -> 460, 5.04 -> 5).
double suggested_spacing(GDALDatasetH src, const std::string& src_wkt, const std::string& dst_wkt) {
    void* tr = GDALCreateGenImgProjTransformer(src, src_wkt.c_str(), nullptr, dst_wkt.c_str(), FALSE, 0, 1);
    if (!tr) return 0;
    double gt[6];
    int nx = 0, ny = 0;
    const CPLErr e = GDALSuggestedWarpOutput(src, GDALGenImgProjTransform, tr, gt, &nx, &ny);
    GDALDestroyGenImgProjTransformer(tr);
    if (e != CE_None) return 0;
    const double r = std::abs(gt[1]);
    const double mag = std::pow(10.0, std::floor(std::log10(r)) - 1);
    return std::round(r / mag) * mag;
}

struct RasterIn {
    std::string path;
    Ds ds;
    std::string wkt;
    int epsg = 0;
};

}  // namespace

ReadResult read(const std::vector<std::filesystem::path>& inputs, const ReadOptions& o) {
    register_all();
    ReadResult res;
    Dataset& out = res.data;
    auto& J = res.report;
    std::vector<RasterIn> rasters;
    struct VectorIn {
        std::string path;
        Ds ds;
    };
    std::vector<VectorIn> vectors;
    int target = o.crs_epsg;
    std::string target_from = target ? "option crs" : "";
    J["inputs"] = nlohmann::json::array();
    for (const auto& in : inputs) {
        CapturedErrors err;
        Ds ds(GDALOpenEx(in.c_str(), GDAL_OF_RASTER | GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR, nullptr, nullptr, nullptr));
        if (!ds)
            throw InputError(in.string() + ": GDAL cannot open it" + (err.last().empty() ? "" : ": " + err.last()));
        const std::string driver = GDALGetDriverShortName(GDALGetDatasetDriver(ds.get()));
        const int bands = GDALGetRasterCount(ds.get()), layers = GDALDatasetGetLayerCount(ds.get());
        J["inputs"].push_back({{"path", in.string()}, {"driver", driver}, {"bands", bands}, {"layers", layers}});
        if (bands == 0 && layers == 0) throw InputError(in.string() + ": GDAL (" + driver + ") finds neither a raster band nor a vector layer in it");
        if (bands > 0) {
            if (o.band < 1 || o.band > bands)
                throw OptionError("gdal: option band: " + in.string() + " has " + std::to_string(bands) + " band(s), not band " + std::to_string(o.band));
            RasterIn r;
            r.path = in.string();
            const char* w = GDALGetProjectionRef(ds.get());
            r.wkt = w ? w : "";
            if (r.wkt.empty()) {
                if (!o.source_epsg)
                    throw InputError(in.string() + ": the raster has no CRS; give --gdal.source-crs EPSG:N");
                char* wk = nullptr;
                OSRExportToWkt(srs_from_epsg(o.source_epsg).get(), &wk);
                r.wkt = wk;
                CPLFree(wk);
                r.epsg = o.source_epsg;
            } else {
                Srs s(OSRNewSpatialReference(r.wkt.c_str()));
                r.epsg = epsg_of(s.get());
                if (!target && !is_geographic(s.get()) && OSRIsProjected(s.get()) && r.epsg) {
                    target = r.epsg;
                    target_from = in.string();
                }
            }
            r.ds = std::move(ds);
            rasters.push_back(std::move(r));
        } else {
            vectors.push_back({in.string(), std::move(ds)});
        }
    }
    // Vectors' own CRS may name the target too.
    if (!target)
        for (auto& v : vectors)
            for (int l = 0; l < GDALDatasetGetLayerCount(v.ds.get()) && !target; ++l) {
                OGRSpatialReferenceH s = OGR_L_GetSpatialRef(GDALDatasetGetLayer(v.ds.get(), l));
                if (s && OSRIsProjected(s) && epsg_of(s)) {
                    target = epsg_of(s);
                    target_from = v.path;
                }
            }
    if (!target) {
        const std::string first = inputs.empty() ? "" : inputs.front().string();
        throw OptionError(first + " is not in a projected CRS with an EPSG code; name the projected CRS to build the "
                                  "model in with --crs (or --gdal.crs), e.g. a plane-rectangular zone EPSG:6669-6687");
    }
    out.meta.crs_epsg = target;
    J["crs_epsg"] = target;
    J["crs_from"] = target_from;
    Srs dst_srs = srs_from_epsg(target);
    if (!dst_srs) throw OptionError("gdal: GDAL does not know EPSG:" + std::to_string(target));
    char* dst_wkt_c = nullptr;
    OSRExportToWkt(dst_srs.get(), &dst_wkt_c);
    const std::string dst_wkt = dst_wkt_c;
    CPLFree(dst_wkt_c);

    // --- Rasters -----------------------------------------------------------
    if (!rasters.empty()) {
        CapturedErrors err;
        const RasterIn& r0 = rasters.front();
        double gt[6];
        GDALGetGeoTransform(r0.ds.get(), gt);
        const bool north_up = gt[2] == 0 && gt[4] == 0 && gt[5] < 0;
        const bool square = std::abs(std::abs(gt[1]) - std::abs(gt[5])) <= 1e-9 * std::abs(gt[1]);
        const bool direct = rasters.size() == 1 && r0.epsg == target && north_up && square &&
                            (o.grid_spacing == 0 || std::abs(o.grid_spacing - gt[1]) <= 1e-9 * gt[1]);
        GDALRasterBandH band = nullptr;
        Ds warped;
        double nodata_in = -9999;
        int has_nodata = 0;
        {
            GDALRasterBandH b = GDALGetRasterBand(r0.ds.get(), o.band);
            nodata_in = GDALGetRasterNoDataValue(b, &has_nodata);
            if (o.nodata) nodata_in = *o.nodata, has_nodata = 1;
        }
        std::string how;
        double spacing = 0;
        if (direct) {
            band = GDALGetRasterBand(r0.ds.get(), o.band);
            spacing = gt[1];
            how = "read as it is (already on a north-up grid in EPSG:" + std::to_string(target) + ")";
        } else {
            spacing = o.grid_spacing;
            if (!(spacing > 0)) spacing = r0.epsg == target && north_up ? std::abs(gt[1]) : suggested_spacing(r0.ds.get(), r0.wkt, dst_wkt);
            if (!(spacing > 0)) throw InputError(r0.path + ": GDAL cannot place the raster in EPSG:" + std::to_string(target) + (err.last().empty() ? "" : ": " + err.last()));
            // gdalwarp: target CRS, cells of `spacing` on multiples of it (-tap), nodata -9999.
            const std::string sp = to_text(spacing, 10);
            std::vector<std::string> args = {"-of", "MEM", "-t_srs", dst_wkt, "-tr", sp, sp, "-tap", "-r", o.resampling,
                                             "-dstnodata", "-9999", "-ot", "Float32", "-et", to_text(o.warp_error, 10)};
            if (o.nodata) args.insert(args.end(), {"-srcnodata", to_text(*o.nodata, 17)});
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(argv.data(), nullptr);
            if (!wo) throw OptionError("gdal: option resampling: '" + o.resampling + "' is not a gdalwarp -r method" + (err.last().empty() ? "" : " (" + err.last() + ")"));
            // One band of each source (GDAL 3.6's gdalwarp has no -srcband): a VRT of it.
            std::vector<GDALDatasetH> srcs;
            std::vector<Ds> one_band;
            for (auto& r : rasters) {
                if (GDALGetRasterCount(r.ds.get()) == 1) {
                    srcs.push_back(r.ds.get());
                    continue;
                }
                std::string b = std::to_string(o.band);
                std::vector<char*> ta = {const_cast<char*>("-of"), const_cast<char*>("VRT"), const_cast<char*>("-b"), b.data(), nullptr};
                GDALTranslateOptions* to = GDALTranslateOptionsNew(ta.data(), nullptr);
                one_band.emplace_back(GDALTranslate("", r.ds.get(), to, nullptr));
                GDALTranslateOptionsFree(to);
                if (!one_band.back()) throw InputError(r.path + ": GDAL cannot take band " + b + ": " + err.last());
                srcs.push_back(one_band.back().get());
            }
            int usage = 0;
            warped.reset(GDALWarp("", nullptr, int(srcs.size()), srcs.data(), wo, &usage));
            GDALWarpAppOptionsFree(wo);
            if (!warped) throw InputError(r0.path + ": GDAL's warper failed: " + err.last());
            band = GDALGetRasterBand(warped.get(), 1);
            nodata_in = -9999;
            has_nodata = 1;
            how = "warped by GDAL (gdalwarp -r " + o.resampling + ") to EPSG:" + std::to_string(target) + " at " + to_text(spacing) + " m";
        }
        GDALDatasetH g = direct ? r0.ds.get() : warped.get();
        double t[6];
        GDALGetGeoTransform(g, t);
        GridSpec s;
        s.nx = std::size_t(GDALGetRasterXSize(g));
        s.ny = std::size_t(GDALGetRasterYSize(g));
        s.dx = t[1];
        s.dy = -t[5];
        s.x0 = t[0];
        s.y0 = t[3] + t[5] * double(s.ny);
        if (s.size() > 400'000'000) throw OptionError("gdal: the grid would have " + with_commas(s.size()) + " cells; give a larger --gdal.grid-spacing");
        std::vector<float> rows(s.size());
        if (GDALRasterIO(band, GF_Read, 0, 0, int(s.nx), int(s.ny), rows.data(), int(s.nx), int(s.ny), GDT_Float32, 0, 0) != CE_None)
            throw InputError(r0.path + ": GDAL cannot read the band: " + err.last());
        GridLayer elev("elevation", s, -9999.0f), code(es::kLayer, s, float(es::NoData));
        elev.units = "m";
        code.units = "1";
        const int valid_code = o.bathymetry ? es::Bathymetry : es::Data;
        std::size_t valid = 0;
        double zmin = INFINITY, zmax = -INFINITY;
        for (std::size_t r = 0; r < s.ny; ++r)
            for (std::size_t i = 0; i < s.nx; ++i) {
                const float v = rows[r * s.nx + i];  // GDAL rows run from the north
                const std::size_t j = s.ny - 1 - r;
                if (!std::isfinite(v) || (has_nodata && double(v) == double(float(nodata_in)))) continue;
                const float z = o.positive_down ? -v : v;
                elev.at(i, j) = z;
                code.at(i, j) = float(valid_code);
                ++valid;
                zmin = std::min(zmin, double(z)), zmax = std::max(zmax, double(z));
            }
        J["raster"] = {{"files", rasters.size()}, {"how", how}, {"nx", s.nx}, {"ny", s.ny}, {"dx", s.dx}, {"dy", s.dy},
                       {"x0", s.x0}, {"y0", s.y0}, {"cells_with_data", valid}, {"zmin", valid ? zmin : 0.0},
                       {"zmax", valid ? zmax : 0.0}, {"elevation_source", valid_code}};
        res.lines.push_back("gdal: " + std::to_string(rasters.size()) + " raster(s) (" + r0.path + (rasters.size() > 1 ? ", ..." : "") +
                            ") " + how + ": grid " + std::to_string(s.nx) + " x " + std::to_string(s.ny) + ", " +
                            with_commas(valid) + " cells with data" +
                            (valid ? " (" + to_fixed(zmin, 2) + " to " + to_fixed(zmax, 2) + " m)" : "") +
                            (o.bathymetry ? ", taken as bathymetry (elevation_source 4)" : ""));
        out.grids["elevation"] = std::move(elev);
        out.grids[es::kLayer] = std::move(code);
    }

    // --- Vectors -------------------------------------------------------------
    std::size_t n_buildings = 0;
    std::map<std::string, std::size_t> height_from, per_layer, skipped_geometry;
    static const std::vector<std::string> height_names = {"height", "measuredheight", "building:height", "bldg_height", "height_m"};
    static const std::vector<std::string> floor_names = {"floors", "building:levels", "levels", "storeys", "storeysaboveground", "num_floors"};
    static const std::vector<std::string> reserved = {"building_id", "height", "floors", "height_source", "source_file", "source_layer"};
    for (auto& v : vectors) {
        CapturedErrors err;
        const std::string driver = GDALGetDriverShortName(GDALGetDatasetDriver(v.ds.get()));
        std::vector<std::string> wanted = o.layers;
        std::string where = o.where;
        if (wanted.empty() && driver == "OSM") {  // OpenStreetMap: the building polygons
            wanted = {"multipolygons"};
            if (where.empty()) where = "building IS NOT NULL";
        }
        for (const auto& w : wanted)
            if (!GDALDatasetGetLayerByName(v.ds.get(), w.c_str()))
                throw OptionError("gdal: option layer: " + v.path + " has no layer '" + w + "'");
        for (int li = 0; li < GDALDatasetGetLayerCount(v.ds.get()); ++li) {
            OGRLayerH L = GDALDatasetGetLayer(v.ds.get(), li);
            const std::string lname = OGR_L_GetName(L);
            if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), lname) == wanted.end()) continue;
            if (!where.empty() && OGR_L_SetAttributeFilter(L, where.c_str()) != OGRERR_NONE)
                throw OptionError("gdal: option where: '" + where + "' on layer " + lname + ": " + err.last());
            OGRSpatialReferenceH ls = OGR_L_GetSpatialRef(L);
            Srs src = ls ? srs_clone(ls) : srs_from_epsg(o.source_epsg);
            if (!src) throw InputError(v.path + ": layer " + lname + " has no CRS; give --gdal.source-crs EPSG:N");
            using Ct = std::unique_ptr<void, void (*)(OGRCoordinateTransformationH)>;
            Ct ct(OCTNewCoordinateTransformation(src.get(), dst_srs.get()),
                  [](OGRCoordinateTransformationH h) { if (h) OCTDestroyCoordinateTransformation(h); });
            if (!ct) throw InputError(v.path + ": layer " + lname + ": no transformation to EPSG:" + std::to_string(target) + ": " + err.last());
            OGRFeatureDefnH defn = OGR_L_GetLayerDefn(L);
            const int nf = OGR_FD_GetFieldCount(defn);
            // Which field holds the height and the floors.
            const auto find_field = [&](const std::string& given, const std::vector<std::string>& names, const char* what) {
                if (!given.empty()) {
                    const int k = OGR_FD_GetFieldIndex(defn, given.c_str());
                    if (k < 0 && lower(given) != "other_tags")
                        throw OptionError("gdal: option " + std::string(what) + ": layer " + lname + " of " + v.path + " has no field '" + given + "'");
                    return k;
                }
                for (const auto& n : names)
                    for (int k = 0; k < nf; ++k)
                        if (lower(OGR_Fld_GetNameRef(OGR_FD_GetFieldDefn(defn, k))) == n) return k;
                return -1;
            };
            const int hf = find_field(o.height_attribute, height_names, "height-attribute");
            const int ff = find_field(o.floors_attribute, floor_names, "floors-attribute");
            const int tags = OGR_FD_GetFieldIndex(defn, "other_tags");
            OGR_L_ResetReading(L);
            std::size_t count = 0;
            for (OGRFeatureH f; (f = OGR_L_GetNextFeature(L)) != nullptr; OGR_F_Destroy(f)) {
                OGRGeometryH g0 = OGR_F_GetGeometryRef(f);
                if (!g0) continue;
                OGRGeometryH g = OGR_G_GetLinearGeometry(g0, 0, nullptr);  // curves to lines
                if (OGR_G_Transform(g, ct.get()) != OGRERR_NONE) {
                    OGR_G_DestroyGeometry(g);
                    throw InputError(v.path + ": layer " + lname + ": feature " + std::to_string(OGR_F_GetFID(f)) +
                                     " cannot be transformed to EPSG:" + std::to_string(target) + ": " + err.last());
                }
                const OGRwkbGeometryType gt = wkbFlatten(OGR_G_GetGeometryType(g));
                // Attributes, typed; names that are ours get "src_".
                std::map<std::string, AttributeValue> attrs;
                for (int k = 0; k < nf; ++k) {
                    OGRFieldDefnH fd = OGR_FD_GetFieldDefn(defn, k);
                    std::string name = OGR_Fld_GetNameRef(fd);
                    if (std::find(reserved.begin(), reserved.end(), lower(name)) != reserved.end()) name = "src_" + name;
                    if (!OGR_F_IsFieldSetAndNotNull(f, k)) {
                        attrs[name] = std::monostate{};
                        continue;
                    }
                    switch (OGR_Fld_GetType(fd)) {
                        case OFTInteger:
                        case OFTInteger64: attrs[name] = std::int64_t(OGR_F_GetFieldAsInteger64(f, k)); break;
                        case OFTReal: attrs[name] = OGR_F_GetFieldAsDouble(f, k); break;
                        default: attrs[name] = std::string(OGR_F_GetFieldAsString(f, k)); break;
                    }
                }
                const auto text_of = [&](int k) -> std::optional<std::string> {
                    if (k < 0 || !OGR_F_IsFieldSetAndNotNull(f, k)) return std::nullopt;
                    return std::string(OGR_F_GetFieldAsString(f, k));
                };
                std::optional<double> h, fl;
                std::string hsrc;
                if (auto t = text_of(hf)) h = leading_number(*t), hsrc = "attribute " + std::string(OGR_Fld_GetNameRef(OGR_FD_GetFieldDefn(defn, hf)));
                if (auto t = text_of(ff)) fl = leading_number(*t);
                if (auto t = text_of(tags)) {  // OSM keys that are not fields
                    if (!h && (o.height_attribute.empty() || o.height_attribute == "other_tags"))
                        if (auto hv = hstore_value(*t, "height")) h = leading_number(*hv), hsrc = "other_tags height";
                    if (!fl && (o.floors_attribute.empty() || o.floors_attribute == "other_tags"))
                        if (auto fv = hstore_value(*t, "building:levels")) fl = leading_number(*fv);
                }
                const bool polygon = gt == wkbPolygon || gt == wkbMultiPolygon;
                if (polygon && o.polygons_as_buildings) {
                    AttributeValue height = std::monostate{}, floors = std::monostate{};
                    std::string src;
                    if (fl && *fl > 0 && *fl < 1000) floors = std::int64_t(std::llround(*fl));
                    if (h && *h > 0 && *h < 10000) height = *h, src = hsrc;
                    else if (fl && *fl > 0 && *fl < 1000) height = std::round(*fl) * o.storey_height, src = "floors";
                    ++height_from[src.empty() ? "none" : src];
                    const int parts = gt == wkbPolygon ? 1 : OGR_G_GetGeometryCount(g);
                    for (int p = 0; p < parts; ++p) {
                        OGRGeometryH poly = gt == wkbPolygon ? g : OGR_G_GetGeometryRef(g, p);
                        Feature out_f;
                        out_f.cls = "building";
                        for (int r = 0; r < OGR_G_GetGeometryCount(poly); ++r) {
                            OGRGeometryH ring = OGR_G_GetGeometryRef(poly, r);
                            Ring rr;
                            for (int k = 0; k < OGR_G_GetPointCount(ring); ++k) {
                                Node n{OGR_G_GetX(ring, k), OGR_G_GetY(ring, k)};
                                if (OGR_G_GetCoordinateDimension(ring) == 3) n.z = OGR_G_GetZ(ring, k);
                                rr.push_back(n);
                            }
                            if ((signed_area(rr) > 0) != (r == 0)) std::reverse(rr.begin(), rr.end());
                            out_f.parts.push_back(std::move(rr));
                        }
                        if (out_f.parts.empty() || out_f.parts[0].size() < 3) continue;
                        out_f.attributes = attrs;
                        out_f.attributes["building_id"] = std::int64_t(++n_buildings);
                        out_f.attributes["height"] = height;
                        out_f.attributes["floors"] = floors;
                        out_f.attributes["height_source"] = src.empty() ? AttributeValue{} : AttributeValue(src);
                        out_f.attributes["source_layer"] = lname;
                        out_f.attributes["source_file"] = v.path;
                        out.shape("buildings", GeometryType::Polygon).features.push_back(std::move(out_f));
                        ++count;
                    }
                } else {
                    // Points, lines (and polygons with --gdal.polygons shapes) into a layer of their own name.
                    GeometryType kind;
                    if (gt == wkbPoint || gt == wkbMultiPoint) kind = GeometryType::Point;
                    else if (gt == wkbLineString || gt == wkbMultiLineString) kind = GeometryType::Polyline;
                    else if (polygon) kind = GeometryType::Polygon;
                    else {
                        ++skipped_geometry[OGRGeometryTypeToName(gt)];
                        OGR_G_DestroyGeometry(g);
                        continue;
                    }
                    const auto add_ring = [](OGRGeometryH r) {
                        Ring rr;
                        for (int k = 0; k < OGR_G_GetPointCount(r); ++k) {
                            Node n{OGR_G_GetX(r, k), OGR_G_GetY(r, k)};
                            if (OGR_G_GetCoordinateDimension(r) == 3) n.z = OGR_G_GetZ(r, k);
                            rr.push_back(n);
                        }
                        return rr;
                    };
                    const int parts = (gt == wkbPoint || gt == wkbLineString || gt == wkbPolygon) ? 1 : OGR_G_GetGeometryCount(g);
                    std::string layer = lname;
                    for (auto& c : layer)
                        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
                    ShapeLayer& SL = out.shape(layer, kind);
                    if (SL.geometry != kind) {
                        ++skipped_geometry[std::string("mixed in ") + lname];
                        OGR_G_DestroyGeometry(g);
                        continue;
                    }
                    for (int p = 0; p < parts; ++p) {
                        OGRGeometryH part = parts == 1 && (gt == wkbPoint || gt == wkbLineString || gt == wkbPolygon) ? g : OGR_G_GetGeometryRef(g, p);
                        Feature out_f;
                        out_f.cls = layer;
                        if (kind == GeometryType::Polygon)
                            for (int r = 0; r < OGR_G_GetGeometryCount(part); ++r) out_f.parts.push_back(add_ring(OGR_G_GetGeometryRef(part, r)));
                        else
                            out_f.parts.push_back(add_ring(part));
                        out_f.attributes = attrs;
                        out_f.attributes["source_file"] = v.path;
                        SL.features.push_back(std::move(out_f));
                        ++count;
                    }
                }
                OGR_G_DestroyGeometry(g);
            }
            per_layer[lname] += count;
        }
    }
    for (auto& [name, L] : out.shapes) {
        harmonize_attribute_types(L);
        std::map<std::string, bool> keys;
        for (const auto& f : L.features)
            for (const auto& [k, v] : f.attributes) keys[k] = true;
        for (auto& f : L.features)
            for (const auto& [k, v] : keys) f.attributes.emplace(k, std::monostate{});
    }
    if (!vectors.empty()) {
        std::string hs;
        for (const auto& [k, n] : height_from) hs += (hs.empty() ? "" : ", ") + k + " " + with_commas(n);
        std::string ls;
        for (const auto& [k, n] : per_layer) ls += (ls.empty() ? "" : ", ") + k + " " + with_commas(n);
        res.lines.push_back("gdal: " + std::to_string(vectors.size()) + " vector file(s), layers " + ls + "; " +
                            with_commas(n_buildings) + " building footprints" + (hs.empty() ? "" : " (height: " + hs + ")") +
                            " in EPSG:" + std::to_string(target));
        if (!skipped_geometry.empty()) {
            std::string s;
            for (const auto& [k, n] : skipped_geometry) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(n);
            res.lines.push_back("gdal: not read: geometries " + s);
        }
    }
    J["vector"] = {{"files", vectors.size()}, {"layers", per_layer}, {"buildings", n_buildings},
                   {"height_from", height_from}, {"skipped_geometries", skipped_geometry}};
    return res;
}

}  // namespace cmd::gdal
