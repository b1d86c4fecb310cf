// ContourElevationInference, preparation (SPEC 6): the contour features as
// lines, duplicates dropped, pieces cut at sheet edges joined at their ends;
// the segment indexes the rules query.
#include "contour_inference_detail.hpp"

#include <functional>
#include <numeric>
#include <unordered_map>

namespace cmd::terrain::inference {

void ContourElevationInference::prepare() {
    r_.features = layer_.features.size();
    feature_line_.assign(layer_.features.size(), -1);
    struct Piece {
        std::vector<P> pts;
        std::size_t feature;
        Kind kind;
        bool depression;
        double z;
    };
    std::vector<Piece> pieces;
    std::map<std::vector<std::int64_t>, std::size_t> seen;  // canonical vertex key -> piece
    std::vector<std::int64_t> dup_of(layer_.features.size(), -1);
    for (std::size_t f = 0; f < layer_.features.size(); ++f) {
        const Feature& feat = layer_.features[f];
        if (feat.parts.empty() || feat.parts[0].size() < 2) continue;
        Piece pc;
        pc.feature = f;
        pc.kind = kind_of(feat, &pc.depression);
        if (pc.kind != Kind::Unknown) has_kinds_ = true;
        if (pc.kind == Kind::Index) has_index_ = true;
        pc.z = stored_z(feat);
        // A multi-part contour feature is taken part by part as one chain.
        for (const auto& part : feat.parts)
            for (const auto& n : part)
                if (pc.pts.empty() || pc.pts.back().x != n.x || pc.pts.back().y != n.y) pc.pts.push_back({n.x, n.y});
        if (pc.pts.size() < 2) continue;
        // Duplicates, either direction: key on the vertices rounded to 1 mm.
        std::vector<std::int64_t> k1, k2;
        for (auto& p : pc.pts) { k1.push_back(std::llround(p.x * 1000)); k1.push_back(std::llround(p.y * 1000)); }
        for (auto it = pc.pts.rbegin(); it != pc.pts.rend(); ++it) {
            k2.push_back(std::llround(it->x * 1000)); k2.push_back(std::llround(it->y * 1000));
        }
        const auto& key = std::min(k1, k2);
        if (auto it = seen.find(key); it != seen.end()) {
            dup_of[f] = std::int64_t(pieces[it->second].feature);
            ++r_.duplicates_dropped;
            continue;
        }
        seen.emplace(key, pieces.size());
        pieces.push_back(std::move(pc));
    }

    // Join at end points: cluster the ends within the tolerance (a hash grid
    // of cell = tolerance); a cluster of exactly two ends joins them. Three or
    // more ends at one place are ambiguous and stay apart.
    const double tol = std::max(o_.join_tolerance, 1e-9);
    const std::size_t ne = pieces.size() * 2;
    std::vector<std::size_t> parent(ne);
    std::iota(parent.begin(), parent.end(), 0);
    std::function<std::size_t(std::size_t)> find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    auto end_pt = [&](std::size_t e) { return e % 2 ? pieces[e / 2].pts.back() : pieces[e / 2].pts.front(); };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
    auto cell_key = [&](std::int64_t cx, std::int64_t cy) { return cx * 73856093LL ^ cy * 19349663LL; };
    for (std::size_t e = 0; e < ne; ++e) {
        P p = end_pt(e);
        cells[cell_key(std::int64_t(std::floor(p.x / tol)), std::int64_t(std::floor(p.y / tol)))].push_back(e);
    }
    for (std::size_t e = 0; e < ne; ++e) {
        P p = end_pt(e);
        const auto cx = std::int64_t(std::floor(p.x / tol)), cy = std::int64_t(std::floor(p.y / tol));
        for (int ox = -1; ox <= 1; ++ox)
            for (int oy = -1; oy <= 1; ++oy) {
                auto it = cells.find(cell_key(cx + ox, cy + oy));
                if (it == cells.end()) continue;
                for (std::size_t e2 : it->second)
                    if (e2 != e && dist2(p, end_pt(e2)) <= tol * tol) parent[find(e)] = find(e2);
            }
    }
    std::unordered_map<std::size_t, std::vector<std::size_t>> clusters;
    for (std::size_t e = 0; e < ne; ++e) clusters[find(e)].push_back(e);
    std::vector<std::int64_t> mate(ne, -1);  // the end joined to this end
    for (auto& [root, ends] : clusters) {
        if (ends.size() != 2) continue;
        const Piece &a = pieces[ends[0] / 2], &b = pieces[ends[1] / 2];
        // Join only what can be one contour: same kind, no conflicting stored z.
        if (a.kind != b.kind || a.depression != b.depression) continue;
        if (!std::isnan(a.z) && !std::isnan(b.z) && a.z != b.z) continue;
        mate[ends[0]] = std::int64_t(ends[1]);
        mate[ends[1]] = std::int64_t(ends[0]);
    }
    // Walk the chains of pieces.
    std::vector<char> used(pieces.size(), 0);
    auto make_line = [&](std::size_t start_piece, bool start_reversed) {
        Line L;
        std::size_t pc = start_piece;
        bool rev = start_reversed;
        L.kind = pieces[pc].kind;
        L.depression = pieces[pc].depression;
        while (true) {
            used[pc] = 1;
            const auto& pts = pieces[pc].pts;
            const std::size_t first = L.pts.empty() ? 0 : 1;  // shared end point once
            if (!rev) for (std::size_t k = first; k < pts.size(); ++k) L.pts.push_back(pts[k]);
            else for (std::size_t k = first; k < pts.size(); ++k) L.pts.push_back(pts[pts.size() - 1 - k]);
            L.features.push_back(pieces[pc].feature);
            if (!std::isnan(pieces[pc].z)) L.z = pieces[pc].z;
            const std::size_t exit_end = 2 * pc + (rev ? 0 : 1);
            const std::int64_t m = mate[exit_end];
            if (m < 0) break;
            const std::size_t npc = std::size_t(m) / 2;
            if (npc == pc && std::size_t(m) != exit_end) { L.closed = true; break; }  // its own other end
            if (used[npc]) { L.closed = true; break; }  // back at the start
            if (pc != npc) ++r_.joins;
            pc = npc;
            rev = (std::size_t(m) % 2) == 1;  // entered at its back end: walk it backwards
        }
        if (dist2(L.pts.front(), L.pts.back()) <= tol * tol) L.closed = true;
        if (L.closed && dist2(L.pts.front(), L.pts.back()) > 0) L.pts.push_back(L.pts.front());
        L.from_sheet = !std::isnan(L.z);
        L.xmin = L.xmax = L.pts[0].x;
        L.ymin = L.ymax = L.pts[0].y;
        for (auto& p : L.pts) {
            L.xmin = std::min(L.xmin, p.x); L.xmax = std::max(L.xmax, p.x);
            L.ymin = std::min(L.ymin, p.y); L.ymax = std::max(L.ymax, p.y);
        }
        for (std::size_t f : L.features) feature_line_[f] = std::int64_t(lines_.size());
        lines_.push_back(std::move(L));
    };
    // Chains with a free end first (start there), then cycles.
    for (std::size_t pc = 0; pc < pieces.size(); ++pc) {
        if (used[pc]) continue;
        if (mate[2 * pc] < 0) make_line(pc, false);
        else if (mate[2 * pc + 1] < 0) make_line(pc, true);
    }
    for (std::size_t pc = 0; pc < pieces.size(); ++pc)
        if (!used[pc]) make_line(pc, false);
    for (std::size_t f = 0; f < dup_of.size(); ++f)
        if (dup_of[f] >= 0) {
            const auto l = feature_line_[std::size_t(dup_of[f])];
            feature_line_[f] = l;
            if (l >= 0 && std::isnan(lines_[std::size_t(l)].z)) {
                // A duplicate that carries z labels its twin.
                const double z = stored_z(layer_.features[f]);
                if (!std::isnan(z)) { lines_[std::size_t(l)].z = z; lines_[std::size_t(l)].from_sheet = true; }
            }
        }
    r_.contours = lines_.size();
    for (auto& l : lines_)
        if (!l.from_sheet) ++r_.n0;
}

void ContourElevationInference::build_all_index() {
    std::vector<SegValue> v;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        if (!lines_[i].counted()) continue;
        for (std::uint32_t k = 0; k + 1 < lines_[i].pts.size(); ++k)
            v.push_back({BSeg(bp(lines_[i].pts[k]), bp(lines_[i].pts[k + 1])), i, k});
    }
    all_ = SegTree(v);  // packing construction
}

void ContourElevationInference::build_labelled_index() {
    std::vector<SegValue> v;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        if (!lines_[i].counted() || !lines_[i].labelled()) continue;
        for (std::uint32_t k = 0; k + 1 < lines_[i].pts.size(); ++k)
            v.push_back({BSeg(bp(lines_[i].pts[k]), bp(lines_[i].pts[k + 1])), i, k});
    }
    lab_ = SegTree(v);
}

}  // namespace cmd::terrain::inference
