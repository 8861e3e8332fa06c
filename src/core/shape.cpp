#include "shape.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wetagg {

namespace {

double dist2(const std::vector<double> &p, int i, int j, int dim)
{
  double s = 0.0;
  for (int k = 0; k < dim; ++k) {
    const double d = p[3 * i + k] - p[3 * j + k];
    s += d * d;
  }
  return s;
}

// twice the signed area of triangle (o, a, b)
double cross(const std::vector<double> &p, int o, int a, int b)
{
  return (p[3 * a] - p[3 * o]) * (p[3 * b + 1] - p[3 * o + 1]) -
      (p[3 * a + 1] - p[3 * o + 1]) * (p[3 * b] - p[3 * o]);
}

std::vector<int> convex_hull(const std::vector<double> &p, int n)
{
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    return p[3 * a] < p[3 * b] || (p[3 * a] == p[3 * b] && p[3 * a + 1] < p[3 * b + 1]);
  });
  std::vector<int> hull(2 * n);
  int k = 0;
  for (int i = 0; i < n; ++i) {    // lower hull
    while (k >= 2 && cross(p, hull[k - 2], hull[k - 1], idx[i]) <= 0.0) --k;
    hull[k++] = idx[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {    // upper hull
    while (k >= lower && cross(p, hull[k - 2], hull[k - 1], idx[i]) <= 0.0) --k;
    hull[k++] = idx[i];
  }
  hull.resize(std::max(1, k - 1));    // last point repeats the first
  return hull;
}

FarthestPair calipers_2d(const std::vector<double> &p, int n)
{
  FarthestPair best;
  const std::vector<int> h = convex_hull(p, n);
  const int m = static_cast<int>(h.size());
  if (m == 1) {    // all points coincide
    best.a = 0;
    best.b = n > 1 ? 1 : 0;
    return best;
  }
  if (m == 2) {
    best.a = h[0];
    best.b = h[1];
    best.distance = std::sqrt(dist2(p, h[0], h[1], 2));
    return best;
  }
  double top = -1.0;
  int j = 1;
  for (int i = 0; i < m; ++i) {
    const int i1 = (i + 1) % m;
    // advance j while the triangle (h_i, h_i1, h_j) grows: h_j is antipodal to edge i
    while (std::fabs(cross(p, h[i], h[i1], h[(j + 1) % m])) > std::fabs(cross(p, h[i], h[i1], h[j])))
      j = (j + 1) % m;
    for (int c : {i, i1}) {
      const double d = dist2(p, h[c], h[j], 2);
      if (d > top) {
        top = d;
        best.a = h[c];
        best.b = h[j];
      }
    }
  }
  best.distance = std::sqrt(top);
  return best;
}

FarthestPair pruned_3d(const std::vector<double> &p, int n)
{
  double c[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c[k] += p[3 * i + k] / n;
  std::vector<double> rad(n);
  double rmax = 0.0;
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += (p[3 * i + k] - c[k]) * (p[3 * i + k] - c[k]);
    rad[i] = std::sqrt(s);
    rmax = std::max(rmax, rad[i]);
  }
  // lower bound: farthest point from the centroid, then farthest from that one
  const int a = static_cast<int>(std::max_element(rad.begin(), rad.end()) - rad.begin());
  int b = a;
  double d0 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = dist2(p, a, i, 3);
    if (d > d0) {
      d0 = d;
      b = i;
    }
  }
  FarthestPair best{a, b, std::sqrt(d0)};
  std::vector<int> cand;
  for (int i = 0; i < n; ++i)
    if (rad[i] + rmax >= best.distance) cand.push_back(i);
  double top = d0;
  for (std::size_t x = 0; x < cand.size(); ++x)
    for (std::size_t y = x + 1; y < cand.size(); ++y) {
      const double d = dist2(p, cand[x], cand[y], 3);
      if (d > top) {
        top = d;
        best.a = cand[x];
        best.b = cand[y];
      }
    }
  best.distance = std::sqrt(top);
  return best;
}

}    // namespace

FarthestPair farthest_pair(const std::vector<double> &points, int dimension)
{
  const int n = static_cast<int>(points.size() / 3);
  if (n < 2) return FarthestPair{};
  FarthestPair f = dimension == 2 ? calipers_2d(points, n) : pruned_3d(points, n);
  if (f.a > f.b) std::swap(f.a, f.b);
  return f;
}

double orientation_degrees(const double *a, const double *b)
{
  double deg = std::atan2(b[1] - a[1], b[0] - a[0]) * 180.0 / M_PI;
  deg = std::fmod(deg + 360.0, 180.0);
  return deg >= 180.0 ? 0.0 : deg;
}

Gyration gyration(const std::vector<double> &points, int dimension)
{
  Gyration g{{0, 0, 0}, 1.0, {1, 0, 0}};
  const int n = static_cast<int>(points.size() / 3);
  if (n == 0) return g;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) c += Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
  c /= n;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d r(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    r -= c;
    if (dimension == 2) r[2] = 0.0;
    s += r * r.transpose() / n;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s);
  // eigenvalues come in ascending order: the last column is the largest length's axis
  for (int k = 0; k < 3; ++k) g.axis[k] = eig.eigenvectors()(k, 2);
  std::vector<double> l = {eig.eigenvalues()[0], eig.eigenvalues()[1], eig.eigenvalues()[2]};
  std::sort(l.begin(), l.end(), std::greater<double>());
  for (int k = 0; k < 3; ++k) g.lengths[k] = std::sqrt(std::max(0.0, l[k]));
  const double smallest = g.lengths[dimension - 1];
  g.aspect = smallest > 0.0 ? g.lengths[0] / smallest : 0.0;
  return g;
}

}    // namespace wetagg
