#include "cmdhub/crs.hpp"

#include <proj.h>

#include <cctype>
#include <cmath>
#include <limits>

#include "cmdhub/error.hpp"

namespace cmd {
namespace {
struct Crs {
    PJ_CONTEXT* ctx = proj_context_create();
    PJ* pj = nullptr;
    explicit Crs(int epsg) {
        proj_log_level(ctx, PJ_LOG_NONE);
        if (epsg > 0) pj = proj_create_from_database(ctx, "EPSG", std::to_string(epsg).c_str(), PJ_CATEGORY_CRS, 0, nullptr);
    }
    Crs() { proj_log_level(ctx, PJ_LOG_NONE); }
    ~Crs() {
        if (pj) proj_destroy(pj);
        proj_context_destroy(ctx);
    }
    Crs(const Crs&) = delete;
    Crs& operator=(const Crs&) = delete;
};

bool is_projected_type(PJ_TYPE t) { return t == PJ_TYPE_PROJECTED_CRS; }

// The EPSG code PROJ gives `pj` (its own identifier, else the best match
// of proj_identify with confidence >= 70), 0 when none.
int epsg_code_of(PJ_CONTEXT* ctx, PJ* pj) {
    const char* auth = proj_get_id_auth_name(pj, 0);
    const char* code = proj_get_id_code(pj, 0);
    if (auth && code && std::string(auth) == "EPSG") return std::atoi(code);
    int* conf = nullptr;
    PJ_OBJ_LIST* list = proj_identify(ctx, pj, "EPSG", nullptr, &conf);
    int best = 0;
    if (list) {
        const int n = proj_list_get_count(list);
        for (int i = 0; i < n && best == 0; ++i) {
            if (conf[i] < 70) continue;
            PJ* c = proj_list_get(ctx, list, i);
            if (const char* k = proj_get_id_code(c, 0)) best = std::atoi(k);
            proj_destroy(c);
        }
        proj_int_list_destroy(conf);
        proj_list_destroy(list);
    }
    return best;
}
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

bool crs_is_projected(int epsg) {
    Crs c(epsg);
    return c.pj && is_projected_type(proj_get_type(c.pj));
}

int horizontal_crs(int epsg) {
    Crs c(epsg);
    if (!c.pj) return 0;
    const PJ_TYPE t = proj_get_type(c.pj);
    PJ* h = nullptr;
    if (t == PJ_TYPE_COMPOUND_CRS) h = proj_crs_get_sub_crs(c.ctx, c.pj, 0);
    if (!h) return epsg;
    const int code = epsg_code_of(c.ctx, h);
    proj_destroy(h);
    return code;
}

int parse_projected_crs(const std::string& text_in, const std::string& what) {
    std::string text = text_in;
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.erase(text.begin());
    const std::string hint = "name a projected CRS such as a JGD2011 plane-rectangular zone EPSG:6669-6687";
    if (text.empty()) throw OptionError(what + ": no CRS given; " + hint);
    bool digits = true;
    for (char ch : text) digits = digits && std::isdigit(static_cast<unsigned char>(ch));
    if (digits) text = "EPSG:" + text;
    Crs c;
    c.pj = proj_create(c.ctx, text.c_str());
    if (!c.pj || !proj_is_crs(c.pj))
        throw OptionError(what + ": '" + text_in + "' is not a CRS PROJ knows; " + hint);
    PJ_TYPE type = proj_get_type(c.pj);
    PJ* horizontal = nullptr;
    if (type == PJ_TYPE_COMPOUND_CRS) {  // e.g. a projected CRS + a height: the horizontal part counts
        horizontal = proj_crs_get_sub_crs(c.ctx, c.pj, 0);
        if (horizontal) type = proj_get_type(horizontal);
    }
    const std::string name = proj_get_name(horizontal ? horizontal : c.pj) ? proj_get_name(horizontal ? horizontal : c.pj) : "";
    if (!is_projected_type(type)) {
        if (horizontal) proj_destroy(horizontal);
        const bool geographic = type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS ||
                                type == PJ_TYPE_GEOGRAPHIC_CRS;
        throw OptionError(what + ": " + text_in + " (" + name + ") is " +
                          (geographic ? "geographic (degrees)" : "not a projected CRS") +
                          ", not projected: a model is built in metres; " + hint);
    }
    const int code = epsg_code_of(c.ctx, horizontal ? horizontal : c.pj);
    if (horizontal) proj_destroy(horizontal);
    if (code <= 0)
        throw OptionError(what + ": " + text_in + " (" + name +
                          ") has no EPSG code, and a CMD dataset records its CRS as one; give EPSG:N");
    return code;
}

int nearest_plane_rectangular_zone(double lon, double lat) {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int epsg = 6669; epsg <= 6687; ++epsg) {
        try {
            CrsTransform t(6668, epsg);
            double x = lon, y = lat;
            if (!t.forward(x, y)) continue;
            const double d = std::hypot(x, y);
            if (d < best_d) best_d = d, best = epsg;
        } catch (const Error&) {
        }
    }
    return best;
}

std::string no_target_crs_message(const std::string& file, double lon, double lat, const std::string& reader) {
    const int z = nearest_plane_rectangular_zone(lon, lat);
    return file + " is in latitude/longitude; name the projected CRS to build the model in with --crs (or --" + reader +
           ".crs), e.g. EPSG:" + std::to_string(z) + " (" + crs_name(z) +
           ", the zone whose origin is nearest; the legal zone follows prefecture borders)";
}

struct CrsTransform::Impl {
    PJ_CONTEXT* ctx = nullptr;
    PJ* pj = nullptr;
    ~Impl() {
        if (pj) proj_destroy(pj);
        if (ctx) proj_context_destroy(ctx);
    }
    void run(PJ_DIRECTION dir, double* x, double* y, std::size_t n) const {
        proj_errno_reset(pj);
        proj_trans_generic(pj, dir, x, sizeof(double), n, y, sizeof(double), n, nullptr, 0, 0, nullptr, 0, 0);
        for (std::size_t i = 0; i < n; ++i)
            if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
                x[i] = y[i] = std::numeric_limits<double>::quiet_NaN();
    }
};

CrsTransform::CrsTransform(int from_epsg, int to_epsg) : impl_(std::make_unique<Impl>()), from_(from_epsg), to_(to_epsg) {
    impl_->ctx = proj_context_create();
    proj_log_level(impl_->ctx, PJ_LOG_NONE);
    const std::string a = "EPSG:" + std::to_string(from_epsg), b = "EPSG:" + std::to_string(to_epsg);
    PJ* raw = proj_create_crs_to_crs(impl_->ctx, a.c_str(), b.c_str(), nullptr);
    if (!raw) throw Error("PROJ has no transformation from " + a + " to " + b);
    impl_->pj = proj_normalize_for_visualization(impl_->ctx, raw);
    proj_destroy(raw);
    if (!impl_->pj) throw Error("PROJ cannot order the axes of the transformation from " + a + " to " + b);
}

CrsTransform::~CrsTransform() = default;

bool CrsTransform::forward(double& x, double& y) const {
    impl_->run(PJ_FWD, &x, &y, 1);
    return !std::isnan(x);
}
bool CrsTransform::inverse(double& x, double& y) const {
    impl_->run(PJ_INV, &x, &y, 1);
    return !std::isnan(x);
}
void CrsTransform::forward(std::vector<double>& x, std::vector<double>& y) const {
    if (x.size() != y.size()) throw Error("CrsTransform: x and y differ in length");
    if (!x.empty()) impl_->run(PJ_FWD, x.data(), y.data(), x.size());
}
void CrsTransform::inverse(std::vector<double>& x, std::vector<double>& y) const {
    if (x.size() != y.size()) throw Error("CrsTransform: x and y differ in length");
    if (!x.empty()) impl_->run(PJ_INV, x.data(), y.data(), x.size());
}

}  // namespace cmd
