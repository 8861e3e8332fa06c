/* WETAGG: coefficient laws and rupture distance of a viscous liquid bridge, no LAMMPS types.

   A bridge between particles i and j resists the relative velocity g of its contact point
   with F = C g, C = c_n n n^T + c_t (I - n n^T) (see bridge_network.h). Two laws give c_n
   and c_t:

   - constant: c_n = c_t = m_red / tau, m_red = m_i m_j / (m_i + m_j). An isolated bridged
     pair's normal relative velocity then relaxes as exp(-t/tau) exactly (its effective
     inverse mass is 1/m_red); this is the bridge-by-bridge counterpart of the paper's
     Stokes drag with relaxation time tau.
   - lubrication: the squeeze force between two spheres across a film of thickness s,
     c_n = 6 pi mu R*^2 / s, R* = R_i R_j / (R_i + R_j), as LIGGGHTS writes it in
     cohesion model washino/capillary/viscous (and easo/capillary/viscous), after Lian et al.
     (1998) and Nase et al. (2001); and the tangential resistance in the
     Goldman-Cox-Brenner form c_t = 6 pi mu R* ((8/15) ln(R* / s) + 0.9588), as written in
     LIGGGHTS and in MercuryDPM's LiquidMigrationWilletViscous. Both diverge at contact,
     so the gap is floored at h_min (LIGGGHTS floors it at a fraction of R*; pass
     h_min = ratio R* for the same). The logarithm turns negative once s > 6.04 R*, where
     the asymptotic form no longer holds; c_t is clipped at 0 there (tangential part off).

   Rupture: a bridge of volume V breaks when the gap exceeds s_c = (1 + theta/2) V^(1/3)
   (Lian, Thornton & Adams 1993; contact angle theta in radians), the criterion LIGGGHTS
   uses as well. */

#ifndef WETAGG_CORE_BRIDGE_LAWS_H
#define WETAGG_CORE_BRIDGE_LAWS_H

#include <algorithm>
#include <cmath>

namespace wetagg {

struct BridgeCoefficients {
  double cn;  // normal coefficient (force per relative velocity), > 0
  double ct;  // tangential coefficient, >= 0 (0: tangential part off)
};

// m_red written as 1/(1/m_i + 1/m_j) so that an infinite mass (a fixed particle) gives
// the other particle's mass.
inline BridgeCoefficients constant_bridge_law(double mi, double mj, double tau)
{
  const double mred = 1.0 / (1.0 / mi + 1.0 / mj);
  return {mred / tau, mred / tau};
}

// gap: surface separation r - R_i - R_j (negative when the particles overlap), mu: the
// liquid's dynamic viscosity, h_min > 0: smallest gap the law is evaluated at.
inline BridgeCoefficients lubrication_bridge_law(double ri, double rj, double gap, double mu,
                                                 double h_min)
{
  const double pi = 3.14159265358979323846;
  const double rstar = ri * rj / (ri + rj);
  const double s = std::max(gap, h_min);
  const double cn = 6.0 * pi * mu * rstar * rstar / s;
  const double ct = 6.0 * pi * mu * rstar * ((8.0 / 15.0) * std::log(rstar / s) + 0.9588);
  return {cn, std::max(ct, 0.0)};
}

// Largest gap at which a bridge of volume V with contact angle theta (radians) survives.
inline double bridge_rupture_distance(double volume, double theta)
{
  return (1.0 + 0.5 * theta) * std::cbrt(volume);
}

}    // namespace wetagg

#endif
