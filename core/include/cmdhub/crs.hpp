#pragma once
// Coordinate reference systems by EPSG code, through PROJ's database.
#include <memory>
#include <string>
#include <vector>

namespace cmd {

// "JGD2011 / Japan Plane Rectangular CS II", or "EPSG:N" if PROJ does not know it.
std::string crs_name(int epsg);
// ESRI-flavoured WKT for a .prj file; empty when unknown.
std::string crs_wkt_esri(int epsg);
// OGC URN for GeoJSON's (pre-RFC 7946) "crs" member, which GDAL reads.
std::string crs_urn(int epsg);

// The CRS a reader projects its data to, as the user names it: "EPSG:6677",
// "6677", "JGD2011 / Japan Plane Rectangular CS IX", a WKT or PROJ string that
// PROJ identifies with an EPSG code. Only a projected CRS is taken (a CMD
// dataset is in metres, x east, y north); anything else is an OptionError of
// one line that starts with `what`, e.g. "fgd: option crs: EPSG:6668
// (JGD2011) is geographic, not projected; name a projected CRS such as a
// plane-rectangular zone EPSG:6669-6687".
int parse_projected_crs(const std::string& text, const std::string& what);
bool crs_is_projected(int epsg);
// The horizontal CRS of `epsg`: the horizontal part of a compound CRS
// (EPSG:6697, JGD2011 + JGD2011 height, -> 6668), else itself (a 3D
// geographic CRS too: CrsTransform takes it with 2D points). 0 when PROJ does
// not know the code.
int horizontal_crs(int epsg);

// The JGD2011 plane-rectangular zone (EPSG 6669-6687) whose origin is
// nearest to a point, for hints in messages (the legal zone follows
// prefecture borders, so this is a suggestion, never applied silently).
int nearest_plane_rectangular_zone(double lon_deg, double lat_deg);
// The one line a reader of latitude/longitude data gives when no target CRS
// was named: "FILE is in latitude/longitude; name the projected CRS ... with
// --crs (or --READER.crs), e.g. EPSG:N (NAME, the zone whose origin is
// nearest; ...)", the zone from the point (lon, lat) of the data.
std::string no_target_crs_message(const std::string& file, double lon_deg, double lat_deg, const std::string& reader);

// Points from one CRS to another with PROJ, in the traditional GIS axis
// order whatever the CRS's definition says: (longitude, latitude) degrees for
// a geographic CRS, (east, north) metres for a projected one. Heights pass
// through unchanged. Not thread-safe (one PROJ context per object).
class CrsTransform {
public:
    CrsTransform(int from_epsg, int to_epsg);
    ~CrsTransform();
    CrsTransform(const CrsTransform&) = delete;
    CrsTransform& operator=(const CrsTransform&) = delete;

    // In place; returns false for a point PROJ cannot transform (then x, y
    // are set to NaN).
    bool forward(double& x, double& y) const;
    bool inverse(double& x, double& y) const;
    // Many points at once (much faster than one by one); a point that cannot
    // be transformed becomes NaN.
    void forward(std::vector<double>& x, std::vector<double>& y) const;
    void inverse(std::vector<double>& x, std::vector<double>& y) const;
    int from() const { return from_; }
    int to() const { return to_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int from_, to_;
};

}  // namespace cmd
