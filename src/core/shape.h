/* WETAGG: shape measures of a particle set, no LAMMPS types.

   Major axis: the largest centre-to-centre distance of the set. In 2D its endpoints are
   found on the convex hull (Andrew's monotone chain, O(N log N)) by rotating calipers
   (O(hull)); in 3D candidates are first pruned exactly (a point p can only be an endpoint
   if |p - c| + R >= D0, with c the centroid, R the largest |q - c| and D0 a lower bound from
   two farthest-point passes) and the remaining pairs compared directly, which is O(N) for
   compact shapes and O(N^2) only if most points lie near the largest radius. */

#ifndef WETAGG_CORE_SHAPE_H
#define WETAGG_CORE_SHAPE_H

#include <vector>

namespace wetagg {

struct FarthestPair {
  int a = -1, b = -1;       // indices into the point list (a < 0 if fewer than 2 points)
  double distance = 0.0;
};

// points: 3 coordinates each (z ignored when dimension == 2)
FarthestPair farthest_pair(const std::vector<double> &points, int dimension);

// Orientation of the segment a->b in the xy plane, degrees in [0, 180).
double orientation_degrees(const double *a, const double *b);

struct Gyration {
  double lengths[3];    // square roots of the gyration tensor's eigenvalues, descending
  double aspect;        // largest / smallest (of the 'dimension' lengths)
  double axis[3];       // unit principal axis of the largest length (sign arbitrary)
};

Gyration gyration(const std::vector<double> &points, int dimension);

}    // namespace wetagg

#endif
