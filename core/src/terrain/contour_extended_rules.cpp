// ContourElevationInference, beyond the paper (--inference extended): the
// two candidate levels a point leaves as a constraint, closed-ring nesting,
// and adjacency (a contour with no contour between it and a labelled one).
// Crossings upward from a labelled contour are the paper's pass_bc(true).
#include "contour_inference_detail.hpp"

namespace cmd::terrain::inference {

// Extended, after step (a): a point whose nearest contour could be on two
// levels keeps both as a constraint for the later rules (several points on
// one line intersect their sets), and an innermost closed ring with such
// points inside takes the level on the ground's side of them (nesting).
void ContourElevationInference::constrain_by_ambiguous_points(const std::map<std::uint32_t, std::vector<std::vector<double>>>& ambiguous,
                                                             const std::map<std::uint32_t, std::vector<PointAt>>& ambiguous_at) {
    for (auto& [li, sets] : ambiguous) {
        Line& l = lines_[li];
        if (l.labelled() || l.contested) continue;
        std::vector<double> c = sets[0];
        for (auto& s : sets) {
            std::vector<double> keep;
            for (double z : c)
                if (std::find(s.begin(), s.end(), z) != s.end()) keep.push_back(z);
            c = keep;
        }
        if (c.empty()) { l.contested = true; ++r_.conflicts; continue; }
        l.cand = c;
        // Nesting: a point inside a closed ring with no other contour inside
        // lies on the ring's summit (or pit, for a depression contour), so the
        // ring is the level just below (above) the point. Only where the data
        // marks depressions (it carries kinds).
        if (!o_.rings_enclose_higher_ground || !has_kinds_ || !l.closed) continue;
        std::vector<P> ring = l.pts;
        auto inside = [&](P p) {
            bool in = false;
            for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++)
                if ((ring[a].y > p.y) != (ring[b].y > p.y) &&
                    p.x < (ring[b].x - ring[a].x) * (p.y - ring[a].y) / (ring[b].y - ring[a].y) + ring[a].x)
                    in = !in;
            return in;
        };
        bool all_in = true;
        double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
        for (const PointAt& p : ambiguous_at.at(li)) {
            all_in = all_in && inside({p.x, p.y});
            zmin = std::min(zmin, p.z);
            zmax = std::max(zmax, p.z);
        }
        if (!all_in) continue;
        bool innermost = true;
        for (std::uint32_t m = 0; m < lines_.size() && innermost; ++m) {
            if (m == li || !lines_[m].counted()) continue;
            const Line& o = lines_[m];
            if (o.xmin < l.xmin || o.xmax > l.xmax || o.ymin < l.ymin || o.ymax > l.ymax) continue;
            if (inside(o.pts[0])) innermost = false;
        }
        if (!innermost) continue;
        // Inside a hill ring the ground is above the ring: keep the levels
        // below the points (above them for a depression contour).
        std::vector<double> side;
        for (double z : c)
            if (l.depression ? z > zmax + 1e-9 : z < zmin - 1e-9) side.push_back(z);
        if (side.size() != 1) continue;
        const double z = side[0];
        l.z = z;
        l.cand.clear();
        ++r_.by_nesting;
        fresh_.push_back(li);
    }
}

// Extended: a contour with no other contour between it and a labelled one is
// on the same level or one dz away; several such neighbours, the kind's
// regularity (index contours on every fifth level) and the candidates a point
// gave intersect to one level or none.
std::size_t ContourElevationInference::pass_adjacency(std::map<std::uint32_t, double>& proposals,
                                                      std::set<std::uint32_t>& bad) {
    std::size_t labelled = 0;
    std::vector<std::pair<double, std::uint32_t>> hits;
    std::vector<SegValue> out;
    for (std::uint32_t i = 0; i < lines_.size(); ++i) {
        Line& c = lines_[i];
        if (!c.counted() || c.labelled() || c.contested || proposals.count(i)) continue;
        // Witnesses from up to 16 vertices spread along the contour.
        std::vector<double> cand;
        bool any = false;
        int witnesses = 0;
        const std::size_t nv = c.pts.size(), step = std::max<std::size_t>(1, nv / 16);
        std::set<std::uint32_t> partners, blocked;
        for (std::size_t k = 0; k < nv; k += step) {
            out.clear();
            const BPoint q(c.pts[k].x, c.pts[k].y);
            lab_.query(bgi::nearest(q, 1), std::back_inserter(out));
            if (out.empty()) break;
            const Line& l = lines_[out[0].line];
            const P to = closest_on_segment(c.pts[k], l.pts[out[0].index], l.pts[out[0].index + 1]);
            if (dist2(to, c.pts[k]) <= 0) continue;
            if (!crossings(c.pts[k], to, i, out[0].line, hits) || !hits.empty()) {
                blocked.insert(out[0].line);
                continue;
            }
            ++witnesses;
            partners.insert(out[0].line);
            std::vector<double> w = {l.z - dz_, l.z, l.z + dz_};
            if (!any) { cand = w; any = true; }
            else {
                std::vector<double> keep;
                for (double z : cand)
                    if (std::any_of(w.begin(), w.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                        keep.push_back(z);
                cand = keep;
            }
        }
        // Two witnesses at least: one closest approach through a gap in a
        // broken contour must not decide alone.
        if (!any || witnesses < 2) continue;
        // A partner seen sometimes with contours between and sometimes without
        // hints at a gap: skip rather than risk it.
        bool mixed = false;
        for (auto p : partners) mixed = mixed || blocked.count(p);
        if (mixed) continue;
        std::vector<double> keep;
        for (double z : cand) {
            if (!level_fits_kind(c, z)) continue;
            if (!c.cand.empty() &&
                std::none_of(c.cand.begin(), c.cand.end(), [&](double v) { return std::abs(v - z) < 1e-6 * dz_; }))
                continue;
            keep.push_back(z);
        }
        if (keep.size() != 1) continue;
        proposals.emplace(i, keep[0]);
        ++labelled;
        (void)bad;
    }
    return labelled;
}

}  // namespace cmd::terrain::inference
