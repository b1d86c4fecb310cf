#pragma once
// ContourElevationInference (SPEC 6, paper 2.(1)a): gives z to contours that
// arrive without it, from points with z and from the labelled contours
// themselves. Works on a `contours` layer as cmd_schema/layers.md names it:
// fills the attributes `z` (real) and `z_source` ("inferred") of every feature
// it labels and leaves the others null. Features that already carry `z` are
// labelled contours from the start (`z_source` "sheet").
//
// The guard: a contour is labelled only when the label cannot be wrong given
// complete contours (z on the contour interval, one candidate, no conflict).
// A skipped contour is always better than a wrong one.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmdhub/shape.hpp"

namespace cmd::terrain {

enum class InferenceMode {
    Paper,     // (a), (b), (c) of the paper, iterated, with the guard
    Extended,  // also higher labelled neighbours, index contours, ring nesting
};
InferenceMode inference_mode_from_string(const std::string&);  // "paper"|"extended"; throws OptionError
const char* to_string(InferenceMode);

struct InferenceOptions {
    InferenceMode mode = InferenceMode::Paper;
    // Main contour interval, m (a reader's option). Not given: estimated
    // from contours that carry z (most common difference), else
    // map_level_dz. Given, it must be > 0 (else an OptionError).
    std::optional<double> dz;
    // The interval the map level implies (e.g. 2 m at level 2500), given by
    // the reader when it knows one.
    std::optional<double> map_level_dz;
    // End points closer than this join contours (preparation), m.
    double join_tolerance = 0.01;
    // A point's z this close to a multiple of dz is "on" that level, m.
    double level_tolerance = 0.05;
    // A point takes its nearest contour's level as its own only when it is
    // "on" it: nearer to it than this fraction of the distance to the next
    // contour. Otherwise the level may be one dz either side (a summit).
    double on_line_fraction = 0.05;
    // Every `index_every`-th level is an index contour (kind "index").
    int index_every = 5;
    // Extended, nesting: a closed contour that is not marked depression_*
    // encloses higher ground (the map convention; DM codes depressions
    // apart). Used only when the layer carries kinds. Off by default: a map
    // may leave a small pit unmarked (a synthetic test sheet has a ring at 4 m
    // round a 3.22 m spot height), which this rule labels wrongly. Turn on
    // for data known to mark every depression.
    bool rings_enclose_higher_ground = false;
    // Extended, adjacency: a contour with no contour between it and a
    // labelled one is on that level or one dz away, which with index
    // regularity often leaves one level. Off by default: it trusts that no
    // contour is missing between them, and real sheets omit main contours
    // (on steep slopes, or in a sheet excerpt); on a real sheet with main
    // contours absent it gave wrong labels. The count check of (c) catches
    // that case.
    bool adjacency = false;
};

struct InferenceResult {
    std::size_t features = 0;           // features in the layer
    std::size_t duplicates_dropped = 0; // features that repeat another (either direction)
    std::size_t joins = 0;              // end-point joins made
    std::size_t contours = 0;           // contours after preparation
    std::size_t n0 = 0;                 // contours that arrived without z (N0)
    std::size_t n = 0;                  // of those, labelled (N)
    double r_percent = 0;               // R = N / N0 x 100
    double dz = 0;                      // interval used
    std::string dz_source;              // "option", "contours", "map level"
    std::size_t iterations = 0;         // passes of (b)-(c) until nothing changed
    std::size_t by_points = 0;          // labelled by (a)
    std::size_t by_crossings = 0;       // labelled by (c) (and its upward twin)
    std::size_t by_index = 0;           // extended: index-contour regularity
    std::size_t by_nesting = 0;         // extended: closed-ring nesting
    std::size_t conflicts = 0;          // contours left unlabelled because rules disagreed
    std::size_t points_used = 0;        // points with z that gave a label
    std::size_t points_ambiguous = 0;   // points whose contour had two candidate levels
    // Against a truth (when given): features compared, and wrong labels.
    bool truth_known = false;
    std::size_t truth_compared = 0;
    std::size_t wrong = 0;
    double seconds = 0;

    nlohmann::json to_json() const;
    std::string summary() const;  // one line for the human summary
};

// Labels `contours` in place. `points` (may be null): features whose first
// node has z, else attribute `z`. `truth` (may be null): per feature of
// `contours`, the true z (NaN where unknown) to count wrong labels against.
// Throws OptionError for dz <= 0 given, InputError when dz cannot be found
// and some contour needs it (the message asks for the contour interval; the
// reader says which of its options gives it). An empty layer gives an empty
// result.
InferenceResult infer_contour_elevations(ShapeLayer& contours, const ShapeLayer* points,
                                         const InferenceOptions& options,
                                         const std::vector<double>* truth = nullptr);

// The most common difference between consecutive distinct levels of main and
// index contours that carry z, m (divided by index_every when only index
// contours carry z); 0 when there are fewer than two levels.
double estimate_contour_interval(const ShapeLayer& contours, int index_every = 5);

}  // namespace cmd::terrain
