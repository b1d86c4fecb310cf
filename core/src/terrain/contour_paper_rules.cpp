// ContourElevationInference, the paper's rules (paper 2.(1)a, SPEC 6): (a) a
// point with z labels its nearest contour; (b) from each labelled contour to
// its nearest labelled one below, (c) the n contours the segment between them
// crosses are labelled when (n + 1) dz is their difference; with the guard.
#include "contour_inference_detail.hpp"

namespace cmd::terrain::inference {

// The nearest contour to a point p lies next to p with no contour between
// (else that one would be nearer), so the terrain from p to it stays inside
// one interval: its level is the multiple of dz just below or just above z_p,
// or, when z_p is itself a level, that level or one dz either side (p may be
// a summit near no line of its own level). Only a point that lies on the
// contour (much nearer to it than to any other) takes the contour's level as
// its own.
std::vector<double> ContourElevationInference::level_candidates_for_point(const Line& l, double zp, bool on_line) const {
    std::vector<double> c;
    double k;
    if (near_multiple(zp, dz_, o_.level_tolerance, &k)) {
        if (on_line) c = {k * dz_};
        else c = {(k - 1) * dz_, k * dz_, (k + 1) * dz_};
    } else {
        c = {std::floor(zp / dz_) * dz_, std::ceil(zp / dz_) * dz_};
    }
    std::vector<double> out;
    for (double z : c)
        if (level_fits_kind(l, z)) out.push_back(z);
    return out;
}

void ContourElevationInference::step_a() {
    if (!points_) return;
    std::map<std::uint32_t, std::set<double>> proposed;
    std::map<std::uint32_t, std::vector<std::vector<double>>> ambiguous;
    std::map<std::uint32_t, std::vector<PointAt>> ambiguous_at;
    for (const Feature& f : points_->features) {
        if (f.parts.empty() || f.parts[0].empty()) continue;
        const Node& n = f.parts[0][0];
        double zp = n.z;
        if (std::isnan(zp)) zp = f.get_real("z").value_or(kNaN);
        if (!std::isfinite(zp)) continue;
        // Two nearest segments: if the second belongs to another line at the
        // same distance, the nearest contour is ambiguous.
        std::vector<SegValue> near;
        const BPoint q(n.x, n.y);
        all_.query(bgi::nearest(q, 4), std::back_inserter(near));
        if (near.empty()) continue;
        std::map<std::uint32_t, double> by_line;
        for (auto& s : near) {
            const double d = bg::distance(q, s.seg);
            auto [it, fresh] = by_line.emplace(s.line, d);
            if (!fresh) it->second = std::min(it->second, d);
        }
        double best = std::numeric_limits<double>::infinity(), second = best;
        std::uint32_t bl = 0;
        for (auto& [line, d] : by_line)
            if (d < best) { second = best; best = d; bl = line; }
            else if (d < second) second = d;
        if (second - best <= 1e-6 * (1 + best)) continue;
        if (!std::isfinite(second)) {
            // Fewer than two lines among the 4 nearest segments: measure the next line properly.
            std::vector<SegValue> other;
            all_.query(bgi::nearest(q, 1) && bgi::satisfies([&](const SegValue& v) { return v.line != bl; }),
                       std::back_inserter(other));
            if (!other.empty()) second = bg::distance(q, other[0].seg);
        }
        Line& l = lines_[bl];
        const bool on_line = best <= o_.on_line_fraction * second;
        auto cand = level_candidates_for_point(l, zp, on_line);
        if (cand.size() == 1) proposed[bl].insert(cand[0]);
        else if (cand.size() >= 2) {
            ++r_.points_ambiguous;
            ambiguous[bl].push_back(cand);
            ambiguous_at[bl].push_back({n.x, n.y, zp});
        }
    }
    for (auto& [li, zs] : proposed) {
        Line& l = lines_[li];
        if (zs.size() != 1) { l.contested = true; ++r_.conflicts; continue; }
        const double z = *zs.begin();
        if (l.labelled()) {
            if (std::abs(l.z - z) > 1e-6 * dz_) { l.contested = !l.from_sheet; ++r_.conflicts; }
            continue;
        }
        l.z = z;
        ++r_.by_points;
        r_.points_used += 1;
        fresh_.push_back(li);
    }
    if (o_.mode == InferenceMode::Extended) constrain_by_ambiguous_points(ambiguous, ambiguous_at);
}

// The closest approach of l_i to the labelled contours on one side, found
// from l_i's vertices (a point query is much cheaper than a segment one):
// every 8th vertex first, then every vertex around the best of those. The
// pair may miss the exact closest pair by part of a segment, or a partner
// that is nearest only along a few vertices; neither matters for (c), whose
// count check holds along any segment between two labelled contours.
bool ContourElevationInference::nearest_labelled(std::uint32_t i, bool lower, std::uint32_t& j, P& pi, P& pj,
                                                 double& d) const {
    const Line& li = lines_[i];
    const double zi = li.z, eps = 1e-6 * dz_;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    bool found = false, none = false;
    std::vector<SegValue> out;
    const std::size_t nv = li.closed ? li.pts.size() - 1 : li.pts.size();
    auto probe = [&](std::size_t k) {
        out.clear();
        const BPoint q(li.pts[k].x, li.pts[k].y);
        lab_.query(bgi::nearest(q, 1) && bgi::satisfies([&](const SegValue& v) {
                       const double z = lines_[v.line].z;
                       return lower ? z < zi - eps : z > zi + eps;
                   }),
                   std::back_inserter(out));
        if (out.empty()) { none = true; return; }  // none in that direction at all
        const auto& v = out[0];
        const Line& lj = lines_[v.line];
        const P to = closest_on_segment(li.pts[k], lj.pts[v.index], lj.pts[v.index + 1]);
        const double dd = dist2(li.pts[k], to);
        if (dd < best) { best = dd; best_k = k; j = v.line; pi = li.pts[k]; pj = to; found = true; }
    };
    constexpr std::size_t stride = 8;
    for (std::size_t k = 0; k < nv && !none; k += stride) probe(k);
    if (none) return false;
    if (nv > stride) {
        const std::size_t c = best_k;
        for (std::size_t o = 1; o < stride; ++o) {
            if (c >= o) probe(c - o);
            else if (li.closed) probe(c + nv - o);
            if (c + o < nv) probe(c + o);
            else if (li.closed) probe(c + o - nv);
        }
    }
    d = std::sqrt(best);
    return found;
}

// Counted contours crossing a-b, ordered from a, excluding the contours at
// its ends (where they touch them at the ends). False when the segment is
// not clean: it meets its own end contours elsewhere, touches another contour
// at an end, or one contour crosses it twice.
bool ContourElevationInference::crossings(P a, P b, std::uint32_t skip_a, std::uint32_t skip_b,
                                          std::vector<std::pair<double, std::uint32_t>>& hits) const {
    hits.clear();
    std::vector<SegValue> out;
    const BSeg q(bp(a), bp(b));
    all_.query(bgi::intersects(q), std::back_inserter(out));
    const double len = std::sqrt(dist2(a, b));
    const double end_tol = len > 0 ? 1e-7 * std::max(1.0, len) / len + 1e-9 : 1;  // in t
    std::map<std::uint32_t, double> first_t;
    for (auto& v : out) {
        const Line& l = lines_[v.line];
        const double t = crossing_t(a, b, l.pts[v.index], l.pts[v.index + 1]);
        if (t < 0) {
            // Parallel overlap with our own end contours is harmless; with another it is not clean.
            if (v.line == skip_a || v.line == skip_b) continue;
            return false;
        }
        const bool at_a = t <= end_tol, at_b = t >= 1 - end_tol;
        if (v.line == skip_a && at_a) continue;
        if (v.line == skip_b && at_b) continue;
        if (v.line == skip_a || v.line == skip_b) return false;
        if (at_a || at_b) return false;
        auto [it, fresh] = first_t.emplace(v.line, t);
        // The same contour met again: fine only at a shared vertex (same t).
        if (!fresh && std::abs(it->second - t) > end_tol) return false;
    }
    for (auto& [line, t] : first_t) hits.push_back({t, line});
    std::sort(hits.begin(), hits.end());
    return true;
}

// Steps (b) and (c): from each labelled contour to its nearest labelled
// contour below (upward: above, extended mode), label the n contours that
// the closest-pair segment crosses when (n + 1) dz equals the difference.
std::size_t ContourElevationInference::pass_bc(bool upward, std::map<std::uint32_t, double>& proposals,
                                               std::set<std::uint32_t>& bad) {
    std::size_t attempts = 0;
    auto& best = upward ? best_up_ : best_down_;
    auto& done = upward ? done_up_ : done_down_;
    std::vector<std::pair<double, std::uint32_t>> hits;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        Line& li = lines_[i];
        if (!li.counted() || !li.labelled()) continue;
        if (done[i]) {
            // Only a contour labelled since the last attempt, nearer than the
            // last partner and on the searched side, can change the outcome.
            bool stale = false;
            for (std::uint32_t m : fresh_) {
                const Line& lm = lines_[m];
                if (m == i || !lm.counted()) continue;
                if (upward ? lm.z <= li.z : lm.z >= li.z) continue;
                if (bbox_dist(li, lm) <= best[i]) { stale = true; break; }
            }
            if (!stale) continue;
        }
        done[i] = 1;
        ++attempts;
        std::uint32_t j;
        P pi, pj;
        double d;
        if (!nearest_labelled(i, !upward, j, pi, pj, d)) { best[i] = std::numeric_limits<double>::infinity(); continue; }
        best[i] = d;
        if (d <= 0) continue;
        if (!crossings(pi, pj, i, j, hits)) continue;
        const double diff = std::abs(li.z - lines_[j].z);
        const double n_expected = diff / dz_ - 1;
        if (std::abs(n_expected - double(hits.size())) > 1e-6) continue;
        // The guard: every crossed contour must accept its level.
        bool ok = true;
        for (std::size_t k = 0; k < hits.size() && ok; ++k) {
            const Line& c = lines_[hits[k].second];
            const double z = upward ? li.z + double(k + 1) * dz_ : li.z - double(k + 1) * dz_;
            if (c.contested || !level_fits_kind(c, z)) ok = false;
            else if (c.labelled() && std::abs(c.z - z) > 1e-6 * dz_) ok = false;
            else if (!c.cand.empty() &&
                     std::none_of(c.cand.begin(), c.cand.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                ok = false;
        }
        if (!ok) { ++r_.conflicts; continue; }
        for (std::size_t k = 0; k < hits.size(); ++k) {
            const std::uint32_t c = hits[k].second;
            if (lines_[c].labelled()) continue;
            const double z = upward ? li.z + double(k + 1) * dz_ : li.z - double(k + 1) * dz_;
            auto [it, fresh] = proposals.emplace(c, z);
            if (!fresh && std::abs(it->second - z) > 1e-6 * dz_) bad.insert(c);
        }
    }
    return attempts;
}

}  // namespace cmd::terrain::inference
