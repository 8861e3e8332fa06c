// Unit tests of the rigid frame, the exact Stokes step and the shape measures.
#include "core/rigid_frame.h"
#include "core/shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using wetagg::RigidFrame;

TEST(RigidFrame, RecoversRigidMotionExactly2DAnd3D)
{
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {2, 3}) {
    const double V[3] = {0.3, -0.2, dim == 3 ? 0.1 : 0.0};
    const double w[3] = {dim == 3 ? 0.4 : 0.0, dim == 3 ? -0.7 : 0.0, 1.3};
    const double c[3] = {5.0, -2.0, dim == 3 ? 1.0 : 0.0};
    RigidFrame f;
    std::vector<double> xs;
    for (int i = 0; i < 50; ++i) {
      double x[3] = {c[0] + u(gen), c[1] + u(gen), dim == 3 ? c[2] + u(gen) : 0.0};
      const double r[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
      const double v[3] = {V[0] + w[1] * r[2] - w[2] * r[1], V[1] + w[2] * r[0] - w[0] * r[2],
                           V[2] + w[0] * r[1] - w[1] * r[0]};
      f.add(1.0 + 0.5 * u(gen), x, v);
    }
    f.solve(dim);
    // the centre of mass is not c (random masses), yet a rigid field is recovered exactly
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.omega()[k], w[k], 1e-12) << "dim " << dim;
    const double probe[3] = {c[0] + 0.5, c[1] - 0.25, c[2] + 0.1 * (dim == 3)};
    double uprobe[3];
    f.velocity_at(probe, uprobe);
    const double r[3] = {probe[0] - c[0], probe[1] - c[1], probe[2] - c[2]};
    const double expect[3] = {V[0] + w[1] * r[2] - w[2] * r[1], V[1] + w[2] * r[0] - w[0] * r[2],
                              V[2] + w[0] * r[1] - w[1] * r[0]};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(uprobe[k], expect[k], 1e-12);
  }
}

TEST(RigidFrame, RemainderCarriesNoMomentumNorAngularMomentum)
{
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {2, 3}) {
    std::vector<double> m, x, v;
    RigidFrame f;
    for (int i = 0; i < 40; ++i) {
      m.push_back(1.0 + 0.3 * u(gen));
      double xi[3] = {u(gen), u(gen), dim == 3 ? u(gen) : 0.0};
      double vi[3] = {u(gen), u(gen), dim == 3 ? u(gen) : 0.0};
      x.insert(x.end(), xi, xi + 3);
      v.insert(v.end(), vi, vi + 3);
      f.add(m.back(), xi, vi);
    }
    f.solve(dim);
    double p[3] = {0, 0, 0}, l[3] = {0, 0, 0};
    for (int i = 0; i < 40; ++i) {
      double ua[3];
      f.velocity_at(&x[3 * i], ua);
      const double ur[3] = {v[3 * i] - ua[0], v[3 * i + 1] - ua[1], v[3 * i + 2] - ua[2]};
      const double r[3] = {x[3 * i] - f.com()[0], x[3 * i + 1] - f.com()[1], x[3 * i + 2] - f.com()[2]};
      for (int k = 0; k < 3; ++k) p[k] += m[i] * ur[k];
      l[0] += m[i] * (r[1] * ur[2] - r[2] * ur[1]);
      l[1] += m[i] * (r[2] * ur[0] - r[0] * ur[2]);
      l[2] += m[i] * (r[0] * ur[1] - r[1] * ur[0]);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p[k], 0.0, 1e-12);
      EXPECT_NEAR(l[k], 0.0, 1e-12);
    }
  }
}

TEST(StokesStep, ExactDecayAndReach)
{
  // dt/tau = 36 (the paper's stiff case) and a mild case
  for (double ratio : {36.0, 0.1}) {
    const double tau = 0.001, dt = ratio * tau;
    const auto s = wetagg::StokesStep::make(dt, tau);
    EXPECT_NEAR(s.decay, std::exp(-ratio), 1e-15);
    // x(t) = x0 + U_R tau (1 - e^{-t/tau}): integral of the decaying velocity
    EXPECT_NEAR(s.reach, tau * (1.0 - std::exp(-ratio)), 1e-18);
  }
  EXPECT_NEAR(wetagg::StokesStep::make(1e-12, 1.0).reach, 1e-12, 1e-24);    // no cancellation
}

TEST(Shape, FarthestPairOnHullMatchesBruteForce2DAnd3D)
{
  std::mt19937 gen(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int dim : {2, 3}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> p;
      const int n = 50 + 37 * trial;
      for (int i = 0; i < n; ++i) p.insert(p.end(), {2.0 * g(gen), g(gen), dim == 3 ? g(gen) : 0.0});
      double best = 0.0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          double s = 0.0;
          for (int k = 0; k < 3; ++k) s += (p[3 * i + k] - p[3 * j + k]) * (p[3 * i + k] - p[3 * j + k]);
          best = std::max(best, std::sqrt(s));
        }
      const auto f = wetagg::farthest_pair(p, dim);
      EXPECT_NEAR(f.distance, best, 1e-12) << "dim " << dim << " n " << n;
    }
  }
}

TEST(Shape, SquareLatticeDiskAndOrientation)
{
  // a disk of lattice points: major axis close to its diameter; orientation of a
  // two-point set is its direction, folded into [0,180)
  std::vector<double> p;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j)
      if (i * i + j * j <= 100) p.insert(p.end(), {double(i), double(j), 0.0});
  const auto f = wetagg::farthest_pair(p, 2);
  EXPECT_NEAR(f.distance, 20.0, 1e-12);
  const double a[3] = {0, 0, 0}, b[3] = {-1, -1, 0}, c[3] = {1, -1, 0};
  EXPECT_NEAR(wetagg::orientation_degrees(a, b), 45.0, 1e-12);
  EXPECT_NEAR(wetagg::orientation_degrees(a, c), 135.0, 1e-12);
  const double d[3] = {-2, 0, 0};
  EXPECT_NEAR(wetagg::orientation_degrees(a, d), 0.0, 1e-12);
}

TEST(Shape, GyrationOfAnEllipseOfPoints)
{
  std::vector<double> p;
  for (int k = 0; k < 360; ++k) {
    const double t = k * M_PI / 180.0;
    p.insert(p.end(), {3.0 * std::cos(t), 1.0 * std::sin(t), 0.0});
  }
  const auto g = wetagg::gyration(p, 2);
  EXPECT_NEAR(g.lengths[0], 3.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(g.lengths[1], 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(g.aspect, 3.0, 1e-9);
  const double o[3] = {0, 0, 0};
  EXPECT_NEAR(wetagg::orientation_degrees(o, g.axis), 0.0, 1e-9);
}

TEST(Shape, GyrationAxisOfATiltedEllipse)
{
  // the same ellipse turned by 30 degrees counter-clockwise, and by 150
  for (double turn : {30.0, 150.0}) {
    const double c = std::cos(turn * M_PI / 180.0), s = std::sin(turn * M_PI / 180.0);
    std::vector<double> p;
    for (int k = 0; k < 360; ++k) {
      const double t = k * M_PI / 180.0, x = 3.0 * std::cos(t), y = std::sin(t);
      p.insert(p.end(), {c * x - s * y + 5.0, s * x + c * y - 2.0, 0.0});
    }
    const auto g = wetagg::gyration(p, 2);
    const double o[3] = {0, 0, 0};
    EXPECT_NEAR(wetagg::orientation_degrees(o, g.axis), turn, 1e-9);
  }
}
