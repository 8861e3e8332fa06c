// Unit tests of the neighbor-list validity rule in a deforming box (core/affine_skin.h).
#include "core/affine_skin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

// h in Voigt order (xprd, yprd, zprd, yz, xz, xy)
void simple_shear_boxes(double strain, double ly, double h0[6], double h[6])
{
  const double base[6] = {2.0, ly, 1.5, 0.0, 0.0, 0.3};
  for (int k = 0; k < 6; ++k) h0[k] = h[k] = base[k];
  h[5] += strain * ly;
}

}    // namespace

TEST(AffineSkin, SimpleShearMapAndStretch)
{
  for (double g : {0.0, 0.01, 0.1, 0.5, 1.0}) {
    double h0[6], h[6], s[3][3];
    simple_shear_boxes(g, 3.0, h0, h);
    wetagg::deformation_since(h, h0, s);
    // S is the shear (1, g; 0, 1) in xy and identity in z
    const double expect[3][3] = {{1.0, g, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(s[i][j], expect[i][j], 1e-14) << g;
    const double exact = std::sqrt(1.0 + g * g / 2.0 - g * std::sqrt(1.0 + g * g / 4.0));
    EXPECT_NEAR(wetagg::smallest_stretch(s, 2), exact, 1e-14) << g;
    EXPECT_NEAR(wetagg::smallest_stretch(s, 3), exact, 1e-14) << g;
  }
}

TEST(AffineSkin, GeneralTriclinicMapCarriesBoxVectors)
{
  const double h0[6] = {2.0, 3.0, 1.5, 0.2, -0.4, 0.7};
  const double h[6] = {2.2, 2.9, 1.6, -0.3, 0.5, 1.9};
  double s[3][3], m0[3][3], m[3][3];
  wetagg::deformation_since(h, h0, s);
  wetagg::box_matrix(h0, m0);
  wetagg::box_matrix(h, m);
  for (int col = 0; col < 3; ++col)
    for (int i = 0; i < 3; ++i) {
      double sv = 0.0;
      for (int k = 0; k < 3; ++k) sv += s[i][k] * m0[k][col];
      EXPECT_NEAR(sv, m[i][col], 1e-13);
    }
}

// The rule's promise, checked directly: pairs of points (and periodic images) that were at
// least rc + skin apart, moved by the affine map plus displacements within the allowed
// bound, are never closer than rc.
TEST(AffineSkin, NoPairComesWithinCutoffWhileValid)
{
  std::mt19937 rng(20011);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double rc = 1.0, skin = 0.3;
  int tested = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double g = 0.3 * (u(rng) + 1.0) / 2.0;
    double h0[6], h[6], s[3][3];
    simple_shear_boxes(g, 3.0, h0, h);
    wetagg::deformation_since(h, h0, s);
    const double smin = wetagg::smallest_stretch(s, 3);
    const double allowed = 0.5 * (smin * (rc + skin) - rc);
    if (allowed < 0) continue;
    ASSERT_TRUE(wetagg::lists_still_valid(allowed, smin, rc, skin));
    ASSERT_FALSE(wetagg::lists_still_valid(allowed * 1.0001 + 1e-12, smin, rc, skin));
    // a separation of length exactly rc + skin in a random direction
    double r0[3] = {u(rng), u(rng), u(rng)};
    const double len = std::sqrt(r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2]);
    for (double &c : r0) c *= (rc + skin) / len;
    // displacements of both ends within the bound, pointing to close the gap
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = s[i][0] * r0[0] + s[i][1] * r0[1] + s[i][2] * r0[2];
    const double rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (double &c : r) c -= 2.0 * allowed * c / rl;
    EXPECT_GE(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), rc - 1e-12);
    ++tested;
  }
  EXPECT_GT(tested, 1000);
}

TEST(AffineSkin, DisplacementRelativeToDeformationIsImageInvariant)
{
  double h0[6], h[6], s[3][3], m0[3][3], m[3][3];
  simple_shear_boxes(0.37, 3.0, h0, h);
  wetagg::deformation_since(h, h0, s);
  wetagg::box_matrix(h0, m0);
  wetagg::box_matrix(h, m);
  const double lo0[3] = {-1.0, -1.5, 0.0}, lo[3] = {-1.0, -1.5, 0.0};
  const double x0[3] = {0.3, 0.8, 0.2}, x[3] = {0.9, 0.85, 0.25};
  double p[3], pimg[3];
  wetagg::displacement_relative(s, x, lo, x0, lo0, p);
  // the image one box up and one box left: x0 + b0 - a0 then, x + b - a now
  double xi0[3], xi[3];
  for (int k = 0; k < 3; ++k) {
    xi0[k] = x0[k] + m0[k][1] - m0[k][0];
    xi[k] = x[k] + m[k][1] - m[k][0];
  }
  wetagg::displacement_relative(s, xi, lo, xi0, lo0, pimg);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], pimg[k], 1e-14);
  // an atom carried by the flow has no displacement relative to it
  double carried[3];
  for (int i = 0; i < 3; ++i)
    carried[i] = lo[i] + s[i][0] * (x0[0] - lo0[0]) + s[i][1] * (x0[1] - lo0[1]) + s[i][2] * (x0[2] - lo0[2]);
  wetagg::displacement_relative(s, carried, lo, x0, lo0, p);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], 0.0, 1e-15);
}
