#include "cmdhub/crs.hpp"

#include <proj.h>

namespace cmd {
namespace {
struct Crs {
    PJ_CONTEXT* ctx = proj_context_create();
    PJ* pj = nullptr;
    explicit Crs(int epsg) {
        proj_log_level(ctx, PJ_LOG_NONE);
        if (epsg > 0) pj = proj_create_from_database(ctx, "EPSG", std::to_string(epsg).c_str(), PJ_CATEGORY_CRS, 0, nullptr);
    }
    ~Crs() {
        if (pj) proj_destroy(pj);
        proj_context_destroy(ctx);
    }
};
}  // namespace

std::string crs_name(int epsg) {
    Crs c(epsg);
    if (c.pj) {
        const char* n = proj_get_name(c.pj);
        if (n) return n;
    }
    return epsg > 0 ? "EPSG:" + std::to_string(epsg) : "unknown";
}

std::string crs_wkt_esri(int epsg) {
    Crs c(epsg);
    if (!c.pj) return {};
    const char* w = proj_as_wkt(c.ctx, c.pj, PJ_WKT1_ESRI, nullptr);
    return w ? w : "";
}

std::string crs_urn(int epsg) { return "urn:ogc:def:crs:EPSG::" + std::to_string(epsg); }

}  // namespace cmd
