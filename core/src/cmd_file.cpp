// The CMD file form of a Dataset; layout: cmd_schema/cmd-file.md.
#include "cmdhub/cmd_file.hpp"

#include <cmath>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"

namespace fs = std::filesystem;

namespace cmd {
namespace {

const char* kFormat = "cmdhub CMD";

void check_name(const std::string& what, const std::string& name) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." )
        throw Error(what + " name '" + name + "' cannot be stored (empty or contains '/')");
}

void write_shape(hid_t parent, const ShapeLayer& L) {
    check_name("layer", L.name);
    h5::Handle g = h5::create_group(parent, L.name);
    h5::set_attr(g, "geometry", std::string(to_string(L.geometry)));
    std::vector<double> nodes;
    std::vector<std::uint64_t> part_off{0}, feat_off{0};
    std::vector<std::string> cls;
    nodes.reserve(3 * L.node_count());
    for (const auto& f : L.features) {
        for (const auto& r : f.parts) {
            for (const auto& n : r) {
                nodes.push_back(n.x);
                nodes.push_back(n.y);
                nodes.push_back(n.z);
            }
            part_off.push_back(nodes.size() / 3);
        }
        feat_off.push_back(part_off.size() - 1);
        cls.push_back(f.cls);
    }
    h5::write(g, "nodes", nodes, 3);
    h5::write(g, "part_offsets", part_off);
    h5::write(g, "feature_offsets", feat_off);
    h5::write_strings(g, "class", cls);
    h5::Handle ag = h5::create_group(g, "attributes");
    const std::size_t nf = L.features.size();
    for (const auto& [key, type] : L.schema()) {
        check_name("attribute", key);
        std::vector<std::uint8_t> null(nf, 0);
        h5::Handle sub = h5::create_group(ag, key);
        if (type == AttributeType::Text || type == AttributeType::Null) {
            std::vector<std::string> v(nf);
            for (std::size_t i = 0; i < nf; ++i) {
                auto t = L.features[i].get_text(key);
                if (t) v[i] = *t; else null[i] = 1;
            }
            h5::set_attr(sub, "type", std::string(type == AttributeType::Text ? "text" : "null"));
            h5::write_strings(sub, "values", v);
        } else if (type == AttributeType::Integer) {
            std::vector<std::int64_t> v(nf, 0);
            for (std::size_t i = 0; i < nf; ++i) {
                auto t = L.features[i].get_int(key);
                if (t) v[i] = *t; else null[i] = 1;
            }
            h5::set_attr(sub, "type", std::string("integer"));
            h5::write(sub, "values", v);
        } else {
            std::vector<double> v(nf, 0);
            for (std::size_t i = 0; i < nf; ++i) {
                auto t = L.features[i].get_real(key);
                if (t) v[i] = *t; else null[i] = 1;
            }
            h5::set_attr(sub, "type", std::string("real"));
            h5::write(sub, "values", v);
        }
        h5::write(sub, "null", null);
    }
}

ShapeLayer read_shape(hid_t parent, const std::string& name, const std::string& file) {
    const std::string where = file + ": /shapes/" + name;
    h5::Handle g = h5::open_group(parent, name, file);
    ShapeLayer L;
    L.name = name;
    try {
        L.geometry = geometry_type_from_string(h5::get_attr_string(g, "geometry", where));
    } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
    }
    auto nodes = h5::read<double>(g, "nodes", where, 3);
    auto part_off = h5::read<std::uint64_t>(g, "part_offsets", where);
    auto feat_off = h5::read<std::uint64_t>(g, "feature_offsets", where);
    auto cls = h5::read_strings(g, "class", where);
    const std::size_t nn = nodes.size() / 3;
    auto monotone = [](const std::vector<std::uint64_t>& v, std::size_t last) {
        if (v.empty() || v.front() != 0 || v.back() != last) return false;
        for (std::size_t i = 1; i < v.size(); ++i)
            if (v[i] < v[i - 1]) return false;
        return true;
    };
    if (!monotone(part_off, nn) || feat_off.empty() || !monotone(feat_off, part_off.size() - 1) ||
        cls.size() + 1 != feat_off.size())
        throw InputError(where + ": inconsistent node/part/feature offsets");
    const std::size_t nf = cls.size();
    L.features.resize(nf);
    for (std::size_t i = 0; i < nf; ++i) {
        Feature& f = L.features[i];
        f.cls = cls[i];
        for (auto p = feat_off[i]; p < feat_off[i + 1]; ++p) {
            Ring r;
            r.reserve(part_off[p + 1] - part_off[p]);
            for (auto k = part_off[p]; k < part_off[p + 1]; ++k)
                r.push_back({nodes[3 * k], nodes[3 * k + 1], nodes[3 * k + 2]});
            f.parts.push_back(std::move(r));
        }
    }
    h5::Handle ag = h5::open_group(g, "attributes", where);
    for (const auto& key : h5::children(ag)) {
        const std::string aw = where + "/attributes/" + key;
        h5::Handle sub = h5::open_group(ag, key, aw);
        std::string type = h5::get_attr_string(sub, "type", aw);
        auto null = h5::read<std::uint8_t>(sub, "null", aw);
        if (null.size() != nf) throw InputError(aw + ": has " + std::to_string(null.size()) + " values for " + std::to_string(nf) + " features");
        auto check = [&](std::size_t n) {
            if (n != nf) throw InputError(aw + ": has " + std::to_string(n) + " values for " + std::to_string(nf) + " features");
        };
        if (type == "text" || type == "null") {
            auto v = h5::read_strings(sub, "values", aw);
            check(v.size());
            for (std::size_t i = 0; i < nf; ++i)
                if (!null[i]) L.features[i].attributes[key] = v[i];  // null = absent
        } else if (type == "integer") {
            auto v = h5::read<std::int64_t>(sub, "values", aw);
            check(v.size());
            for (std::size_t i = 0; i < nf; ++i)
                if (!null[i]) L.features[i].attributes[key] = v[i];  // null = absent
        } else if (type == "real") {
            auto v = h5::read<double>(sub, "values", aw);
            check(v.size());
            for (std::size_t i = 0; i < nf; ++i)
                if (!null[i]) L.features[i].attributes[key] = v[i];  // null = absent
        } else {
            throw InputError(aw + ": unknown attribute type '" + type + "'");
        }
    }
    return L;
}

void write_grid(hid_t parent, const GridLayer& G) {
    check_name("grid", G.name);
    if (G.values.size() != G.spec.size())
        throw Error("grid '" + G.name + "': " + std::to_string(G.values.size()) + " values for " +
                    std::to_string(G.spec.nx) + " x " + std::to_string(G.spec.ny) + " cells");
    h5::Handle g = h5::create_group(parent, G.name);
    h5::set_attr(g, "x0", G.spec.x0);
    h5::set_attr(g, "y0", G.spec.y0);
    h5::set_attr(g, "dx", G.spec.dx);
    h5::set_attr(g, "dy", G.spec.dy);
    h5::set_attr(g, "nodata", static_cast<double>(G.nodata));
    h5::set_attr(g, "units", G.units);
    h5::write(g, "values", G.values.data(), G.spec.ny, G.spec.nx);
}

GridLayer read_grid(hid_t parent, const std::string& name, const std::string& file) {
    const std::string where = file + ": /grids/" + name;
    h5::Handle g = h5::open_group(parent, name, file);
    GridLayer G;
    G.name = name;
    G.spec.x0 = h5::get_attr<double>(g, "x0", where);
    G.spec.y0 = h5::get_attr<double>(g, "y0", where);
    G.spec.dx = h5::get_attr<double>(g, "dx", where);
    G.spec.dy = h5::get_attr<double>(g, "dy", where);
    G.nodata = static_cast<float>(h5::get_attr<double>(g, "nodata", where));
    G.units = h5::get_attr_string(g, "units", where);
    if (!(G.spec.dx > 0) || !(G.spec.dy > 0) || !std::isfinite(G.spec.x0) || !std::isfinite(G.spec.y0))
        throw InputError(where + ": cell size must be positive and the origin finite");
    // Shape read from the dataset itself: rows = ny, columns = nx.
    h5::Handle ds(H5Dopen2(g, "values", H5P_DEFAULT));
    if (!ds.valid()) throw InputError(where + ": missing dataset 'values'");
    h5::Handle space(H5Dget_space(ds));
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(space) != 2) throw InputError(where + ": 'values' is not 2-D");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::size_t rows = 0;
    G.values = h5::read<float>(g, "values", where, dims[1], &rows);
    G.spec.ny = rows;
    G.spec.nx = dims[1];
    return G;
}

}  // namespace

void write_cmd_file(const Dataset& d, const fs::path& path) {
    AtomicOutput out;
    auto tmp = out.add(path);
    {
        h5::Handle f = h5::create_file(tmp);
        h5::set_attr(f, "format", std::string(kFormat));
        h5::set_attr(f, "schema_version", static_cast<std::int32_t>(kCmdSchemaVersion));
        h5::set_attr(f, "crs_epsg", static_cast<std::int32_t>(d.meta.crs_epsg));
        h5::set_attr(f, "units", d.meta.units);
        h5::Handle m = h5::create_group(f, "metadata");
        std::vector<std::string> src, plug, opt, keys, vals;
        for (const auto& p : d.meta.provenance) {
            src.push_back(p.source);
            plug.push_back(p.plugin);
            opt.push_back(p.options);
        }
        for (const auto& [k, v] : d.meta.extra) {
            keys.push_back(k);
            vals.push_back(v);
        }
        h5::Handle pg = h5::create_group(m, "provenance");
        h5::write_strings(pg, "source", src);
        h5::write_strings(pg, "plugin", plug);
        h5::write_strings(pg, "options", opt);
        h5::Handle eg = h5::create_group(m, "extra");
        h5::write_strings(eg, "keys", keys);
        h5::write_strings(eg, "values", vals);
        h5::Handle sg = h5::create_group(f, "shapes");
        for (const auto& [name, L] : d.shapes) {
            if (name != L.name) throw Error("shape layer stored as '" + name + "' is named '" + L.name + "'");
            write_shape(sg, L);
        }
        h5::Handle gg = h5::create_group(f, "grids");
        for (const auto& [name, G] : d.grids) {
            if (name != G.name) throw Error("grid layer stored as '" + name + "' is named '" + G.name + "'");
            write_grid(gg, G);
        }
        if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) throw Error(path.string() + ": cannot write");
    }
    out.commit();
}

Dataset read_cmd_file(const fs::path& path) {
    const std::string file = path.string();
    h5::Handle f = h5::open_file(path);
    if (!h5::has_attr(f, "format") || h5::get_attr_string(f, "format", file) != kFormat)
        throw InputError(file + ": not a CMD file (no 'format = " + std::string(kFormat) + "' attribute)");
    int v = h5::get_attr<std::int32_t>(f, "schema_version", file);
    if (v > kCmdSchemaVersion || v < 1)
        throw InputError(file + ": CMD schema version " + std::to_string(v) + ", but this cmdhub reads versions 1 to " +
                         std::to_string(kCmdSchemaVersion) + "; use a newer cmdhub");
    Dataset d;
    d.meta.crs_epsg = h5::get_attr<std::int32_t>(f, "crs_epsg", file);
    d.meta.units = h5::get_attr_string(f, "units", file);
    h5::Handle pg = h5::open_group(f, "metadata/provenance", file);
    auto src = h5::read_strings(pg, "source", file), plug = h5::read_strings(pg, "plugin", file),
         opt = h5::read_strings(pg, "options", file);
    if (plug.size() != src.size() || opt.size() != src.size()) throw InputError(file + ": inconsistent provenance");
    for (std::size_t i = 0; i < src.size(); ++i) d.meta.provenance.push_back({src[i], plug[i], opt[i]});
    h5::Handle eg = h5::open_group(f, "metadata/extra", file);
    auto keys = h5::read_strings(eg, "keys", file), vals = h5::read_strings(eg, "values", file);
    if (keys.size() != vals.size()) throw InputError(file + ": inconsistent metadata/extra");
    for (std::size_t i = 0; i < keys.size(); ++i) d.meta.extra[keys[i]] = vals[i];
    h5::Handle sg = h5::open_group(f, "shapes", file);
    for (const auto& name : h5::children(sg)) d.shapes[name] = read_shape(sg, name, file);
    h5::Handle gg = h5::open_group(f, "grids", file);
    for (const auto& name : h5::children(gg)) d.grids[name] = read_grid(gg, name, file);
    return d;
}

}  // namespace cmd
