/* WETAGG: Lees-Edwards bookkeeping, no LAMMPS types.

   Simple shear u_x = rate (y - y0). Moving the whole system (the observation window) by
   a vector d keeps every particle's peculiar velocity v - u(x) only if its x velocity
   also changes by rate * d_y; and a particle image one box up moves faster by rate * Ly.
   Both are the same statement: velocity fields seen from shifted frames. */

#ifndef WETAGG_CORE_SHEAR_FRAME_H
#define WETAGG_CORE_SHEAR_FRAME_H

namespace wetagg {

// x-velocity change of every particle when the system is moved by dy in simple shear
inline double shear_velocity_shift(double rate, double dy)
{
  return rate * dy;
}

}    // namespace wetagg

#endif
