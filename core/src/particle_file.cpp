// Particle city model and snapshots; layout: cmd_schema/particle-file.md.
#include "cmdhub/particle_file.hpp"

#include <fstream>
#include <sstream>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"

namespace fs = std::filesystem;

namespace cmd {

void ParticleData::reserve(std::size_t n) {
    x.reserve(n); y.reserve(n); z.reserve(n);
    kind.reserve(n); id.reserve(n); group.reserve(n);
}

void ParticleData::push(double px, double py, double pz, std::uint8_t k, std::uint64_t pid, std::int32_t g) {
    x.push_back(px); y.push_back(py); z.push_back(pz);
    kind.push_back(k); id.push_back(pid); group.push_back(g);
}

namespace {
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
    std::vector<double> v(3 * a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        v[3 * i] = a[i];
        v[3 * i + 1] = b[i];
        v[3 * i + 2] = c[i];
    }
    return v;
}
void split(const std::vector<double>& v, std::vector<double>& a, std::vector<double>& b, std::vector<double>& c) {
    std::size_t n = v.size() / 3;
    a.resize(n); b.resize(n); c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = v[3 * i];
        b[i] = v[3 * i + 1];
        c[i] = v[3 * i + 2];
    }
}
}  // namespace

std::string particle_xdmf(const std::string& h5, std::size_t n, bool solver_fields) {
    std::ostringstream o;
    auto item = [&](const char* field, const char* type, int prec, std::size_t cols) {
        o << "        <DataItem Dimensions=\"" << n;
        if (cols > 1) o << " " << cols;
        o << "\" NumberType=\"" << type << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << h5
          << ":/particles/" << field << "</DataItem>\n";
    };
    auto attr = [&](const char* name, const char* field, const char* type, int prec, std::size_t cols) {
        o << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << (cols > 1 ? "Vector" : "Scalar")
          << "\" Center=\"Node\">\n";
        item(field, type, prec, cols);
        o << "      </Attribute>\n";
    };
    o << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
    o << "      <Geometry GeometryType=\"XYZ\">\n";
    item("position", "Float", 8, 3);
    o << "      </Geometry>\n";
    attr("kind", "kind", "UChar", 1, 1);
    attr("id", "id", "UInt", 8, 1);
    attr("group", "group", "Int", 4, 1);
    if (solver_fields) {
        attr("velocity", "velocity", "Float", 8, 3);
        attr("density", "density", "Float", 8, 1);
        attr("pressure", "pressure", "Float", 8, 1);
    }
    return o.str();
}

static void write_text_atomic(const fs::path& path, const std::string& text) {
    AtomicOutput out;
    auto tmp = out.add(path);
    std::ofstream f(tmp);
    f << text;
    f.close();
    if (!f) throw Error(path.string() + ": cannot write");
    out.commit();
}

void write_particle_file(const fs::path& path, const ParticleData& p, const ParticleAttributes& a) {
    const std::size_t n = p.size();
    if (p.y.size() != n || p.z.size() != n || p.kind.size() != n || p.id.size() != n || p.group.size() != n)
        throw Error(path.string() + ": particle fields of different lengths");
    const bool sf = p.has_solver_fields();
    if (sf && (p.vx.size() != n || p.vy.size() != n || p.vz.size() != n || p.density.size() != n ||
               p.pressure.size() != n))
        throw Error(path.string() + ": solver fields of different lengths");
    AtomicOutput out;
    auto tmp = out.add(path);
    auto xmf_tmp = out.add(fs::path(path.string() + ".xmf"));
    {
        h5::Handle f = h5::create_file(tmp);
        h5::set_attr(f, "format", std::string("cmdhub particles"));
        h5::set_attr(f, "schema_version", static_cast<std::int32_t>(kParticleSchemaVersion));
        h5::set_attr(f, "d0", a.d0);
        h5::set_attr(f, "n0", static_cast<std::int32_t>(a.n0));
        h5::set_attr(f, "smoothing_length", a.smoothing_length);
        h5::set_attr(f, "crs_epsg", static_cast<std::int32_t>(a.crs_epsg));
        h5::set_attr(f, "time", a.time);
        h5::set_attr(f, "step", a.step);
        h5::Handle g = h5::create_group(f, "particles");
        h5::write(g, "position", interleave(p.x, p.y, p.z), 3);
        h5::write(g, "kind", p.kind);
        h5::write(g, "id", p.id);
        h5::write(g, "group", p.group);
        if (sf) {
            h5::write(g, "velocity", interleave(p.vx, p.vy, p.vz), 3);
            h5::write(g, "density", p.density);
            h5::write(g, "pressure", p.pressure);
        }
        if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) throw Error(path.string() + ": cannot write");
    }
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
      << "      <Time Value=\"" << a.time << "\"/>\n"
      << particle_xdmf(path.filename().string(), n, sf) << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    {
        std::ofstream xf(xmf_tmp);
        xf << x.str();
        if (!xf) throw Error(path.string() + ".xmf: cannot write");
    }
    out.commit();
}

ParticleData read_particle_file(const fs::path& path, ParticleAttributes* a) {
    const std::string file = path.string();
    h5::Handle f = h5::open_file(path);
    if (!h5::has_attr(f, "format") || h5::get_attr_string(f, "format", file) != "cmdhub particles")
        throw InputError(file + ": not a cmdhub particle file");
    int v = h5::get_attr<std::int32_t>(f, "schema_version", file);
    if (v < 1 || v > kParticleSchemaVersion)
        throw InputError(file + ": particle schema version " + std::to_string(v) + ", but this cmdhub reads 1 to " +
                         std::to_string(kParticleSchemaVersion));
    if (a) {
        a->d0 = h5::get_attr<double>(f, "d0", file);
        a->n0 = h5::get_attr<std::int32_t>(f, "n0", file);
        a->smoothing_length = h5::get_attr<double>(f, "smoothing_length", file);
        a->crs_epsg = h5::get_attr<std::int32_t>(f, "crs_epsg", file);
        a->time = h5::get_attr<double>(f, "time", file);
        a->step = h5::get_attr<std::int64_t>(f, "step", file);
    }
    h5::Handle g = h5::open_group(f, "particles", file);
    ParticleData p;
    split(h5::read<double>(g, "position", file, 3), p.x, p.y, p.z);
    const std::size_t n = p.x.size();
    p.kind = h5::read<std::uint8_t>(g, "kind", file);
    p.id = h5::read<std::uint64_t>(g, "id", file);
    p.group = h5::read<std::int32_t>(g, "group", file);
    if (p.kind.size() != n || p.id.size() != n || p.group.size() != n)
        throw InputError(file + ": particle fields of different lengths");
    if (h5::exists(g, "density")) {
        split(h5::read<double>(g, "velocity", file, 3), p.vx, p.vy, p.vz);
        p.density = h5::read<double>(g, "density", file);
        p.pressure = h5::read<double>(g, "pressure", file);
        if (p.vx.size() != n || p.density.size() != n || p.pressure.size() != n)
            throw InputError(file + ": solver fields of different lengths");
    }
    return p;
}

void write_xdmf_series(const fs::path& path, const std::vector<SnapshotEntry>& snaps, bool sf) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : snaps) {
        x << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n      <Time Value=\"" << s.time << "\"/>\n"
          << particle_xdmf(s.h5_name, s.n, sf) << "    </Grid>\n";
    }
    x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    write_text_atomic(path, x.str());
}

}  // namespace cmd
