#pragma once
// The DM (数値地形図データ) record layer: bytes in, sheets and elements out.
// Layout as established in ../shared/DM-FORMAT.md (byte offsets [a,b) below
// refer to its section numbers). Parsing is driven by the counts in the
// records (レコード数, データ数, 修正回数, the (d)[9] count), never by
// scanning for the next tag, because untyped records may begin with anything.
//
// Depends only on cmdhub/error.hpp and iconv, so that the fuzz target can
// build it on its own.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cmd::dm {

// One vertex as stored: relative to the sheet's south-west corner, in the
// coordinate unit. X is north, Y is east (plane rectangular system).
struct RawPoint {
    std::int64_t x = 0, y = 0;
    std::optional<std::int64_t> z;  // 3D records (実データ区分 3 or 6)
};

// 図郭レコード (a)-(f), DM-FORMAT 1.3.
struct SheetHeader {
    std::string sheet_id;    // [2,10) trimmed, e.g. "02JF613"
    std::string name;        // [10,30) UTF-8
    int map_level = 0;       // [30,35)
    std::string title;       // [35,65) UTF-8
    int revisions = 0;       // [65,67) 修正回数
    // (b), metres. X north, Y east.
    std::int64_t sw_x = 0, sw_y = 0, ne_x = 0, ne_y = 0;
    std::int64_t nw_x = 0, nw_y = 0, se_x = 0, se_y = 0;
    std::int64_t element_count = 0;  // [28,37), the whole sheet
    std::int64_t record_count = 0;   // [37,44), records after the header group
    int unit_code = 0;               // [44,47): 1 mm, 10 cm, 999 m
    double unit_m = 0;               // metres per coordinate unit
    // Fractions of the SW corner (last (e), [40,44) and [44,48)), metres.
    double frac_x = 0, frac_y = 0;
    std::array<std::string, 8> neighbours;  // (c): NW, N, NE, E, SE, S, SW, W
    std::int64_t record = 0;                // 1-based record number of (a)
};

// E1..E8 要素レコード, DM-FORMAT 1.5, and what followed it.
struct Element {
    int type = 0;               // 1..8 (E1 面 ... E8 属性)
    int code = 0;               // [2,6) 分類コード
    int region = 0;             // [6,8) 地域分類
    int info = 0;               // [8,12) 情報分類
    int element_id = 0;         // [12,16) 要素識別番号
    int level = 0;              // [16,18) 階層レベル
    int figure_kind = 0;        // [18,20) 図形区分
    int data_kind = 0;          // [20] 実データ区分: 0 inline, 2 2D, 3/6 3D, 4 text
    int precision = 0;          // [21,23) 精度区分
    int annotation_kind = 0;    // [23] 注記区分: 1 full-width, 2 half-width
    int displacement = 0;       // [24,26) 転位区分
    int break_kind = 0;         // [26] 間断区分
    int data_count = 0;         // [27,31) データ数
    int record_count = 0;       // [31,35) レコード数
    std::optional<std::int64_t> anchor_x, anchor_y;  // [35,42) [42,49): E5, E7
    std::optional<std::int64_t> attr_value;          // [49,56) 属性数値, blank = absent
    int acquired = 0;           // [65,69) 取得年月 YYMM
    std::vector<RawPoint> points;  // E1-E4, E6 (and E5 as its anchor)
    // E7 annotation record, DM-FORMAT 1.7 (of the first record).
    std::string text;           // UTF-8
    int vertical = 0;           // [0] 縦横区分
    int angle = 0;              // [1,8)
    int char_size = 0;          // [8,13), 0.1 mm
    std::int64_t record = 0;    // 1-based record number of the E record
    int layer = 0;              // code of the enclosing layer header (H, level 1)
};

struct Sheet {
    SheetHeader header;
    std::vector<Element> elements;
    std::int64_t h_records = 0;        // layer and group headers seen
    std::int64_t skipped_records = 0;  // G/T/I blocks and E8 data skipped by count
};

struct File {
    std::string path;             // as given, for messages
    std::vector<Sheet> sheets;    // one per M group, in order
    std::int64_t records = 0;     // records in the file
    bool had_bom = false, had_eof_mark = false, lf_only = false;
};

// Parse a whole file held in memory. `path` only names the file in errors.
// Throws cmd::InputError("PATH: record N: problem") on malformed input,
// including a vertex more than `outside_tolerance_m` outside its sheet.
File parse(std::string_view bytes, const std::string& path, double outside_tolerance_m = 1.0);
// Read the file from disk and parse it.
File parse_file(const std::string& path, double outside_tolerance_m = 1.0);

// Shift_JIS (cp932) to UTF-8 via iconv; trailing blanks removed. Throws
// InputError with `where` as prefix when the bytes are not valid cp932.
std::string sjis_to_utf8(std::string_view sjis, const std::string& where);

// Metres per coordinate unit for the unit code of record (b), 0 if unknown.
double unit_metres(int unit_code);

}  // namespace cmd::dm
