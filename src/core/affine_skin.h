/* WETAGG: when neighbor lists built in a deforming periodic box are still valid, no
   LAMMPS types.

   LAMMPS's own check in a changing triclinic box subtracts the displacement of the box
   corners since the last build from the skin; under Lees-Edwards shear the top corners
   move by shear rate x L x dt per step, so every step rebuilds although neighbours move
   little relative to each other. The criterion here measures displacements relative to
   the box's own affine deformation instead.

   Let H0, H be the box matrices (columns: the box vectors a, b, c) at the last build and
   now, lo0, lo the box origins, and S = H H0^-1 the affine map that carries the old box
   onto the new one. Write each atom's position as

       x - lo = S (x0 - lo0) + p,          p: its displacement relative to the deformation.

   A periodic image shifted by box vectors H n was at x0 + H0 n and is at x + H n, and
   S H0 n = H n, so images have the same p as the atom: for any pair (i, j), images
   included, r = S r0 + (p_i - p_j) exactly. Hence |r| >= s_min(S) |r0| - 2 max|p|,
   s_min the smallest singular value of S. A pair left out of the lists at the build had
   |r0| >= rc + skin (rc: the cutoff that must not be missed; for per-atom radii, the
   largest r_i + r_j, the worst case because s_min <= 1); it cannot have come within rc,
   nor a ghost that was not built have come within reach, while

       2 max|p| <= s_min(S) (rc + skin) - rc.

   Without deformation (S = I) this is LAMMPS's own half-skin rule. Under simple shear by
   a strain g since the build, s_min = sqrt(1 + g^2/2 - g sqrt(1 + g^2/4)) ~ 1 - g/2: the
   strain eats into the skin as well, and a rebuild comes before it is used up. The rule
   holds whatever moves the atoms (collisions, position corrections, recentring): p is
   measured, not predicted. */

#ifndef WETAGG_CORE_AFFINE_SKIN_H
#define WETAGG_CORE_AFFINE_SKIN_H

namespace wetagg {

// Box matrix in LAMMPS's Voigt order h = (xprd, yprd, zprd, yz, xz, xy) as a 3x3 upper
// triangular matrix whose columns are the box vectors.
void box_matrix(const double *h, double m[3][3]);

// S = H H0^-1 for box matrices (Voigt order) h and h0; h0 must have positive lengths.
void deformation_since(const double *h, const double *h0, double s[3][3]);

// Smallest singular value of s; dimension 2 uses the xy block only (z does not move).
double smallest_stretch(const double s[3][3], int dimension);

// p = (x - lo) - S (x0 - lo0)
void displacement_relative(const double s[3][3], const double *x, const double *lo, const double *x0,
                           const double *lo0, double *p);

// Whether lists built with cutoff rc + skin (rc the cutoff that must not be missed) are
// still valid after the deformation with smallest stretch s_min, when no atom has moved
// by more than max_disp relative to it.
inline bool lists_still_valid(double max_disp, double s_min, double rc, double skin)
{
  return 2.0 * max_disp <= s_min * (rc + skin) - rc;
}

}    // namespace wetagg

#endif
