#pragma once
// GSI Fundamental Geospatial Data (基盤地図情報), JPGIS GML: the parts the
// fgd reader takes, as the file has them (geographic coordinates, no CRS
// applied). ../shared/GEODATA.md; GSI 基盤地図情報 ダウンロードデータ
// ファイル仕様書 (DEM: 数値標高モデル; BldA: 建築物の外周線, Cstline: 海岸線).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cmd::fgd {

// 点の種別 (DEM point types), 2023 specification 5.0 included.
enum class PointType : std::uint8_t {
    Ground,      // 地表面
    Surface,     // 表層面
    Sea,         // 海水面
    InlandWater, // 内水面
    NoData,      // データなし
    Other,       // その他
    SeaBed,      // 海水底面
    InlandBed,   // 内水底面
};
const char* point_type_name(PointType);  // the Japanese name, UTF-8
constexpr int kPointTypes = 8;

constexpr float kNoValue = -9999.0f;  // the files' no-data value
inline bool is_no_value(float v) { return !(v > -9998.5f) || v != v; }

// One DEM element (a mesh): a regular grid of points in latitude/longitude.
struct DemTile {
    std::string mesh, type, srs, gml_id;  // e.g. "52387400", "5mメッシュ（標高）", "fguuid:jgd2011.bl"
    double lat0 = 0, lon0 = 0, lat1 = 0, lon1 = 0;  // the envelope: south-west and north-east corners, degrees
    std::size_t nx = 0, ny = 0;                     // points along x (east) and y (north)
    std::size_t start_x = 0, start_y = 0;           // gml:startPoint
    // Row by row from the north-west corner (index row * nx + col, row 0 the
    // northern one): value and type of each point; points before startPoint
    // or after the end of the tuple list are NoData with kNoValue.
    std::vector<float> z;
    std::vector<PointType> type_of;
    std::size_t tuples = 0;  // tuples in the file
    int line = 0;            // of the DEM element
    double dlat() const { return (lat1 - lat0) / double(ny); }
    double dlon() const { return (lon1 - lon0) / double(nx); }
};

// A feature with geometry: BldA (a polygon: outer ring, then holes) or
// Cstline (a line). Coordinates as (lat, lon) degrees, as in the file.
struct Feature {
    std::string element;  // "BldA", "Cstline"
    std::string gml_id, fid, type, name, dev_date, srs;
    int org_gi_level = -1;  // orgGILvl, -1 when absent
    std::vector<std::vector<std::pair<double, double>>> rings;
    std::vector<bool> hole;  // per ring: an interior ring
    int line = 0;
};

struct File {
    std::string path;
    std::string encoding;  // "" UTF-8, else what it was read as (CP932)
    std::vector<DemTile> dems;
    std::vector<Feature> features;
    std::map<std::string, std::size_t> skipped;  // other feature elements, by name
};

// Parses a whole file. Throws InputError "FILE: line N: problem" for
// malformed XML, a root element other than FGD's Dataset, a DEM without its
// envelope, grid or tuple list, a bad tuple, unknown point types, features
// without coordinates.
File parse_file(const std::string& path);
// "FILE: no ... element; it has ..." when the file holds nothing the reader
// takes (a folder of downloads holds other themes too), "" when it does.
std::string nothing_to_read(const File& f);
File parse(std::string_view bytes, const std::string& name);

// The geographic CRS (EPSG) of an FGD srsName, and a note when the label is
// read as another (JGD2024: horizontally JGD2011). Throws InputError for an
// unknown label.
struct SrsInfo {
    int epsg = 0;
    std::string note;
};
SrsInfo srs_info(const std::string& srs, const std::string& where);

}  // namespace cmd::fgd
