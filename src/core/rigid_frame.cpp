#include "rigid_frame.h"

#include <Eigen/Dense>

#include <cmath>

namespace wetagg {

void RigidFrame::clear()
{
  for (double &x : s_) x = 0.0;
  for (int k = 0; k < 3; ++k) com_[k] = vcm_[k] = omega_[k] = 0.0;
}

void RigidFrame::add(double m, const double *x, const double *v)
{
  s_[0] += m;
  for (int k = 0; k < 3; ++k) {
    s_[1 + k] += m * x[k];
    s_[4 + k] += m * v[k];
  }
  s_[7] += m * x[0] * x[0];
  s_[8] += m * x[1] * x[1];
  s_[9] += m * x[2] * x[2];
  s_[10] += m * x[0] * x[1];
  s_[11] += m * x[0] * x[2];
  s_[12] += m * x[1] * x[2];
  s_[13] += m * (x[1] * v[2] - x[2] * v[1]);
  s_[14] += m * (x[2] * v[0] - x[0] * v[2]);
  s_[15] += m * (x[0] * v[1] - x[1] * v[0]);
}

void RigidFrame::solve(int dimension)
{
  const double M = s_[0];
  for (int k = 0; k < 3; ++k) omega_[k] = 0.0;
  if (M <= 0.0) {
    for (int k = 0; k < 3; ++k) com_[k] = vcm_[k] = 0.0;
    return;
  }
  for (int k = 0; k < 3; ++k) {
    com_[k] = s_[1 + k] / M;
    vcm_[k] = s_[4 + k] / M;
  }
  // second moments and angular momentum about the centre of mass (parallel axis)
  const double *c = com_, *V = vcm_;
  const double cxx = s_[7] - M * c[0] * c[0], cyy = s_[8] - M * c[1] * c[1];
  const double czz = s_[9] - M * c[2] * c[2];
  const double cxy = s_[10] - M * c[0] * c[1], cxz = s_[11] - M * c[0] * c[2];
  const double cyz = s_[12] - M * c[1] * c[2];
  const double L[3] = {s_[13] - M * (c[1] * V[2] - c[2] * V[1]), s_[14] - M * (c[2] * V[0] - c[0] * V[2]),
                       s_[15] - M * (c[0] * V[1] - c[1] * V[0])};
  if (dimension == 2) {
    const double inertia = cxx + cyy;
    if (inertia > 0.0) omega_[2] = L[2] / inertia;
    return;
  }
  Eigen::Matrix3d I;
  I << cyy + czz, -cxy, -cxz, -cxy, cxx + czz, -cyz, -cxz, -cyz, cxx + cyy;
  const Eigen::Vector3d l(L[0], L[1], L[2]);
  // symmetric positive semi-definite: pseudo-inverse through the eigen decomposition
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const double top = eig.eigenvalues().maxCoeff();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double lam = eig.eigenvalues()[k];
    if (lam > 1e-12 * top) {
      const Eigen::Vector3d e = eig.eigenvectors().col(k);
      w += e * (e.dot(l) / lam);
    }
  }
  for (int k = 0; k < 3; ++k) omega_[k] = w[k];
}

void RigidFrame::velocity_at(const double *x, double *u) const
{
  const double r[3] = {x[0] - com_[0], x[1] - com_[1], x[2] - com_[2]};
  u[0] = vcm_[0] + omega_[1] * r[2] - omega_[2] * r[1];
  u[1] = vcm_[1] + omega_[2] * r[0] - omega_[0] * r[2];
  u[2] = vcm_[2] + omega_[0] * r[1] - omega_[1] * r[0];
}

StokesStep StokesStep::make(double dt, double tau)
{
  const double decay = std::exp(-dt / tau);
  // tau (1 - e^{-x}) with x = dt/tau, accurate also for small x
  return StokesStep{decay, -tau * std::expm1(-dt / tau)};
}

}    // namespace wetagg
