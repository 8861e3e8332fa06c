/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: compute agglomerate, shape measures of a group (major axis, elongation,
   orientation, centre of mass, size, gyration). See doc/compute_agglomerate.rst.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(agglomerate,ComputeAgglomerate);
// clang-format on
#else

#ifndef LMP_COMPUTE_AGGLOMERATE_H
#define LMP_COMPUTE_AGGLOMERATE_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeAgglomerate : public Compute {
 public:
  ComputeAgglomerate(class LAMMPS *, int, char **);
  ~ComputeAgglomerate() override;
  void init() override;
  void setup() override;
  void compute_vector() override;

 protected:
  double d0;                    // initial major axis: given, or the first value computed
  std::vector<double> points;   // unwrapped centres of all members (all ranks)
  std::vector<double> diam;
};

}    // namespace LAMMPS_NS

#endif
#endif
