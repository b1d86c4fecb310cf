#pragma once
// Particle models of the validation cases (SPEC 12) and their analytic or
// published reference values. Used by the tests, the benchmark and
// tools/sph-validation, so every figure is made from the same geometry.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cmdhub/particle_file.hpp"

namespace cmd::sph {

// Group numbers the models use.
constexpr std::int32_t kBottomPlate = 1, kTopPlate = 2, kFluidBody = 1, kTankWalls = 0;

// The paper's channel: plates at z = 0 and L (walls midway between the last
// fluid and first boundary layer), fluid layers at z = (k + 1/2) d0, `layers`
// boundary layers behind each plate (groups kBottomPlate, kTopPlate),
// `nx` x `ny` particles in the periodic x-y cross-section.
ParticleData channel_model(double d0, double L, int nx, int ny, int layers);

// A tank on the d0 lattice: interior [0, nx d0) x [0, ny d0) x [0, ..) with
// walls and floor `layers` thick up to `nz_wall` cells high, and a block of
// fluid [0, fx d0) x [0, fy d0) x [0, fz d0) in its corner. With
// `walls_y` false the y-sides have no walls (a periodic slab); with ny = 0 the
// model is a 2D one at y = 0.
//
// With `bcc` (3D only) the particles sit on a body-centred cubic lattice of
// the same particle volume d0^3: cubes of side a = 2^(1/3) d0 with a particle
// at (i + 1/4, j + 1/4, k + 1/4) a and one at (i + 3/4, j + 3/4, k + 3/4) a;
// the counts above are then in cubes (so the interior is [0, nx a) x ...,
// walls `layers` cubes thick) and the walls lie a/4 from the nearest
// particles. At h = 1.2 d0 the simple cubic lattice is an unstable
// equilibrium of the SPH pressure term in 3D and the bcc one a stable one
// (README, "Hydrostatic tank"); 2D uses the square lattice, which is stable.
struct TankSpec {
    double d0 = 0.1;
    int nx = 10, ny = 0, nz_wall = 12;
    int fx = 10, fy = 0, fz = 10;
    int layers = 3;
    bool walls_y = true;
    bool bcc = false;
};
// The cube side of the bcc lattice of particle volume d0^3.
double bcc_cube_side(double d0);
ParticleData tank_model(const TankSpec& s);

// Morris, Fox & Zhu (1997) start-up series (SPEC 12), plates at z = 0 and L.
double couette_velocity(double z, double t, double L, double nu, double v0);
double poiseuille_velocity(double z, double t, double L, double nu, double F);

}  // namespace cmd::sph

namespace cmd::sph {

// Surge front of a column a wide and 2a high, as (T = t sqrt(2 g / a),
// Z = front / a).
struct FrontPoint { double T, Z; };
// One experiment: its column width a (m) and its points.
struct FrontSet {
    std::string name;
    double a;
    std::vector<FrontPoint> points;
};
// Martin & Moyce (1952) Fig. 3, n^2 = 2: the digitised points of
// ../shared/sph-validation-data, a = 2.25 in and a = 1.125 in.
const std::vector<FrontSet>& martin_moyce_sets();
// Koshizuka & Oka (1996), same column (L wide, 2L high): their experiment and
// their MPS computation (koshizuka_oka_1996_exp_front.csv, _mps_front.csv).
const std::vector<FrontPoint>& koshizuka_oka_experiment_front();
const std::vector<FrontPoint>& koshizuka_oka_mps_front();

// A simulated front curve (T increasing): Z at T, linear between samples
// (the end values beyond), and the first T at which it reaches Z
// (interpolated; +inf if never).
double front_at(const std::vector<FrontPoint>& curve, double T);
double time_reaching(const std::vector<FrontPoint>& curve, double Z);

// Relative error (Z_sim(T - lag) - Z_ref) / Z_ref over the reference points
// with T in [T_lo, T_hi]: worst |error|, mean error (signed), count.
struct FrontError {
    double worst = 0, mean = 0;
    int n = 0;
};
FrontError front_error(const std::vector<FrontPoint>& curve, const std::vector<FrontPoint>& ref, double lag,
                       double T_lo = 1.0, double T_hi = 3.0);

// An experiment's start-up lag read at its first recorded point: the time
// by which the simulated front (an instantaneous release) reaches that
// point's Z before the experiment does. The experiments released the column
// at a finite speed, so their clocks start early by this much; the first
// points (T = 0.83 .. 0.85 for Martin & Moyce) lie before the compared range
// T in [1, 3], so the lag is not fitted to the points it is judged on.
double start_up_lag(const std::vector<FrontPoint>& curve, const std::vector<FrontPoint>& ref);

// Lobovsky et al. (2014): water H deep and 2H long against the back wall of
// a tank 5.367 H long (1610 mm for H = 300 mm), walls `wall_H` H high;
// `per_H` particles per H. 2D (y = 0), or 3D `ny` particles wide between
// side walls.
ParticleData lobovsky_model(double H, int per_H, double wall_H, int ny = 0);
// Their pressure sensors on the downstream wall (x = 5.367 H), at z = 3, 30
// and 80 mm for H = 300 mm, and the measured p / (rho0 g H) against
// T = t sqrt(g / H) (lobovsky_2014_p1.csv, _p3.csv, _p4.csv; that the time
// is t sqrt(g / H), not t sqrt(2 g / H) as the digitiser's note says: at
// t sqrt(2 g / H) the first impact, T = 2.43, would come at 0.30 s for
// H = 0.3 m, when even Ritter's front, 2 sqrt(g H), the fastest a dam-break
// front can be, only reaches the wall at 0.29 s).
struct LobovskySensor {
    std::string name;
    double z_over_H;
    std::vector<FrontPoint> points;  // (T, p / (rho0 g H))
};
const std::vector<LobovskySensor>& lobovsky_sensors();
constexpr double kLobovskyTankOverH = 1610.0 / 300.0;

// The 2D dam-break model for it: column a x 2a (`per_a` particles per a)
// in a tank `length_a` a long with walls 2.5 a high.
ParticleData dam_break_model(double a, int per_a, double length_a, bool two_d, int ny = 0);

}  // namespace cmd::sph

namespace cmd::sph {

// Tsunami cases (issue 17): a 2D flume in the x-z plane (y = 0) in the NTHMP
// benchmarks' frame (Synolakis 1987): x positive seaward, the still surface
// at z = 0, still water `depth` deep over a flat floor, and optionally a
// plane beach of slope 1 : cot_beta rising landward from its toe at
// x = depth cot_beta, the initial shoreline at x = 0.
//
// The lattice has d0 = depth / per_depth, fluid particles at x = (i + 1/2)
// d0, z = -(k + 1/2) d0, kept where their centre is above the bed (over the
// beach the water's first particles then lie 0 .. d0 above it, d0/2 on
// average, as over the flat floor). Boundary particles: the flat floor's
// `layers` rows d0/2, 3 d0/2, ... below z = -depth; the beach's rows on the
// beach's own lattice, d0 apart along the slope, d0/2, 3 d0/2, ... below its
// surface; walls `layers` columns thick. Every boundary particle carries its
// normal (to the nearest point of the water's side), for sph.boundary = mdbc.
constexpr std::int32_t kPaddle = 3;  // the paddle's boundary group

struct FlumeSpec {
    double depth = 1.0;      // still-water depth d, m
    int per_depth = 10;      // particles per depth
    double x_land = -20;     // landward end of the model, m (a wall there when there is no beach)
    double x_sea = 20;       // seaward end of the water, m
    double cot_beta = 0;     // beach slope; 0: no beach (a flat channel)
    enum class SeaEnd { Open, Wall, Paddle } sea_end = SeaEnd::Open;
    double floor_beyond = 0.5;  // Open: the floor runs on this far beyond x_sea (under an inflow's buffer), m
    double wall_top = 1.0;      // walls rise this far above the still level, m
    int layers = 3;
    double d0() const { return depth / per_depth; }
    // The bed's elevation at x (the beach, then the floor).
    double bed(double x) const { return cot_beta > 0 ? std::max(-depth, -x / cot_beta) : -depth; }
};
ParticleData flume_model(const FlumeSpec& s);

// The shoreline's elevation in a flume snapshot: the bed's elevation under
// the landward-most fluid particle that touches the bed (centre within 1.5 d0
// of it) and is not alone (another fluid particle within 1.5 d0): spray and
// lone particles do not count. NaN when no particle touches the beach.
double shoreline_elevation(const ParticleData& p, const FlumeSpec& s);

// The water surface elevation at x: the bed plus the water's depth there,
// sum over fluid particles of their volume d0^2 times a tent of half-width d0
// in x (so a column of n particles reads n d0); the bed where it is dry.
double surface_elevation(const ParticleData& p, const FlumeSpec& s, double x);

// Synolakis (1987) / NTHMP benchmarks 1 and 4 (../shared/tsunami-validation-data,
// copied to validation/data/synolakis/): the laboratory's maximum run-up
// (H/d, R/d) and the measured surface profiles (x/d, eta/d) at t/T.
struct RunupPoint { double H, R, depth_cm; };
const std::vector<RunupPoint>& synolakis_lab_runup();
struct ProfilePoint { double x, eta; };
// `case_H` 0.3 (t/T 15, 20, 25, 30) or 0.0185 (t/T 30, 40, 50, 60, 70); throws if absent.
std::vector<ProfilePoint> synolakis_lab_profile(double case_H, int t_over_T);
// Synolakis' run-up law for non-breaking waves: R/d = 2.831 sqrt(cot beta) (H/d)^(5/4).
inline double synolakis_runup_law(double H_over_d, double cot_beta) {
    return 2.831 * std::sqrt(cot_beta) * std::pow(H_over_d, 1.25);
}
// The benchmark's initial wave: centred at X1 = X0 + L, L = d arccosh(sqrt(20)) / gamma,
// gamma = sqrt(3 H / (4 d)), X0 = d cot beta.
inline double synolakis_crest(double H_over_d, double d, double cot_beta) {
    return d * cot_beta + d * std::acosh(std::sqrt(20.0)) / std::sqrt(0.75 * H_over_d);
}

}  // namespace cmd::sph
