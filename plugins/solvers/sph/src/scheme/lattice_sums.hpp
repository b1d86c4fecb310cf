#pragma once
// Sums of the Morris et al. (1997) viscous operator over particle lattices:
// how far the discrete viscosity of the scheme is from nu on the lattice a
// flow visits (sph.viscosity_lattice_correction).
#include "scheme/cubic_spline_kernel.hpp"

namespace cmd::sph {

// sum_j V_j 2 F r^2/(r^2 + eta^2) (u_i - u_j) for u = z^2 / 2 at a point of
// the d0 lattice (`dim` 2: square, 3: simple cubic), whose Laplacian is 1
// (Morris et al. 1997 eq. 8 with rho uniform): 1 for an exact Laplacian.
double viscous_lattice_sum(const CubicSplineKernel& k, double d0, double eta2, int dim);

// The Morris viscous operator's sum over the d0 lattice for u = z^2/2 (whose
// Laplacian is 1) when the particle layers normal to z are shifted along x
// against each other, layer l by l X, averaged over the offset X in [0, d0)
// (`samples` points): the lattice a plane shear flow along x visits, its
// layers sliding past each other. Averaging over X is averaging over
// independent offsets of each neighbour layer, since l X mod d0 is uniform
// for every layer l != 0. At h = 1.2 d0 in 3D: 0.9785 (aligned lattice 0.9734;
// the offsets range over 0.9731 .. 0.9837).
double viscous_lattice_sum_sheared(const CubicSplineKernel& k, double d0, double eta2, int dim, int samples = 64);

}  // namespace cmd::sph
