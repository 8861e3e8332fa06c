/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: compute fragments, the fragments (connected components) of the bridge network
   of fix binder/bridges within a group: their number, the largest one's mass relative to
   the initial agglomerate, its size, elongation and orientation, chipped single
   particles, the experiments' "broken" flag; per atom the fragment ID. See
   doc/compute_fragments.rst.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(fragments,ComputeFragments);
// clang-format on
#else

#ifndef LMP_COMPUTE_FRAGMENTS_H
#define LMP_COMPUTE_FRAGMENTS_H

#include "compute.h"

#include <cstdint>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeFragments : public Compute {
 public:
  ComputeFragments(class LAMMPS *, int, char **);
  ~ComputeFragments() override;
  void init() override;
  void setup() override;
  void compute_vector() override;
  void compute_peratom() override;
  double memory_usage() override;

 protected:
  std::string fix_id;
  class FixBinderBridges *bridges;
  double mass0;    // initial agglomerate mass m_a0: given, or the group's at the first invocation
  double d0;       // initial major axis: given, or the group's at the first invocation
  int nmax;        // allocated length of vector_atom

  // the group gathered on every rank, sorted by atom ID
  std::vector<std::int64_t> ids;
  std::vector<double> mass, diam, xu;    // xu: unwrapped by image flags, 3 per atom
  std::vector<int> local_index;          // per owned group atom (in atom order): its index in ids
  std::vector<std::int64_t> pairs;       // bridges as pairs of IDs, all ranks
  std::vector<std::int64_t> fragment;    // per gathered atom: its fragment ID (smallest atom ID)

  void gather();
  void set_reference();
  void analyse(double *out);
  class FixBinderBridges *find_bridges_fix();
};

}    // namespace LAMMPS_NS

#endif
#endif
