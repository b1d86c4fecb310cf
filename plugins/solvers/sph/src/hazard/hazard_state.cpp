// The hazard recorder's state file (hazard_checkpoint_<step>.h5): what a
// checkpoint keeps of the maps, force and gauge series and their schedule, so
// that a continued run writes the uninterrupted run's hazard outputs
// (docs/hazard.md, "Over a restart"), and the checks that the continued case
// records the same way.
#include "hazard/hazard_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cmdhub/atomic_output.hpp"
#include "cmdhub/error.hpp"
#include "cmdhub/h5.hpp"
#include "cmdhub/text.hpp"

namespace fs = std::filesystem;

namespace cmd::sph {

namespace {

constexpr const char* kStateFormat = "cmdhub sph hazard state";
// 2: the ground's offset, the wet depth and the maximum run-up of the maps,
// pressure sensors, intervals that may change; 1 (read too): before them.
constexpr std::int64_t kStateVersion = 2;

std::string num(double v) { return to_text(v, 10); }

std::string spec_text(const GridSpec& s) {
    return std::to_string(s.nx) + " x " + std::to_string(s.ny) + " cells of " + num(s.dx) + " x " + num(s.dy) +
           " m from (" + num(s.x0) + ", " + num(s.y0) + ")";
}

void put_spec(hid_t g, const std::string& prefix, const GridSpec& s) {
    h5::set_attr(g, prefix + "x0", s.x0);
    h5::set_attr(g, prefix + "y0", s.y0);
    h5::set_attr(g, prefix + "dx", s.dx);
    h5::set_attr(g, prefix + "dy", s.dy);
    h5::set_attr(g, prefix + "nx", static_cast<std::uint64_t>(s.nx));
    h5::set_attr(g, prefix + "ny", static_cast<std::uint64_t>(s.ny));
}

GridSpec get_spec(hid_t g, const std::string& prefix, const std::string& where) {
    GridSpec s;
    s.x0 = h5::get_attr<double>(g, prefix + "x0", where);
    s.y0 = h5::get_attr<double>(g, prefix + "y0", where);
    s.dx = h5::get_attr<double>(g, prefix + "dx", where);
    s.dy = h5::get_attr<double>(g, prefix + "dy", where);
    s.nx = h5::get_attr<std::uint64_t>(g, prefix + "nx", where);
    s.ny = h5::get_attr<std::uint64_t>(g, prefix + "ny", where);
    return s;
}

// NaN-aware bitwise equality of two grounds.
std::size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) n += !(a[k] == b[k] || (std::isnan(a[k]) && std::isnan(b[k])));
    return n;
}

}  // namespace

void HazardRecorder::save(const fs::path& file) const {
    if (comm_.rank() != 0) return;
    AtomicOutput ao;
    {
        h5::Handle f = h5::create_file(ao.add(file));
        h5::set_attr(f, "format", std::string(kStateFormat));
        h5::set_attr(f, "version", kStateVersion);
        h5::set_attr(f, "started", std::int64_t{started_});
        h5::set_attr(f, "d0", d0_);
        h5::set_attr(f, "time_first", t_first_);
        h5::set_attr(f, "time_last", t_last_);
        h5::set_attr(f, "hazard_last", hazard_clock_.last);
        h5::set_attr(f, "hazard_next", hazard_clock_.next);
        h5::set_attr(f, "gauge_last", gauge_clock_.last);
        h5::set_attr(f, "gauge_next", gauge_clock_.next);
        h5::set_attr(f, "sensor_last", sensor_clock_.last);
        h5::set_attr(f, "sensor_next", sensor_clock_.next);
        // The settings the state was recorded with (restore() checks them).
        // Intervals: 0 every step, -1 at the start and the end only.
        h5::set_attr(f, "hazard.grid", cfg_.hazard_grid.value_or(""));
        h5::set_attr(f, "hazard.grid_layer", cfg_.hazard_grid_layer);
        h5::set_attr(f, "hazard.every", cfg_.hazard_interval());
        h5::set_attr(f, "hazard.arrival_depth", cfg_.hazard_arrival_depth);
        h5::set_attr(f, "hazard.forces", std::int64_t{cfg_.hazard_forces});
        h5::set_attr(f, "probes.file", cfg_.probes_file.value_or(""));
        h5::set_attr(f, "probes.radius", cfg_.probes_radius.value_or(-1.0));  // -1: not given
        h5::set_attr(f, "gauge_every", cfg_.gauge_interval());
        h5::set_attr(f, "sensors.file", cfg_.sensors_file.value_or(""));
        h5::set_attr(f, "sensor_every", cfg_.sensor_interval());
        if (maps_) {
            h5::Handle g = h5::create_group(f, "maps");
            put_spec(g, "", maps_->spec());
            put_spec(g, "grid_", elevation_.spec);
            const HazardMaps::Saved m = maps_->saved();
            h5::set_attr(g, "samples", static_cast<std::uint64_t>(m.samples));
            h5::set_attr(g, "ground_offset", maps_->ground().offset);
            h5::set_attr(g, "wet_depth", maps_->settings().wet_depth);
            h5::set_attr(g, "runup_found", std::int64_t{m.runup.found});
            h5::write(g, "runup", std::vector<double>{m.runup.height, m.runup.x, m.runup.y, m.runup.time});
            h5::write(g, "ground", maps_->ground().surface);
            h5::write(g, "max_depth", m.max_depth);
            h5::write(g, "max_speed", m.max_speed);
            h5::write(g, "arrival_time", m.arrival);
            h5::write(g, "in_model", m.in_model);
        }
        if (forces_) {
            h5::Handle g = h5::create_group(f, "forces");
            h5::write(g, "ids", forces_->ids());
            h5::write(g, "times", forces_->times());
            std::vector<double> series, peaks;
            for (const auto& row : forces_->series()) series.insert(series.end(), row.begin(), row.end());
            for (const auto& p : forces_->peaks()) peaks.insert(peaks.end(), {p.force, p.time, p.fx, p.fy, p.fz, p.max_up});
            h5::write(g, "series", series);  // fx, fy, fz per building per sample
            h5::write(g, "peaks", peaks, 6);  // force, time, fx, fy, fz, max_up per building
        }
        if (!gauges_.empty()) {
            h5::Handle g = h5::create_group(f, "gauges");
            std::vector<std::string> names;
            std::vector<double> xy, samples;
            for (const auto& p : gauges_) {
                names.push_back(p.name);
                xy.insert(xy.end(), {p.x, p.y});
            }
            for (const auto& row : gauge_s_)
                for (const auto& v : row) samples.insert(samples.end(), {v.depth, v.vx, v.vy, v.vz});
            h5::write_strings(g, "names", names);
            h5::write(g, "xy", xy, 2);
            h5::write(g, "times", gauge_t_);
            h5::write(g, "samples", samples);  // depth, vx, vy, vz per gauge per sample
        }
        if (!sensors_.empty()) {
            h5::Handle g = h5::create_group(f, "sensors");
            std::vector<std::string> names;
            std::vector<double> xyz, samples;
            for (const auto& p : sensors_) {
                names.push_back(p.name);
                xyz.insert(xyz.end(), {p.x, p.y, p.z});
            }
            for (const auto& row : sensor_s_)
                for (const auto& v : row) samples.insert(samples.end(), {v.fluid, v.wall, v.wet ? 1.0 : 0.0});
            h5::write_strings(g, "names", names);
            h5::write(g, "xyz", xyz, 3);
            h5::write(g, "times", sensor_t_);
            h5::write(g, "samples", samples);  // p_fluid, p_wall, wet per sensor per sample
        }
    }  // closed before the rename
    ao.commit();
}

void HazardRecorder::restore(const fs::path& file, const std::string& checkpoint) {
    const std::string where = file.string();
    h5::Handle f;
    try {
        f = h5::open_file(file);
    } catch (const InputError& e) {
        throw InputError(checkpoint + ": its hazard state " + e.what());
    }
    if (!h5::has_attr(f, "format") || h5::get_attr_string(f, "format", where) != kStateFormat)
        throw InputError(where + ": not a cmdhub sph hazard state (named by " + checkpoint + ")");
    const auto version = h5::get_attr<std::int64_t>(f, "version", where);
    if (version != 1 && version != kStateVersion)
        throw InputError(where + ": hazard state version " + std::to_string(version) + ", this solver reads 1 and " +
                         std::to_string(kStateVersion));
    if (h5::get_attr<std::int64_t>(f, "started", where) == 0) return;  // nothing recorded yet
    auto mismatch = [&](const std::string& what) {
        return InputError(checkpoint + ": the case's hazard settings differ from the checkpoint's: " + what +
                          "; restore the setting, or set restart.hazard = afresh to start the hazard outputs afresh");
    };
    auto was_text = [&](const char* key) { return h5::get_attr_string(f, key, where); };
    auto was_real = [&](const char* key) { return h5::get_attr<double>(f, key, where); };
    auto changed = [&](const std::string& key, const std::string& now, const std::string& was) {
        return mismatch(key + " is " + now + ", was " + was);
    };
    auto quoted = [](const std::string& s) { return "'" + s + "'"; };

    const bool had_maps = h5::exists(f, "maps"), had_gauges = h5::exists(f, "gauges"),
               had_sensors = h5::exists(f, "sensors");
    const bool had_forces = h5::get_attr<std::int64_t>(f, "hazard.forces", where) != 0;
    if (had_maps != want_maps_)
        throw want_maps_ ? mismatch("hazard.grid is " + quoted(*cfg_.hazard_grid) + ", the checkpoint has no maps")
                         : mismatch("hazard.grid is not given, the checkpoint has maps of " +
                                    quoted(was_text("hazard.grid")));
    if (had_forces != cfg_.hazard_forces)
        throw changed("hazard.forces", cfg_.hazard_forces ? "true" : "false", had_forces ? "true" : "false");
    if (had_gauges != !gauges_.empty())
        throw gauges_.empty() ? mismatch("probes.file is not given, the checkpoint has the gauges of " +
                                         quoted(was_text("probes.file")))
                              : mismatch("probes.file is " + quoted(*cfg_.probes_file) + ", the checkpoint has no gauges");
    if (had_sensors != !sensors_.empty())
        throw sensors_.empty() ? mismatch("sensors.file is not given, the checkpoint has the sensors of " +
                                          quoted(was_text("sensors.file")))
                               : mismatch("sensors.file is " + quoted(*cfg_.sensors_file) + ", the checkpoint has no sensors");
    auto interval_text = [](double e) { return e > 0 ? num(e) : e == 0 ? std::string("0 (every step)") : std::string("not given"); };
    if ((want_maps_ || cfg_.hazard_forces) && was_real("hazard.every") != cfg_.hazard_interval())
        throw changed("hazard.every", interval_text(cfg_.hazard_interval()), interval_text(was_real("hazard.every")));

    std::optional<HazardMaps> maps;
    if (want_maps_) {
        if (was_text("hazard.grid_layer") != cfg_.hazard_grid_layer)
            throw changed("hazard.grid-layer", quoted(cfg_.hazard_grid_layer), quoted(was_text("hazard.grid_layer")));
        if (was_real("hazard.arrival_depth") != cfg_.hazard_arrival_depth)
            throw changed("hazard.arrival-depth", num(cfg_.hazard_arrival_depth), num(was_real("hazard.arrival_depth")));
        h5::Handle g = h5::open_group(f, "maps", where);
        const std::string grid = "hazard.grid " + quoted(*cfg_.hazard_grid) + ": grid " + quoted(elevation_.name);
        const GridSpec was_grid = get_spec(g, "grid_", where), &e = elevation_.spec;
        if (!(was_grid == e))
            throw mismatch(grid + " is " + spec_text(e) + ", was " + spec_text(was_grid));
        const GridSpec w = get_spec(g, "", where);
        const double fi = (w.x0 - e.x0) / e.dx, fj = (w.y0 - e.y0) / e.dy;
        const bool on_lattice = w.dx == e.dx && w.dy == e.dy && fi >= 0 && fj >= 0 &&
                                e.x0 + std::round(fi) * e.dx == w.x0 && e.y0 + std::round(fj) * e.dy == w.y0 &&
                                std::round(fi) + static_cast<double>(w.nx) <= static_cast<double>(e.nx) &&
                                std::round(fj) + static_cast<double>(w.ny) <= static_cast<double>(e.ny);
        if (!on_lattice) throw InputError(where + ": the maps' window (" + spec_text(w) + ") is not on " + grid);
        // Version 1 put the ground d0/2 above the grid's heights whatever the model.
        const double offset = version >= 2 ? h5::get_attr<double>(g, "ground_offset", where)
                                           : 0.5 * h5::get_attr<double>(f, "d0", where);
        const double wet = version >= 2 ? h5::get_attr<double>(g, "wet_depth", where)
                                        : 0.5 * h5::get_attr<double>(f, "d0", where);
        const double wet_now = cfg_.hazard_wet_depth.value_or(0.5 * h5::get_attr<double>(f, "d0", where));
        if (wet != wet_now) throw changed("hazard.wet-depth", num(wet_now), num(wet));
        HazardGround ground;
        ground.spec = w;
        ground.offset = offset;
        ground.surface = h5::read<double>(g, "ground", where);
        const HazardGround now =
            hazard_ground_window(elevation_, building_height_ ? &*building_height_ : nullptr, offset, w);
        if (ground.surface.size() != now.surface.size())
            throw InputError(where + ": /maps/ground has " + std::to_string(ground.surface.size()) +
                             " values for " + spec_text(w));
        if (const std::size_t k = differing(now.surface, ground.surface))
            throw mismatch(grid + (building_height_ ? " + building_height" : "") + ": the ground differs from the " +
                           "checkpoint's in " + std::to_string(k) + " of the maps' " + std::to_string(w.size()) +
                           " cells");
        HazardMaps::Saved m;
        m.samples = h5::get_attr<std::uint64_t>(g, "samples", where);
        m.max_depth = h5::read<double>(g, "max_depth", where);
        m.max_speed = h5::read<double>(g, "max_speed", where);
        m.arrival = h5::read<double>(g, "arrival_time", where);
        m.in_model = h5::read<std::uint8_t>(g, "in_model", where);
        if (version >= 2 && h5::get_attr<std::int64_t>(g, "runup_found", where) != 0) {
            const auto r = h5::read<double>(g, "runup", where);
            if (r.size() != 4) throw InputError(where + ": /maps/runup has " + std::to_string(r.size()) + " values, not 4");
            m.runup = {true, r[0], r[1], r[2], r[3]};
        }
        MapSettings s;
        s.d0 = h5::get_attr<double>(f, "d0", where);
        s.h = cfg_.h_factor * s.d0;
        s.dimensions = cfg_.dimensions;
        s.arrival_depth = cfg_.hazard_arrival_depth;
        s.wet_depth = wet;
        maps.emplace(std::move(ground), s);
        try {
            maps->restore(m);
        } catch (const Error& x) {
            throw InputError(where + ": " + x.what());
        }
    }

    // A series' times: finite and in order, as the recorder wrote them.
    auto check_times = [&](const std::vector<double>& t, const char* name) {
        for (std::size_t k = 0; k < t.size(); ++k)
            if (!std::isfinite(t[k]) || (k > 0 && t[k] < t[k - 1]))
                throw InputError(where + ": " + name + " sample " + std::to_string(k) + " has time " + num(t[k]) +
                                 (std::isfinite(t[k]) ? ", before the one before it" : ""));
    };

    std::optional<BuildingForces> forces;
    if (cfg_.hazard_forces) {
        h5::Handle g = h5::open_group(f, "forces", where);
        auto ids = h5::read<std::int32_t>(g, "ids", where);
        auto times = h5::read<double>(g, "times", where);
        const auto series = h5::read<double>(g, "series", where);
        const auto peaks = h5::read<double>(g, "peaks", where, 6);
        const std::size_t nb = ids.size();
        check_times(times, "/forces/times");
        if (series.size() != times.size() * 3 * nb)
            throw InputError(where + ": /forces/series has " + std::to_string(series.size()) + " values for " +
                             std::to_string(times.size()) + " samples of " + std::to_string(nb) + " buildings");
        std::vector<std::vector<double>> rows(times.size());
        for (std::size_t k = 0; k < rows.size(); ++k)
            rows[k].assign(series.begin() + static_cast<std::ptrdiff_t>(3 * nb * k),
                           series.begin() + static_cast<std::ptrdiff_t>(3 * nb * (k + 1)));
        std::vector<BuildingForces::Peak> pk(peaks.size() / 6);
        for (std::size_t b = 0; b < pk.size(); ++b) {
            const double* q = &peaks[6 * b];
            pk[b] = {q[0], q[1], q[2], q[3], q[4], q[5]};
        }
        try {
            forces.emplace(std::move(ids), std::move(times), std::move(rows), std::move(pk));
        } catch (const Error& x) {
            throw InputError(where + ": " + x.what());
        }
    }

    std::vector<double> gauge_t;
    std::vector<std::vector<ProbeSample>> gauge_s;
    if (!gauges_.empty()) {
        h5::Handle g = h5::open_group(f, "gauges", where);
        const auto names = h5::read_strings(g, "names", where);
        const auto xy = h5::read<double>(g, "xy", where, 2);
        const std::string file_is = "probes.file " + quoted(*cfg_.probes_file);
        if (names.size() != gauges_.size() || xy.size() != 2 * names.size())
            throw mismatch(file_is + " has " + std::to_string(gauges_.size()) + " gauges, the checkpoint " +
                           std::to_string(names.size()));
        for (std::size_t k = 0; k < names.size(); ++k) {
            const Probe& p = gauges_[k];
            if (p.name != names[k] || p.x != xy[2 * k] || p.y != xy[2 * k + 1])
                throw mismatch(file_is + ": gauge " + std::to_string(k) + " is " + quoted(p.name) + " at (" + num(p.x) +
                               ", " + num(p.y) + "), was " + quoted(names[k]) + " at (" + num(xy[2 * k]) + ", " +
                               num(xy[2 * k + 1]) + ")");
        }
        // Version 1 wrote 0 for "not given" (d0); version 2 -1.
        const double radius_was = was_real("probes.radius"), radius_now = cfg_.probes_radius.value_or(-1.0);
        if (radius_was != radius_now && !(version == 1 && radius_was == 0 && radius_now < 0))
            throw changed("probes.radius", radius_now < 0 ? "not given" : num(radius_now),
                          radius_was <= 0 ? "not given" : num(radius_was));
        gauge_t = h5::read<double>(g, "times", where);
        check_times(gauge_t, "/gauges/times");
        const auto samples = h5::read<double>(g, "samples", where);
        const std::size_t ng = gauges_.size();
        if (samples.size() != gauge_t.size() * 4 * ng)
            throw InputError(where + ": /gauges/samples has " + std::to_string(samples.size()) + " values for " +
                             std::to_string(gauge_t.size()) + " samples of " + std::to_string(ng) + " gauges");
        gauge_s.resize(gauge_t.size());
        for (std::size_t k = 0; k < gauge_t.size(); ++k)
            for (std::size_t q = 0; q < ng; ++q) {
                const double* v = &samples[4 * (ng * k + q)];
                gauge_s[k].push_back({v[0], v[1], v[2], v[3]});
            }
    }

    std::vector<double> sensor_t;
    std::vector<std::vector<SensorSample>> sensor_s;
    if (!sensors_.empty()) {
        h5::Handle g = h5::open_group(f, "sensors", where);
        const auto names = h5::read_strings(g, "names", where);
        const auto xyz = h5::read<double>(g, "xyz", where, 3);
        const std::string file_is = "sensors.file " + quoted(*cfg_.sensors_file);
        if (names.size() != sensors_.size() || xyz.size() != 3 * names.size())
            throw mismatch(file_is + " has " + std::to_string(sensors_.size()) + " sensors, the checkpoint " +
                           std::to_string(names.size()));
        for (std::size_t k = 0; k < names.size(); ++k) {
            const SensorPoint& p = sensors_[k];
            if (p.name != names[k] || p.x != xyz[3 * k] || p.y != xyz[3 * k + 1] || p.z != xyz[3 * k + 2])
                throw mismatch(file_is + ": sensor " + std::to_string(k) + " is " + quoted(p.name) + " at (" +
                               num(p.x) + ", " + num(p.y) + ", " + num(p.z) + "), was " + quoted(names[k]) + " at (" +
                               num(xyz[3 * k]) + ", " + num(xyz[3 * k + 1]) + ", " + num(xyz[3 * k + 2]) + ")");
        }
        sensor_t = h5::read<double>(g, "times", where);
        check_times(sensor_t, "/sensors/times");
        const auto samples = h5::read<double>(g, "samples", where);
        const std::size_t ns = sensors_.size();
        if (samples.size() != sensor_t.size() * 3 * ns)
            throw InputError(where + ": /sensors/samples has " + std::to_string(samples.size()) + " values for " +
                             std::to_string(sensor_t.size()) + " samples of " + std::to_string(ns) + " sensors");
        sensor_s.resize(sensor_t.size());
        for (std::size_t k = 0; k < sensor_t.size(); ++k)
            for (std::size_t q = 0; q < ns; ++q) {
                const double* v = &samples[3 * (ns * k + q)];
                sensor_s[k].push_back({v[0], v[1], v[2] != 0});
            }
    }

    // Everything checked and read: take it over. The gauges' and sensors'
    // intervals may have changed: then their next sample is the new
    // interval's first after the last one (Clock::next = -1).
    started_ = true;
    d0_ = h5::get_attr<double>(f, "d0", where);
    t_first_ = was_real("time_first");
    t_last_ = was_real("time_last");
    hazard_clock_.last = was_real("hazard_last");
    hazard_clock_.next = h5::get_attr<std::int64_t>(f, "hazard_next", where);
    auto resume = [&](Clock& c, const char* last, const char* next, const char* every, double every_v1) {
        c.last = was_real(last);
        const double was = version >= 2 ? was_real(every) : every_v1;
        c.next = was == c.every ? h5::get_attr<std::int64_t>(f, next, where) : -1;
    };
    if (!gauges_.empty()) {
        // Version 1: 0 meant at the start and the end only.
        const double v1 = had_gauges ? was_real("gauge_every") : 0.0;
        resume(gauge_clock_, "gauge_last", "gauge_next", "gauge_every", v1 > 0 ? v1 : -1.0);
    }
    if (!sensors_.empty()) resume(sensor_clock_, "sensor_last", "sensor_next", "sensor_every", 0.0);
    maps_ = std::move(maps);
    forces_ = std::move(forces);
    gauge_t_ = std::move(gauge_t);
    gauge_s_ = std::move(gauge_s);
    sensor_t_ = std::move(sensor_t);
    sensor_s_ = std::move(sensor_s);
}

}  // namespace cmd::sph
