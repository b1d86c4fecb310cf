#pragma once
// Particle models of the validation cases (SPEC 12) and their analytic or
// published reference values. Used by the tests, the benchmark and
// tools/sph-validation, so every figure is made from the same geometry.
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
