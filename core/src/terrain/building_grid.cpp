// BuildingGridder: SPEC 8.
#include "cmdhub/terrain/building_grid.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <boost/program_options/parsers.hpp>

#include "cmdhub/error.hpp"
#include "cmdhub/options.hpp"
#include "cmdhub/text.hpp"

namespace cmd::terrain {

ShedMode shed_mode_from_string(const std::string& s) {
    if (s == "solid") return ShedMode::Solid;
    if (s == "skip") return ShedMode::Skip;
    throw OptionError("buildings: unknown shed mode '" + s + "' (valid: solid, skip)");
}

// DM building types (cmd_schema/layers.md). Ordinary (普通建物) buildings are
// mostly 1-2 storey wooden houses; solid (堅ろう建物) ones reinforced concrete
// of 3 storeys or more on 1/2500 maps. Sheds: a roof on pillars, one storey.
std::map<std::string, double> BuildingHeightOptions::default_type_heights() {
    return {{"ordinary", 6.0}, {"solid", 9.0}, {"shed_ordinary", 3.0}, {"shed_solid", 3.0}};
}

// An INI file without sections (Boost.Program_options' config file parser:
// '#' comments, blank lines, `key = value`). The parser keeps no line
// numbers, so they are found again for the messages: options come back in
// file order, so one forward scan over the lines finds each.
void parse_type_height_table(const std::string& text, const std::string& origin, BuildingHeightOptions& o) {
    std::vector<std::string> lines;  // without comments, trimmed
    {
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);) {
            if (auto h = l.find('#'); h != std::string::npos) l.erase(h);
            lines.push_back(trim(l));
        }
    }
    auto where = [&](std::size_t k) { return origin + ":" + std::to_string(k + 1); };
    boost::program_options::parsed_options parsed(nullptr);
    std::istringstream in(text);
    try {
        parsed = boost::program_options::parse_config_file(in, boost::program_options::options_description(),
                                                           /*allow_unregistered=*/true);
    } catch (const boost::program_options::error&) {
        for (std::size_t k = 0; k < lines.size(); ++k)
            if (!lines[k].empty() && lines[k].find('=') == std::string::npos)
                throw InputError(where(k) + ": expected 'type = height', got '" + lines[k] + "'");
        throw InputError(origin + ": not a table of 'type = height' lines");
    }
    std::size_t at = 0;  // the line of the option being read
    for (const auto& opt : parsed.options) {
        const std::string& type = opt.string_key;
        while (at < lines.size() && trim(lines[at].substr(0, lines[at].find('='))) != type &&
               !(lines[at].size() > 1 && lines[at][0] == '['))
            ++at;
        const std::string w = where(std::min(at, lines.size() - 1));
        if (type.empty()) throw InputError(w + ": missing building type before '='");
        if (type.find('.') != std::string::npos)
            throw InputError(w + ": '" + type + "': a type height table has no [sections]");
        double h;
        try {
            h = parse_real(opt.value.empty() ? std::string() : opt.value[0], "height of '" + type + "'");
        } catch (const Error& e) {
            throw InputError(w + ": " + e.what());
        }
        if (!(h >= 0) || !std::isfinite(h)) throw InputError(w + ": height of '" + type + "' must be >= 0 m");
        o.type_height[type] = h;
        ++at;
    }
}

void read_type_height_table(const std::filesystem::path& file, BuildingHeightOptions& o) {
    std::ifstream in(file);
    if (!in) throw InputError(file.string() + ": cannot open the building height table");
    std::stringstream ss;
    ss << in.rdbuf();
    parse_type_height_table(ss.str(), file.string(), o);
}

BuildingHeightOptions building_height_options(double floor_height, const std::string& type_heights,
                                              const std::string& sheds, const std::string& what) {
    BuildingHeightOptions b;
    if (!(floor_height > 0) || !std::isfinite(floor_height))
        throw OptionError(what + ": option floor-height: must be > 0 m");
    b.floor_height = floor_height;
    // Default type heights in floors (2, 3, 1 storeys: 6, 9, 3 m at 3 m, the core's table).
    b.type_height = {{"ordinary", 2 * floor_height},
                     {"solid", 3 * floor_height},
                     {"shed_ordinary", floor_height},
                     {"shed_solid", floor_height}};
    b.unknown_type_height = 2 * floor_height;
    if (!type_heights.empty()) {
        std::error_code ec;
        try {
            if (std::filesystem::is_regular_file(type_heights, ec)) {
                read_type_height_table(type_heights, b);
            } else if (type_heights.find('=') != std::string::npos) {
                std::string text = type_heights;
                std::replace(text.begin(), text.end(), ',', '\n');
                std::replace(text.begin(), text.end(), ';', '\n');
                parse_type_height_table(text, "--" + what + ".type-heights", b);
            } else {
                throw OptionError("'" + type_heights + "' is neither a file nor 'type=height,...'");
            }
        } catch (const Error& e) {
            throw OptionError(what + ": option type-heights: " + e.what());
        }
    }
    if (sheds != "solid" && sheds != "skip")
        throw OptionError(what + ": option sheds: '" + sheds + "' is not solid or skip");
    b.sheds = shed_mode_from_string(sheds);
    return b;
}

namespace {
enum class Source { None, Height, Floors, Type };

double height_of(const Feature& f, const BuildingHeightOptions& o, Source* src) {
    const std::string type = f.get_text("type").value_or("");
    if (type.rfind("shed_", 0) == 0 && o.sheds == ShedMode::Skip) { *src = Source::None; return 0; }
    if (auto h = f.get_real("height"); h && *h > 0 && std::isfinite(*h)) { *src = Source::Height; return *h; }
    if (auto n = f.get_int("floors"); n && *n > 0) { *src = Source::Floors; return double(*n) * o.floor_height; }
    *src = Source::Type;
    if (auto it = o.type_height.find(type); it != o.type_height.end()) return it->second;
    return o.unknown_type_height;
}
}  // namespace

double building_height(const Feature& f, const BuildingHeightOptions& o) {
    Source s;
    return height_of(f, o, &s);
}

BuildingGrids BuildingGridder::grid(const ShapeLayer& buildings, const GridSpec& spec) const {
    BuildingGrids out;
    out.height = GridLayer("building_height", spec, 0.0f);
    out.height.units = "m";
    out.id = GridLayer("building_id", spec, 0.0f);
    out.id.units = "1";
    std::vector<float> best(spec.size(), 0.0f);
    for (std::size_t fi = 0; fi < buildings.features.size(); ++fi) {
        const Feature& f = buildings.features[fi];
        ++out.buildings;
        Source src;
        const double h = height_of(f, o_, &src);
        if (src == Source::None) { ++out.skipped_sheds; continue; }
        if (f.parts.empty() || f.parts[0].size() < 3) continue;
        ++out.drawn;
        if (src == Source::Height) ++out.from_height;
        else if (src == Source::Floors) ++out.from_floors;
        else ++out.from_type;
        const auto bid = f.get_int("building_id").value_or(static_cast<std::int64_t>(fi + 1));
        // Scanline over the outer ring's bounding box; the even-odd test over
        // all rings leaves the holes out.
        double xmin = f.parts[0][0].x, xmax = xmin, ymin = f.parts[0][0].y, ymax = ymin;
        for (const auto& n : f.parts[0]) {
            xmin = std::min(xmin, n.x); xmax = std::max(xmax, n.x);
            ymin = std::min(ymin, n.y); ymax = std::max(ymax, n.y);
        }
        const auto lo = [](double v, double o0, double d) { return std::ceil((v - o0) / d - 0.5); };
        const double i0 = std::max(0.0, lo(xmin, spec.x0, spec.dx)), j0 = std::max(0.0, lo(ymin, spec.y0, spec.dy));
        const double i1 = std::min(double(spec.nx) - 1, std::floor((xmax - spec.x0) / spec.dx - 0.5));
        const double j1 = std::min(double(spec.ny) - 1, std::floor((ymax - spec.y0) / spec.dy - 0.5));
        if (i1 < i0 || j1 < j0) continue;
        for (auto j = std::size_t(j0); j <= std::size_t(j1); ++j) {
            const double y = spec.yc(j);
            // Crossings of the row with every ring's edges: even-odd spans.
            std::vector<double> xs;
            for (const auto& ring : f.parts) {
                const std::size_t m = ring.size();
                for (std::size_t a = 0, b = m - 1; a < m; b = a++) {
                    const Node &p = ring[a], &q = ring[b];
                    if ((p.y > y) != (q.y > y)) xs.push_back(p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y));
                }
            }
            std::sort(xs.begin(), xs.end());
            for (std::size_t s = 0; s + 1 < xs.size(); s += 2) {
                const double a = std::max(i0, lo(xs[s], spec.x0, spec.dx));
                const double b = std::min(i1, std::ceil((xs[s + 1] - spec.x0) / spec.dx - 0.5) - 1);
                for (double i = a; i <= b; i += 1) {
                    const std::size_t k = j * spec.nx + std::size_t(i);
                    // Overlapping footprints: the highest building holds the cell.
                    if (h > best[k] || out.id.values[k] == 0) {
                        if (out.id.values[k] == 0) ++out.cells;
                        best[k] = float(h);
                        out.height.values[k] = float(h);
                        out.id.values[k] = float(bid);
                    }
                }
            }
        }
    }
    return out;
}

nlohmann::json BuildingGrids::to_json() const {
    return {{"buildings", buildings}, {"drawn", drawn}, {"skipped_sheds", skipped_sheds}, {"cells", cells},
            {"height_from_data", from_height}, {"height_from_floors", from_floors},
            {"height_from_type", from_type}};
}

}  // namespace cmd::terrain
