// DM record parser. Section numbers refer to ../shared/DM-FORMAT.md.
#include "dm_format.hpp"

#include <iconv.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cmdhub/error.hpp"

namespace cmd::dm {
namespace {

constexpr std::size_t kRecordLength = 84;  // DM-FORMAT 1.1: 84 bytes + CR LF

// Printable rendering of raw bytes for an error message.
std::string shown(std::string_view s) {
    std::string out;
    for (unsigned char c : s) {
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", c);
            out += buf;
        }
    }
    return out;
}

class Iconv {
public:
    Iconv() : cd_(iconv_open("UTF-8", "CP932")) {}
    ~Iconv() {
        if (cd_ != reinterpret_cast<iconv_t>(-1)) iconv_close(cd_);
    }
    Iconv(const Iconv&) = delete;
    Iconv& operator=(const Iconv&) = delete;

    std::string operator()(std::string_view in, const std::string& where) {
        if (cd_ == reinterpret_cast<iconv_t>(-1))
            throw InputError(where + "iconv cannot convert CP932 to UTF-8 on this system");
        iconv(cd_, nullptr, nullptr, nullptr, nullptr);  // reset shift state
        std::string out(in.size() * 3 + 4, '\0');
        char* src = const_cast<char*>(in.data());
        std::size_t src_left = in.size();
        char* dst = out.data();
        std::size_t dst_left = out.size();
        if (iconv(cd_, &src, &src_left, &dst, &dst_left) == static_cast<std::size_t>(-1)) {
            const std::size_t at = in.size() - src_left;
            throw InputError(where + "text is not valid Shift_JIS at byte " + std::to_string(at) +
                             " ('" + shown(in) + "')");
        }
        out.resize(out.size() - dst_left);
        while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
        // Full-width spaces (U+3000) pad SJIS fields too.
        while (out.size() >= 3 && out.compare(out.size() - 3, 3, "\xE3\x80\x80") == 0) {
            out.resize(out.size() - 3);
            while (!out.empty() && out.back() == ' ') out.pop_back();
        }
        return out;
    }

private:
    iconv_t cd_;
};

// "E2 element 2101 #5", for messages. Built with snprintf: GCC 12 warns
// falsely (-Wrestrict, PR 105651) on "E" + std::to_string(...).
std::string element_tag(const Element& el) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "E%d element %d #%d", el.type, el.code, el.element_id);
    return buf;
}

std::string trimmed(std::string_view s) {
    std::size_t a = 0, b = s.size();
    while (a < b && s[a] == ' ') ++a;
    while (b > a && s[b - 1] == ' ') --b;
    return std::string(s.substr(a, b - a));
}

// The records of one file, and error reporting by record number.
class Records {
public:
    Records(std::vector<std::string_view> recs, std::string path)
        : recs_(std::move(recs)), path_(std::move(path)) {}

    std::size_t size() const { return recs_.size(); }
    std::string_view operator[](std::size_t i) const { return recs_[i]; }
    const std::string& path() const { return path_; }

    // i is 0-based; messages give 1-based record numbers.
    [[noreturn]] void fail(std::size_t i, const std::string& problem) const {
        throw InputError(path_ + ": record " + std::to_string(i + 1) + ": " + problem);
    }
    std::string where(std::size_t i) const {
        return path_ + ": record " + std::to_string(i + 1) + ": ";
    }

    // An integer field [a,b): right-aligned ASCII digits, optional sign,
    // blank = absent (DM-FORMAT 5.2).
    std::optional<std::int64_t> integer(std::size_t i, std::size_t a, std::size_t b,
                                        const char* what) const {
        std::string_view f = recs_[i].substr(a, b - a);
        std::size_t p = 0, e = f.size();
        while (p < e && f[p] == ' ') ++p;
        while (e > p && f[e - 1] == ' ') --e;
        if (p == e) return std::nullopt;
        bool neg = false;
        if (f[p] == '-' || f[p] == '+') {
            neg = f[p] == '-';
            ++p;
        }
        if (p == e) bad_number(i, a, b, what);
        std::int64_t v = 0;
        for (; p < e; ++p) {
            const char c = f[p];
            if (c < '0' || c > '9') bad_number(i, a, b, what);
            v = v * 10 + (c - '0');
        }
        return neg ? -v : v;
    }
    std::int64_t required(std::size_t i, std::size_t a, std::size_t b, const char* what) const {
        auto v = integer(i, a, b, what);
        if (!v) fail(i, std::string(what) + " (bytes " + std::to_string(a) + "-" + std::to_string(b - 1) +
                            ") is blank");
        return *v;
    }
    int small(std::size_t i, std::size_t a, std::size_t b, const char* what) const {
        return static_cast<int>(integer(i, a, b, what).value_or(0));
    }

private:
    [[noreturn]] void bad_number(std::size_t i, std::size_t a, std::size_t b, const char* what) const {
        fail(i, std::string(what) + " (bytes " + std::to_string(a) + "-" + std::to_string(b - 1) +
                    ") is not a number: '" + shown(recs_[i].substr(a, b - a)) + "'");
    }

    std::vector<std::string_view> recs_;
    std::string path_;
};

// Splits the bytes into 84-byte records: strips a UTF-8 BOM, a trailing
// 0x1A end-of-file mark, CR before LF; accepts LF-only files (DM-FORMAT 1.1).
std::vector<std::string_view> split_records(std::string_view bytes, const std::string& path, File& f) {
    if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") {
        bytes.remove_prefix(3);
        f.had_bom = true;
    }
    while (!bytes.empty() && (bytes.back() == '\x1A' || bytes.back() == '\n' || bytes.back() == '\r')) {
        if (bytes.back() == '\x1A') f.had_eof_mark = true;
        bytes.remove_suffix(1);
    }
    std::vector<std::string_view> recs;
    recs.reserve(bytes.size() / (kRecordLength + 2) + 1);
    std::size_t pos = 0;
    bool saw_cr = false;
    while (pos <= bytes.size() && !bytes.empty()) {
        std::size_t nl = bytes.find('\n', pos);
        if (nl == std::string_view::npos) nl = bytes.size();
        std::string_view r = bytes.substr(pos, nl - pos);
        if (!r.empty() && r.back() == '\r') {
            r.remove_suffix(1);
            saw_cr = true;
        }
        if (r.size() != kRecordLength)
            throw InputError(path + ": record " + std::to_string(recs.size() + 1) + ": record is " +
                             std::to_string(r.size()) + " bytes long, a DM record has 84");
        recs.push_back(r);
        pos = nl + 1;
        if (nl == bytes.size()) break;
    }
    f.lf_only = !recs.empty() && !saw_cr;
    return recs;
}

class Parser {
public:
    Parser(Records& r, File& f, double outside_tol) : r_(r), f_(f), outside_tol_(outside_tol) {}

    void run() {
        std::size_t i = 0;
        // Optional index records before the first sheet (DM-FORMAT 1.8):
        // skipped by their count of sheet-id records at [37,39).
        while (i < r_.size() && r_[i].substr(0, 2) == "I ") {
            const auto n = r_.integer(i, 37, 39, "index record count").value_or(0);
            skip(i, n, "index record");
            i += 1 + static_cast<std::size_t>(n);
        }
        if (i >= r_.size()) {
            if (r_.size() == 0) throw InputError(r_.path() + ": empty file, no DM records");
            r_.fail(i - 1, "no sheet header (M record) in the file");
        }
        while (i < r_.size()) {
            const std::string_view rec = r_[i];
            const std::string_view tag = rec.substr(0, 2);
            if (tag == "M ") {
                i = sheet_header(i);
            } else if (f_.sheets.empty()) {
                r_.fail(i, "expected a sheet header (M record), found record type '" + shown(tag) + "'");
            } else if (tag == "H ") {
                group_header(i);
                ++i;
            } else if (rec[0] == 'E' && rec[1] >= '1' && rec[1] <= '8') {
                i = element(i);
            } else if (tag == "G " || tag == "T ") {
                // Grid / TIN header: layout unverified (DM-FORMAT 1.8); the
                // count of following records is taken at [31,35) like E records.
                const auto n = r_.integer(i, 31, 35, "record count").value_or(0);
                skip(i, n, tag == "G " ? "grid header" : "TIN header");
                sheet().skipped_records += 1 + n;
                i += 1 + static_cast<std::size_t>(n);
            } else {
                r_.fail(i, "unknown record type '" + shown(tag) + "'");
            }
        }
    }

private:
    Sheet& sheet() { return f_.sheets.back(); }

    void skip(std::size_t i, std::int64_t n, const std::string& what) {
        if (n < 0) r_.fail(i, what + " has a negative record count " + std::to_string(n));
        const std::size_t left = r_.size() - i - 1;
        if (static_cast<std::uint64_t>(n) > left)
            r_.fail(i, what + " announces " + std::to_string(n) + " following records, but the file ends after " +
                           std::to_string(left));
    }

    void need(std::size_t i, std::size_t k, const char* what) {
        if (k >= r_.size()) r_.fail(i, std::string("the file ends inside ") + what);
    }

    // 図郭レコード (a), (b), (c), then (修正回数 + 1) x [(d), (e), (f) x (d)[9]].
    std::size_t sheet_header(std::size_t i) {
        Sheet s;
        SheetHeader& h = s.header;
        h.record = static_cast<std::int64_t>(i + 1);
        const std::string_view a = r_[i];
        h.sheet_id = trimmed(a.substr(2, 8));
        h.name = iconv_(a.substr(10, 20), r_.where(i) + "sheet name: ");
        h.map_level = static_cast<int>(r_.required(i, 30, 35, "map level"));
        h.title = iconv_(a.substr(35, 30), r_.where(i) + "title: ");
        h.revisions = static_cast<int>(r_.integer(i, 65, 67, "revision count").value_or(0));
        if (h.revisions < 0) r_.fail(i, "negative revision count " + std::to_string(h.revisions));

        const std::size_t b = i + 1;
        need(i, b, "the sheet header group (record (b) missing)");
        if (r_[b].substr(0, 2) == "H " || r_[b].substr(0, 2) == "M ")
            r_.fail(b, "the sheet header group ends early: expected corner record (b)");
        h.sw_x = r_.required(b, 0, 7, "south-west corner X");
        h.sw_y = r_.required(b, 7, 14, "south-west corner Y");
        h.ne_x = r_.required(b, 14, 21, "north-east corner X");
        h.ne_y = r_.required(b, 21, 28, "north-east corner Y");
        h.element_count = r_.integer(b, 28, 37, "element count").value_or(0);
        h.record_count = r_.integer(b, 37, 44, "record count").value_or(0);
        h.unit_code = static_cast<int>(r_.required(b, 44, 47, "coordinate unit"));
        h.unit_m = unit_metres(h.unit_code);
        if (h.unit_m == 0)
            r_.fail(b, "unknown coordinate unit code " + std::to_string(h.unit_code) +
                           " (known: 1 = mm, 10 = cm, 999 = m)");
        h.nw_x = r_.integer(b, 47, 54, "north-west corner X").value_or(h.ne_x);
        h.nw_y = r_.integer(b, 54, 61, "north-west corner Y").value_or(h.sw_y);
        h.se_x = r_.integer(b, 61, 68, "south-east corner X").value_or(h.sw_x);
        h.se_y = r_.integer(b, 68, 75, "south-east corner Y").value_or(h.ne_y);
        if (h.ne_x <= h.sw_x || h.ne_y <= h.sw_y)
            r_.fail(b, "sheet corners are not south-west below north-east (SW " + std::to_string(h.sw_x) +
                           " " + std::to_string(h.sw_y) + ", NE " + std::to_string(h.ne_x) + " " +
                           std::to_string(h.ne_y) + ")");

        const std::size_t c = i + 2;
        need(i, c, "the sheet header group (record (c) missing)");
        for (int k = 0; k < 8; ++k) h.neighbours[k] = trimmed(r_[c].substr(8 * k, 8));

        std::size_t j = i + 3;
        for (int rev = 0; rev <= h.revisions; ++rev) {
            need(i, j + 1, "the sheet header group (revision records (d)(e))");
            const auto nf = r_.integer(j, 9, 10, "number of (f) records").value_or(0);
            const std::size_t e = j + 1;
            // Fractions of the SW corner from the last (e); dmprovider's scale.
            const double scale = h.map_level < 2500 ? 0.001 : 0.01;
            h.frac_x = static_cast<double>(r_.integer(e, 40, 44, "corner fraction X").value_or(0)) * scale;
            h.frac_y = static_cast<double>(r_.integer(e, 44, 48, "corner fraction Y").value_or(0)) * scale;
            j = e + 1 + static_cast<std::size_t>(nf);
            if (j > r_.size()) r_.fail(e, "the file ends inside the sheet header group ((f) records)");
        }
        f_.sheets.push_back(std::move(s));
        layer_ = 0;
        return j;
    }

    void group_header(std::size_t i) {
        const int code = static_cast<int>(r_.required(i, 2, 6, "classification code"));
        const int level = r_.small(i, 16, 18, "hierarchy level");
        if (level <= 1) layer_ = code;
        ++sheet().h_records;
    }

    // Reads `n` coordinates from the records after i (2D: 6 per record of
    // 14 bytes; 3D: 4 per record of 21 bytes; DM-FORMAT 1.6).
    void coordinates(std::size_t i, Element& el, int n, bool three_d) {
        const int per = three_d ? 4 : 6;
        const int width = three_d ? 21 : 14;
        el.points.resize(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k) {
            const std::size_t rec = i + 1 + static_cast<std::size_t>(k / per);
            const std::size_t off = static_cast<std::size_t>((k % per) * width);
            RawPoint& p = el.points[static_cast<std::size_t>(k)];
            p.x = r_.required(rec, off, off + 7, "coordinate X");
            p.y = r_.required(rec, off + 7, off + 14, "coordinate Y");
            if (three_d) p.z = r_.required(rec, off + 14, off + 21, "coordinate Z");
        }
    }

    std::size_t element(std::size_t i) {
        Element el;
        el.type = r_[i][1] - '0';
        el.record = static_cast<std::int64_t>(i + 1);
        el.layer = layer_;
        el.code = static_cast<int>(r_.required(i, 2, 6, "classification code"));
        el.region = r_.small(i, 6, 8, "region class");
        el.info = r_.small(i, 8, 12, "information class");
        el.element_id = static_cast<int>(r_.required(i, 12, 16, "element id"));
        el.level = r_.small(i, 16, 18, "hierarchy level");
        el.figure_kind = r_.small(i, 18, 20, "figure kind");
        el.data_kind = static_cast<int>(r_.required(i, 20, 21, "data kind"));
        el.precision = r_.small(i, 21, 23, "precision class");
        el.annotation_kind = r_.small(i, 23, 24, "annotation class");
        el.displacement = r_.small(i, 24, 26, "displacement class");
        el.break_kind = r_.small(i, 26, 27, "break class");
        el.data_count = static_cast<int>(r_.required(i, 27, 31, "data count"));
        el.record_count = static_cast<int>(r_.required(i, 31, 35, "record count"));
        el.anchor_x = r_.integer(i, 35, 42, "anchor X");
        el.anchor_y = r_.integer(i, 42, 49, "anchor Y");
        el.attr_value = r_.integer(i, 49, 56, "attribute value");
        el.acquired = r_.small(i, 65, 69, "acquisition date");

        const std::string tag = element_tag(el);
        if (el.data_count < 0) r_.fail(i, tag + ": negative data count " + std::to_string(el.data_count));
        skip(i, el.record_count, tag);
        const auto expect_records = [&](int want, const std::string& why) {
            if (el.record_count != want)
                r_.fail(i, tag + ": record count " + std::to_string(el.record_count) +
                               " does not match data count " + std::to_string(el.data_count) + " (" + why +
                               " need " + std::to_string(want) + ")");
        };

        switch (el.type) {
            case 1: case 2: case 3: case 4: case 6: {
                const bool three_d = el.data_kind == 3 || el.data_kind == 6;
                if (el.data_kind != 2 && !three_d)
                    r_.fail(i, tag + ": data kind " + std::to_string(el.data_kind) +
                                   " cannot carry coordinates (expected 2, 3 or 6)");
                const int per = three_d ? 4 : 6;
                expect_records((el.data_count + per - 1) / per, three_d ? "3D records" : "2D records");
                if (el.type == 1 && el.data_count < 3)
                    r_.fail(i, tag + ": a polygon needs at least 3 points, has " + std::to_string(el.data_count));
                if (el.type == 2 && el.data_count < 2)
                    r_.fail(i, tag + ": a line needs at least 2 points, has " + std::to_string(el.data_count));
                if ((el.type == 3 || el.type == 4) && el.data_count != 3)
                    r_.fail(i, tag + ": a circle or arc is given by 3 points, has " + std::to_string(el.data_count));
                if (el.type == 6 && (el.data_count == 0 || el.data_count % 2 != 0))
                    r_.fail(i, tag + ": a direction element needs pairs of points, has " +
                                   std::to_string(el.data_count));
                coordinates(i, el, el.data_count, three_d);
                break;
            }
            case 5: {
                if (el.data_count > 0) {
                    // A cloud of points in data records (標高点群), DM-FORMAT 1.5.
                    const bool three_d = el.data_kind == 3 || el.data_kind == 6;
                    if (el.data_kind != 2 && !three_d)
                        r_.fail(i, tag + ": data kind " + std::to_string(el.data_kind) + " with " +
                                       std::to_string(el.data_count) + " points in data records");
                    const int per = three_d ? 4 : 6;
                    expect_records((el.data_count + per - 1) / per, three_d ? "3D records" : "2D records");
                    coordinates(i, el, el.data_count, three_d);
                } else {
                    if (el.record_count != 0)
                        r_.fail(i, tag + ": a point with inline coordinates (data count 0) has no data records, "
                                       "but the record count is " + std::to_string(el.record_count));
                    if (!el.anchor_x || !el.anchor_y) r_.fail(i, tag + ": point coordinates (bytes 35-48) are blank");
                    RawPoint p{*el.anchor_x, *el.anchor_y, std::nullopt};
                    if (el.data_kind == 3 || el.data_kind == 6) p.z = el.attr_value;
                    el.points.push_back(p);
                }
                break;
            }
            case 7: {
                if (!el.anchor_x || !el.anchor_y) r_.fail(i, tag + ": annotation anchor (bytes 35-48) is blank");
                // 注記区分 1: full-width, 2 bytes per character (DM-FORMAT 1.5).
                const std::size_t bytes =
                    static_cast<std::size_t>(el.data_count) * (el.annotation_kind == 1 ? 2u : 1u);
                const std::size_t need_recs = (bytes + 63) / 64;
                if (static_cast<std::size_t>(el.record_count) < need_recs || (bytes > 0 && el.record_count == 0))
                    expect_records(static_cast<int>(need_recs), "annotation records of 64 text bytes");
                std::string raw;
                raw.reserve(static_cast<std::size_t>(el.record_count) * 64);
                for (int k = 0; k < el.record_count; ++k) raw.append(r_[i + 1 + k].substr(20, 64));
                raw.resize(bytes);
                if (el.record_count > 0) {
                    el.vertical = r_.small(i + 1, 0, 1, "writing direction");
                    el.angle = r_.small(i + 1, 1, 8, "annotation angle");
                    el.char_size = r_.small(i + 1, 8, 13, "character size");
                }
                el.text = iconv_(raw, r_.where(i) + tag + ": ");
                el.points.push_back(RawPoint{*el.anchor_x, *el.anchor_y, std::nullopt});
                break;
            }
            case 8:
                // 属性 records: layout unknown (DM-FORMAT 1.5); skipped by count.
                sheet().skipped_records += el.record_count;
                break;
        }
        check_inside(i, el);
        sheet().elements.push_back(std::move(el));
        return i + 1 + static_cast<std::size_t>(sheet().elements.back().record_count);
    }

    // Relative coordinates lie in 0..extent (DM-FORMAT 1.6); a vertex farther
    // out than the tolerance (1 m by default) is corrupt data, not a survey detail.
    void check_inside(std::size_t i, const Element& el) {
        const SheetHeader& h = sheet().header;
        const double tol = outside_tol_ / h.unit_m;
        const double xmax = static_cast<double>(h.ne_x - h.sw_x) / h.unit_m + tol;
        const double ymax = static_cast<double>(h.ne_y - h.sw_y) / h.unit_m + tol;
        const bool inline_pt = el.type == 7 || (el.type == 5 && el.data_count == 0);
        for (std::size_t k = 0; k < el.points.size(); ++k) {
            const RawPoint& p = el.points[k];
            const double x = static_cast<double>(p.x), y = static_cast<double>(p.y);
            if (x < -tol || x > xmax || y < -tol || y > ymax) {
                const int per = (el.data_kind == 3 || el.data_kind == 6) ? 4 : 6;
                const std::size_t rec = inline_pt ? i : i + 1 + k / static_cast<std::size_t>(per);
                char buf[160];
                std::snprintf(buf, sizeof buf,
                              "point %zu (X %.3f m, Y %.3f m from the south-west corner) lies outside the "
                              "sheet (%.0f x %.0f m)",
                              k + 1, x * h.unit_m, y * h.unit_m, (xmax - tol) * h.unit_m,
                              (ymax - tol) * h.unit_m);
                r_.fail(rec, element_tag(el) + ": " + buf);
            }
        }
    }

    Records& r_;
    File& f_;
    Iconv iconv_;
    int layer_ = 0;
    double outside_tol_;
};

}  // namespace

double unit_metres(int unit_code) {
    switch (unit_code) {
        case 1: return 0.001;
        case 10: return 0.01;
        case 999: return 1.0;
        default: return 0.0;
    }
}

std::string sjis_to_utf8(std::string_view sjis, const std::string& where) {
    Iconv cv;
    return cv(sjis, where.empty() ? std::string() : where + ": ");
}

File parse(std::string_view bytes, const std::string& path, double outside_tolerance_m) {
    File f;
    f.path = path;
    Records r(split_records(bytes, path, f), path);
    f.records = static_cast<std::int64_t>(r.size());
    Parser p(r, f, outside_tolerance_m);
    p.run();
    return f;
}

File parse_file(const std::string& path, double outside_tolerance_m) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path + ": read error");
    const std::string bytes = ss.str();
    return parse(bytes, path, outside_tolerance_m);
}

}  // namespace cmd::dm
