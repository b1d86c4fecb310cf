#pragma once
// Shape: the vector half of the Common Modeling Data (SPEC 2).
// A ShapeLayer holds features of one geometry type. Each feature has a class
// (e.g. "contour", "building"), its parts (a point: one part of one node; a
// polyline: one part; a polygon: the outer ring, then its holes) and typed
// attributes. Axes: x = east, y = north, z = up, metres.
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cmd {

struct Node {
    double x = 0, y = 0;
    double z = std::numeric_limits<double>::quiet_NaN();  // NaN: no z
    bool has_z() const { return !std::isnan(z); }
};

enum class GeometryType { Point, Polyline, Polygon };
const char* to_string(GeometryType);
GeometryType geometry_type_from_string(const std::string&);  // throws InputError

// A typed attribute value. monostate = null (missing for this feature).
using AttributeValue = std::variant<std::monostate, std::int64_t, double, std::string>;
enum class AttributeType { Null = 0, Integer = 1, Real = 2, Text = 3 };
inline AttributeType type_of(const AttributeValue& v) { return static_cast<AttributeType>(v.index()); }

using Ring = std::vector<Node>;

struct Feature {
    std::string cls;
    std::vector<Ring> parts;
    std::map<std::string, AttributeValue> attributes;

    // Typed access; nullopt when absent, null or of another type.
    std::optional<std::int64_t> get_int(const std::string& key) const;
    std::optional<double> get_real(const std::string& key) const;  // integers convert
    std::optional<std::string> get_text(const std::string& key) const;
};

struct ShapeLayer {
    std::string name;
    GeometryType geometry = GeometryType::Polyline;
    std::vector<Feature> features;

    // The layer's attribute schema: each key and its type. A key whose values
    // mix integer and real is Real; mixing text with numbers is an error.
    std::map<std::string, AttributeType> schema() const;
    std::size_t node_count() const;
};

// Closed ring: first and last node coincide (within tol, in x-y).
bool is_closed(const Ring& ring, double tol = 0.0);
// Signed area (shoelace), positive for counter-clockwise.
double signed_area(const Ring& ring);
// Even-odd point in polygon test on outer ring and holes.
bool contains(const std::vector<Ring>& polygon, double x, double y);

}  // namespace cmd
