// One GeoJSON file per Shape layer: <output>/<layer>.geojson. Coordinates are
// in the dataset's CRS (metres, x = east, y = north), which is named with the
// pre-RFC 7946 "crs" member that GDAL/QGIS honour (RFC 7946 itself allows only
// WGS 84; projected coordinates are what engineers need here).
#include <charconv>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/crs.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/plugin.hpp"

namespace fs = std::filesystem;

namespace {

void put_number(std::string& s, double v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
    s.append(buf, r.ptr);
}

class GeojsonWriter : public cmd::Writer {
    bool write_z_ = true;

    void declare_options(cmd::OptionSet& o) override {
        o.add("z", "write z as the third coordinate where nodes have one", write_z_, true);
    }

    void position(std::string& s, const cmd::Node& n, const std::string& where) const {
        if (!std::isfinite(n.x) || !std::isfinite(n.y))
            throw cmd::Error(where + ": coordinate is not finite");
        s += '[';
        put_number(s, n.x);
        s += ',';
        put_number(s, n.y);
        if (write_z_ && n.has_z()) {
            s += ',';
            put_number(s, n.z);
        }
        s += ']';
    }
    void ring(std::string& s, const cmd::Ring& r, bool close, const std::string& where) const {
        s += '[';
        for (std::size_t i = 0; i < r.size(); ++i) {
            if (i) s += ',';
            position(s, r[i], where);
        }
        if (close && !r.empty() && !cmd::is_closed(r)) {  // GeoJSON rings must repeat the first position
            s += ',';
            position(s, r.front(), where);
        }
        s += ']';
    }

    std::string geometry(const cmd::ShapeLayer& L, const cmd::Feature& f, const std::string& where) const {
        std::string s;
        if (f.parts.empty()) return "null";
        switch (L.geometry) {
            case cmd::GeometryType::Point:
                if (f.parts.size() == 1 && f.parts[0].size() == 1) {
                    s = "{\"type\":\"Point\",\"coordinates\":";
                    position(s, f.parts[0][0], where);
                } else {
                    s = "{\"type\":\"MultiPoint\",\"coordinates\":[";
                    bool first = true;
                    for (const auto& p : f.parts)
                        for (const auto& n : p) {
                            if (!first) s += ',';
                            first = false;
                            position(s, n, where);
                        }
                    s += ']';
                }
                break;
            case cmd::GeometryType::Polyline:
                if (f.parts.size() == 1) {
                    s = "{\"type\":\"LineString\",\"coordinates\":";
                    ring(s, f.parts[0], false, where);
                } else {
                    s = "{\"type\":\"MultiLineString\",\"coordinates\":[";
                    for (std::size_t i = 0; i < f.parts.size(); ++i) {
                        if (i) s += ',';
                        ring(s, f.parts[i], false, where);
                    }
                    s += ']';
                }
                break;
            case cmd::GeometryType::Polygon:
                s = "{\"type\":\"Polygon\",\"coordinates\":[";
                for (std::size_t i = 0; i < f.parts.size(); ++i) {
                    if (f.parts[i].size() < 3) throw cmd::Error(where + ": polygon ring with fewer than 3 nodes");
                    if (i) s += ',';
                    ring(s, f.parts[i], true, where);
                }
                s += ']';
                break;
        }
        s += '}';
        return s;
    }

    void do_write(const cmd::Dataset& d, const fs::path& out, cmd::Context& ctx) override {
        if (d.shapes.empty()) throw cmd::Error("the data has no shape layers to write as GeoJSON");
        if (fs::exists(out) && !fs::is_directory(out)) throw cmd::Error(out.string() + ": exists and is not a folder");
        cmd::AtomicOutput files;
        for (const auto& [name, L] : d.shapes) {
            L.schema();  // throws if an attribute mixes text and numbers
            std::ofstream f(files.add(out / (name + ".geojson")), std::ios::binary);
            f << "{\"type\":\"FeatureCollection\",\"name\":" << nlohmann::json(name).dump();
            if (d.meta.crs_epsg > 0)
                f << ",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"" << cmd::crs_urn(d.meta.crs_epsg)
                  << "\"}}";
            f << ",\"features\":[\n";
            for (std::size_t i = 0; i < L.features.size(); ++i) {
                const auto& ft = L.features[i];
                nlohmann::json props = nlohmann::json::object();
                props["class"] = ft.cls;
                for (const auto& [k, v] : ft.attributes) {
                    if (auto p = std::get_if<std::int64_t>(&v)) props[k] = *p;
                    else if (auto q = std::get_if<double>(&v)) props[k] = std::isfinite(*q) ? nlohmann::json(*q) : nlohmann::json();
                    else if (auto t = std::get_if<std::string>(&v)) props[k] = *t;
                    else props[k] = nullptr;
                }
                const std::string where = "layer '" + name + "' feature " + std::to_string(i);
                f << (i ? ",\n" : "") << "{\"type\":\"Feature\",\"properties\":"
                  << props.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                  << ",\"geometry\":" << geometry(L, ft, where) << "}";
            }
            f << "\n]}\n";
            f.close();
            if (!f) throw cmd::Error((out / (name + ".geojson")).string() + ": cannot write");
        }
        files.commit();
        ctx.report.json["geojson"] = {{"files", d.shapes.size()}, {"crs_epsg", d.meta.crs_epsg}};
    }
};

}  // namespace

CMD_PLUGIN(GeojsonWriter, cmd::PluginKind::Writer, "geojson", "1.0.0",
           "Shape layers as GeoJSON, <output>/<layer>.geojson, in the dataset CRS (named for GDAL/QGIS)", {})
