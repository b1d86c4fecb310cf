#include "cmdhub/shape.hpp"

#include "cmdhub/dataset.hpp"
#include "cmdhub/error.hpp"

namespace cmd {

const char* to_string(GeometryType g) {
    switch (g) {
        case GeometryType::Point: return "point";
        case GeometryType::Polyline: return "polyline";
        case GeometryType::Polygon: return "polygon";
    }
    return "?";
}

GeometryType geometry_type_from_string(const std::string& s) {
    if (s == "point") return GeometryType::Point;
    if (s == "polyline") return GeometryType::Polyline;
    if (s == "polygon") return GeometryType::Polygon;
    throw InputError("unknown geometry type '" + s + "'");
}

std::optional<std::int64_t> Feature::get_int(const std::string& key) const {
    auto it = attributes.find(key);
    if (it == attributes.end()) return std::nullopt;
    if (auto p = std::get_if<std::int64_t>(&it->second)) return *p;
    return std::nullopt;
}

std::optional<double> Feature::get_real(const std::string& key) const {
    auto it = attributes.find(key);
    if (it == attributes.end()) return std::nullopt;
    if (auto p = std::get_if<double>(&it->second)) return *p;
    if (auto p = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*p);
    return std::nullopt;
}

std::optional<std::string> Feature::get_text(const std::string& key) const {
    auto it = attributes.find(key);
    if (it == attributes.end()) return std::nullopt;
    if (auto p = std::get_if<std::string>(&it->second)) return *p;
    return std::nullopt;
}

std::map<std::string, AttributeType> ShapeLayer::schema() const {
    std::map<std::string, AttributeType> s;
    for (const auto& f : features) {
        for (const auto& [k, v] : f.attributes) {
            AttributeType t = type_of(v);
            auto [it, fresh] = s.emplace(k, t);
            if (fresh || t == AttributeType::Null || it->second == t) continue;
            if (it->second == AttributeType::Null) { it->second = t; continue; }
            bool numeric_mix = (t == AttributeType::Integer || t == AttributeType::Real) &&
                               (it->second == AttributeType::Integer || it->second == AttributeType::Real);
            if (!numeric_mix)
                throw Error("layer '" + name + "': attribute '" + k + "' mixes text and numbers");
            it->second = AttributeType::Real;
        }
    }
    return s;
}

std::size_t ShapeLayer::node_count() const {
    std::size_t n = 0;
    for (const auto& f : features)
        for (const auto& r : f.parts) n += r.size();
    return n;
}

bool is_closed(const Ring& ring, double tol) {
    if (ring.size() < 2) return false;
    return std::abs(ring.front().x - ring.back().x) <= tol && std::abs(ring.front().y - ring.back().y) <= tol;
}

double signed_area(const Ring& r) {
    double a = 0;
    for (std::size_t i = 0, n = r.size(); i + 1 < n; ++i) a += r[i].x * r[i + 1].y - r[i + 1].x * r[i].y;
    if (!r.empty() && !is_closed(r)) a += r.back().x * r.front().y - r.front().x * r.back().y;
    return 0.5 * a;
}

bool contains(const std::vector<Ring>& polygon, double x, double y) {
    bool inside = false;
    for (const auto& r : polygon) {
        std::size_t n = r.size();
        if (n < 3) continue;
        for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
            const Node &a = r[i], &b = r[j];
            if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
        }
    }
    return inside;
}

ShapeLayer& Dataset::shape(const std::string& name, GeometryType g) {
    auto [it, fresh] = shapes.try_emplace(name);
    if (fresh) {
        it->second.name = name;
        it->second.geometry = g;
    }
    return it->second;
}

}  // namespace cmd
