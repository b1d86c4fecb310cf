#include "gdal_support.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>

namespace cmd::gdal {

void register_all() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
}

CapturedErrors::CapturedErrors() {
    CPLErrorReset();
    CPLPushErrorHandler(CPLQuietErrorHandler);
}
CapturedErrors::~CapturedErrors() { CPLPopErrorHandler(); }
std::string CapturedErrors::last() const {
    std::string m = CPLGetLastErrorMsg() ? CPLGetLastErrorMsg() : "";
    std::replace(m.begin(), m.end(), '\n', ' ');
    while (!m.empty() && m.back() == ' ') m.pop_back();
    return m;
}

Srs srs_from_epsg(int epsg) {
    if (epsg <= 0) return nullptr;
    Srs s(OSRNewSpatialReference(nullptr));
    if (OSRImportFromEPSG(s.get(), epsg) != OGRERR_NONE) return nullptr;
    OSRSetAxisMappingStrategy(s.get(), OAMS_TRADITIONAL_GIS_ORDER);
    return s;
}

Srs srs_clone(OGRSpatialReferenceH s) {
    if (!s) return nullptr;
    Srs c(OSRClone(s));
    OSRSetAxisMappingStrategy(c.get(), OAMS_TRADITIONAL_GIS_ORDER);
    return c;
}

int epsg_of(OGRSpatialReferenceH s) {
    if (!s) return 0;
    const auto code = [](OGRSpatialReferenceH r) {
        const char* kind = OSRIsProjected(r) ? "PROJCS" : OSRIsGeographic(r) ? "GEOGCS" : nullptr;
        const char* a = OSRGetAuthorityName(r, kind);
        const char* c = OSRGetAuthorityCode(r, kind);
        return a && c && std::string(a) == "EPSG" ? std::atoi(c) : 0;
    };
    if (int c = code(s)) return c;
    Srs t(OSRClone(s));
    if (OSRAutoIdentifyEPSG(t.get()) == OGRERR_NONE)
        if (int c = code(t.get())) return c;
    // Last: PROJ's identification (e.g. a .prj in ESRI WKT), a match of 90 % or better.
    int n = 0;
    int* conf = nullptr;
    OGRSpatialReferenceH* m = OSRFindMatches(s, nullptr, &n, &conf);
    int found = 0;
    for (int i = 0; i < n && !found; ++i)
        if (conf[i] >= 90) found = code(m[i]);
    OSRFreeSRSArray(m);
    CPLFree(conf);
    return found;
}

bool is_geographic(OGRSpatialReferenceH s) { return s && OSRIsGeographic(s); }

}  // namespace cmd::gdal
