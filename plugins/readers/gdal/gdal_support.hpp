#pragma once
// What the gdal reader and writer share: GDAL set up once, its errors as
// text, and spatial references by EPSG code in the traditional GIS axis
// order (x east / longitude first), as every CMD coordinate is.
#include <memory>
#include <string>
#include <type_traits>

#include <ogr_srs_api.h>

namespace cmd::gdal {

void register_all();  // GDALAllRegister() once

// While alive, GDAL's errors are kept (not printed); `last()` is the latest.
class CapturedErrors {
public:
    CapturedErrors();
    ~CapturedErrors();
    CapturedErrors(const CapturedErrors&) = delete;
    CapturedErrors& operator=(const CapturedErrors&) = delete;
    std::string last() const;  // one line, "" when none
};

struct SrsDeleter {
    void operator()(OGRSpatialReferenceH s) const { OSRDestroySpatialReference(s); }
};
using Srs = std::unique_ptr<std::remove_pointer_t<OGRSpatialReferenceH>, SrsDeleter>;

Srs srs_from_epsg(int epsg);             // null when GDAL does not know it
Srs srs_clone(OGRSpatialReferenceH s);   // with the GIS axis order set
int epsg_of(OGRSpatialReferenceH s);     // its EPSG code (identified if need be), 0 when none
bool is_geographic(OGRSpatialReferenceH s);

}  // namespace cmd::gdal
