#pragma once
// Coordinate reference systems by EPSG code, through PROJ's database.
#include <string>

namespace cmd {

// "JGD2011 / Japan Plane Rectangular CS II", or "EPSG:N" if PROJ does not know it.
std::string crs_name(int epsg);
// ESRI-flavoured WKT for a .prj file; empty when unknown.
std::string crs_wkt_esri(int epsg);
// OGC URN for GeoJSON's (pre-RFC 7946) "crs" member, which GDAL reads.
std::string crs_urn(int epsg);

}  // namespace cmd
