// ContourElevationInference: paper 2.(1)a steps (a)-(c), SPEC 6. The driver
// and the public API; the parts are listed in contour_inference_detail.hpp.
#include "cmdhub/terrain/contour_inference.hpp"

#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/report.hpp"
#include "cmdhub/text.hpp"
#include "contour_inference_detail.hpp"

namespace cmd::terrain {

InferenceMode inference_mode_from_string(const std::string& s) {
    if (s == "paper") return InferenceMode::Paper;
    if (s == "extended") return InferenceMode::Extended;
    throw OptionError("inference: unknown mode '" + s + "' (valid: paper, extended)");
}
const char* to_string(InferenceMode m) { return m == InferenceMode::Paper ? "paper" : "extended"; }

namespace inference {

void ContourElevationInference::choose_dz() {
    if (o_.dz) {
        if (!(*o_.dz > 0) || !std::isfinite(*o_.dz))
            throw OptionError("inference: dz must be a positive number of metres (got " + to_text(*o_.dz) + ")");
        dz_ = *o_.dz;
        r_.dz_source = "option";
    } else if (double e = estimate_contour_interval(layer_, o_.index_every); e > 0) {
        dz_ = e;
        r_.dz_source = "contours";
    } else if (o_.map_level_dz && *o_.map_level_dz > 0) {
        dz_ = *o_.map_level_dz;
        r_.dz_source = "map level";
    } else if (r_.n0 > 0) {
        throw InputError("inference: the contour interval dz is unknown (no contours carry z and the map level "
                         "gives none); give the contour interval");
    }
    r_.dz = dz_;
}

// Index contours lie on multiples of index_every x dz, main ones off them.
// Only used when the layer carries kinds at all.
bool ContourElevationInference::level_fits_kind(const Line& l, double z) const {
    double k;
    if (!near_multiple(z, dz_, 1e-6 * dz_, &k)) return false;
    if (!has_kinds_ || !has_index_ || o_.index_every <= 1) return true;
    const bool on_index = std::llround(k) % o_.index_every == 0;
    if (l.kind == Kind::Index) return on_index;
    if (l.kind == Kind::Main) return !on_index;
    return true;
}

std::size_t ContourElevationInference::apply(std::map<std::uint32_t, double>& proposals,
                                             std::set<std::uint32_t>& bad, std::size_t* counter) {
    std::size_t n = 0;
    for (auto& [c, z] : proposals) {
        Line& l = lines_[c];
        if (l.labelled()) continue;
        if (bad.count(c)) {
            if (!l.contested) { l.contested = true; ++r_.conflicts; }
            continue;
        }
        l.z = z;
        l.cand.clear();
        fresh_.push_back(c);
        ++*counter;
        ++n;
    }
    proposals.clear();
    bad.clear();
    return n;
}

void ContourElevationInference::write_back() {
    for (std::size_t f = 0; f < layer_.features.size(); ++f) {
        Feature& feat = layer_.features[f];
        const auto li = feature_line_[f];
        const bool own_z = !std::isnan(stored_z(feat));
        if (own_z) {
            if (!feat.attributes.count("z") || std::holds_alternative<std::monostate>(feat.attributes["z"]))
                feat.attributes["z"] = stored_z(feat);
            if (!feat.get_text("z_source")) feat.attributes["z_source"] = std::string("sheet");
            continue;
        }
        if (li >= 0 && lines_[std::size_t(li)].labelled()) {
            feat.attributes["z"] = lines_[std::size_t(li)].z;
            feat.attributes["z_source"] = std::string("inferred");
            if (truth_ && f < truth_->size() && std::isfinite((*truth_)[f])) {
                ++r_.truth_compared;
                if (std::abs((*truth_)[f] - lines_[std::size_t(li)].z) > 1e-6) ++r_.wrong;
            }
        } else {
            feat.attributes.try_emplace("z", std::monostate{});
            feat.attributes.try_emplace("z_source", std::monostate{});
        }
    }
    r_.truth_known = truth_ != nullptr;
    for (auto& l : lines_)
        if (!l.from_sheet && l.labelled()) ++r_.n;
    r_.r_percent = r_.n0 ? 100.0 * double(r_.n) / double(r_.n0) : 0.0;
}

InferenceResult ContourElevationInference::run() {
    Stopwatch clock;
    prepare();
    choose_dz();
    if (r_.n0 == 0 || dz_ <= 0) {
        write_back();
        r_.seconds = clock.seconds();
        return r_;
    }
    build_all_index();
    for (std::uint32_t i = 0; i < lines_.size(); ++i)
        if (lines_[i].labelled()) fresh_.push_back(i);
    step_a();
    best_down_.assign(lines_.size(), 0);
    best_up_.assign(lines_.size(), 0);
    done_down_.assign(lines_.size(), 0);
    done_up_.assign(lines_.size(), 0);
    std::map<std::uint32_t, double> proposals;
    std::set<std::uint32_t> bad;
    // Repeat (b)-(c) until nothing changes (the paper does one pass).
    while (true) {
        ++r_.iterations;
        build_labelled_index();
        // fresh_ (labelled since the last pass) is read by pass_bc's dirty test.
        pass_bc(false, proposals, bad);
        if (o_.mode == InferenceMode::Extended) pass_bc(true, proposals, bad);
        fresh_.clear();
        std::size_t changed = apply(proposals, bad, &r_.by_crossings);
        if (changed == 0 && o_.mode == InferenceMode::Extended && o_.adjacency) {
            // Slower, local rule only when the crossings give nothing more.
            pass_adjacency(proposals, bad);
            changed = apply(proposals, bad, &r_.by_index);
        }
        if (changed == 0) break;
    }
    write_back();
    r_.seconds = clock.seconds();
    return r_;
}

}  // namespace inference

using inference::ContourElevationInference;
using inference::Kind;

InferenceResult infer_contour_elevations(ShapeLayer& contours, const ShapeLayer* points,
                                         const InferenceOptions& options, const std::vector<double>* truth) {
    return ContourElevationInference(contours, points, options, truth).run();
}

double estimate_contour_interval(const ShapeLayer& contours, int index_every) {
    std::set<std::int64_t> levels;  // cm
    bool only_index = true;
    for (const auto& f : contours.features) {
        bool dep;
        const Kind k = inference::kind_of(f, &dep);
        if (k == Kind::Auxiliary) continue;
        const double z = inference::stored_z(f);
        if (!std::isfinite(z)) continue;
        levels.insert(std::llround(z * 100));
        if (k != Kind::Index) only_index = false;
    }
    if (levels.size() < 2) return 0;
    std::map<std::int64_t, std::size_t> count;
    for (auto it = std::next(levels.begin()); it != levels.end(); ++it) ++count[*it - *std::prev(it)];
    std::int64_t best = 0;
    std::size_t bc = 0;
    for (auto& [d, c] : count)
        if (c > bc) { bc = c; best = d; }
    // Only index contours carry z: their spacing is index_every intervals.
    if (only_index && index_every > 1) return double(best) / 100.0 / index_every;
    return double(best) / 100.0;
}

nlohmann::json InferenceResult::to_json() const {
    nlohmann::json j = {{"features", features}, {"duplicates_dropped", duplicates_dropped}, {"joins", joins},
                        {"contours", contours}, {"N0", n0}, {"N", n}, {"R_percent", r_percent}, {"dz", dz},
                        {"dz_source", dz_source}, {"iterations", iterations}, {"by_points", by_points},
                        {"by_crossings", by_crossings}, {"by_index", by_index}, {"by_nesting", by_nesting},
                        {"conflicts", conflicts}, {"points_ambiguous", points_ambiguous}, {"seconds", seconds}};
    if (truth_known) {
        j["truth_compared"] = truth_compared;
        j["wrong_labels"] = wrong;
    }
    return j;
}

std::string InferenceResult::summary() const {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "contour inference: N0 " << n0 << ", N " << n << ", R " << r_percent << " %, dz ";
    s.precision(2);
    s << dz << " m (" << dz_source << ")";
    if (truth_known) s << ", wrong labels " << wrong << " of " << truth_compared;
    return s.str();
}

}  // namespace cmd::terrain
