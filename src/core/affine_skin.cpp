#include "core/affine_skin.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace wetagg {

void box_matrix(const double *h, double m[3][3])
{
  // columns a = (xprd, 0, 0), b = (xy, yprd, 0), c = (xz, yz, zprd)
  m[0][0] = h[0], m[0][1] = h[5], m[0][2] = h[4];
  m[1][0] = 0.0, m[1][1] = h[1], m[1][2] = h[3];
  m[2][0] = 0.0, m[2][1] = 0.0, m[2][2] = h[2];
}

void deformation_since(const double *h, const double *h0, double s[3][3])
{
  double a[3][3], b[3][3];
  box_matrix(h, a);
  box_matrix(h0, b);
  // inverse of the upper triangular b
  double bi[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  bi[0][0] = 1.0 / b[0][0];
  bi[1][1] = 1.0 / b[1][1];
  bi[2][2] = 1.0 / b[2][2];
  bi[0][1] = -b[0][1] * bi[0][0] * bi[1][1];
  bi[1][2] = -b[1][2] * bi[1][1] * bi[2][2];
  bi[0][2] = (b[0][1] * b[1][2] - b[0][2] * b[1][1]) * bi[0][0] * bi[1][1] * bi[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      s[i][j] = 0.0;
      for (int k = 0; k < 3; ++k) s[i][j] += a[i][k] * bi[k][j];
    }
}

double smallest_stretch(const double s[3][3], int dimension)
{
  if (dimension == 2) {
    // singular values of a 2x2 matrix: s^2 = (F -+ sqrt(F^2 - 4 det^2)) / 2, F = |M|^2
    const double f = s[0][0] * s[0][0] + s[0][1] * s[0][1] + s[1][0] * s[1][0] + s[1][1] * s[1][1];
    const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    const double disc = std::sqrt(std::max(0.0, f * f - 4.0 * det * det));
    // the smaller root written without cancellation: 2 det^2 / (F + disc)
    return std::sqrt(2.0 * det * det / (f + disc));
  }
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = s[i][j];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.transpose() * m, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}

void displacement_relative(const double s[3][3], const double *x, const double *lo, const double *x0,
                           const double *lo0, double *p)
{
  const double d0[3] = {x0[0] - lo0[0], x0[1] - lo0[1], x0[2] - lo0[2]};
  for (int i = 0; i < 3; ++i)
    p[i] = (x[i] - lo[i]) - (s[i][0] * d0[0] + s[i][1] * d0[1] + s[i][2] * d0[2]);
}

}    // namespace wetagg
