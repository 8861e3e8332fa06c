/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: fix binder/bridges, viscous liquid bridges between the particles of a wet group,
   integrated implicitly over the whole bridge network every step (core/bridge_network.h).
   The fix owns the bridge topology (per-atom partner lists), ruptures and forms bridges,
   and changes velocities and spins only (an integrator moves the atoms). See
   doc/fix_binder_bridges.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(binder/bridges,FixBinderBridges);
// clang-format on
#else

#ifndef LMP_FIX_BINDER_BRIDGES_H
#define LMP_FIX_BINDER_BRIDGES_H

#include "binder_capture.h"
#include "core/bridge_network.h"
#include "fix.h"
#include "warning_limit.h"

#include <vector>

namespace LAMMPS_NS {

class FixBinderBridges : public Fix {
 public:
  static constexpr int MAXBRIDGE = 12;    // bridges stored per atom (on the smaller ID)

  FixBinderBridges(class LAMMPS *, int, char **);
  ~FixBinderBridges() override;

  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void setup_pre_force(int) override;
  void setup(int) override;
  void pre_force(int) override;
  void post_force(int) override;
  void count_rotation();
  double compute_vector(int) override;
  double memory_usage() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // communication for the network solve (through Exchange below) and the ghost update
  void reverse_add(std::vector<double> &data, int width);
  void forward(std::vector<double> &data, int width);
  double sum(double local);
  double max(double local);

  // read-only view of the topology (compute fragments): owned atom i holds bridge_count(i)
  // bridges, to the atoms with IDs bridge_partners(i)[0 .. count-1], all larger than its
  // own (each bridge is stored once, on its smaller ID), as the last step left them
  int bridge_count(int i) const { return nbridge[i]; }
  const tagint *bridge_partners(int i) const { return partner[i]; }

 protected:
  enum Law { LAW_CONSTANT, LAW_LUBRICATION } law;
  double tau;          // constant law: relaxation time
  double viscosity;    // lubrication law: liquid viscosity
  double hmin;         // lubrication law: smallest gap the law is evaluated at
  bool tangential;     // tangential resistance on
  bool contacts;       // overlapping pairs with a group atom may not be left approaching (off by default)
  bool centripetal;    // bridges resist the separation change of the straight-line drift (off by default)
  bool speculative;    // pairs of group atoms may close their gap in the next drift but not overlap (off by default)
  bool forces;         // the step's forces on group atoms enter the solve as impulses (off by default)
  double rupture;      // rupture gap s_c, or < 0: bridges never rupture
  double form;         // a bridge forms at gaps <= form
  double tolerance;    // CG relative residual
  int max_iterations;

  // per-atom topology: bridges of atom i to partners with larger IDs, and each bridge's
  // impulse of the last step (xyz, on the partner), the solver's warm start
  int *nbridge;
  tagint **partner;
  double **impulse;

  class NeighList *list;                  // LAMMPS's list, where the fix asked for one
  class PairHardOverlap *pair_lists;      // else the pair style whose own list it shares
  wetagg::NeighborPairs pairs();
  wetagg::BridgeNetwork network;

  // the core's communication interface, implemented by this fix (a member rather than a
  // base class: LAMMPS's Fix destructor may throw, BridgeExchange's may not)
  class Exchange : public wetagg::BridgeExchange {
   public:
    explicit Exchange(FixBinderBridges *owner) : fix(owner) {}
    void reverse_add(std::vector<double> &data, int width) override { fix->reverse_add(data, width); }
    void forward(std::vector<double> &data, int width) override { fix->forward(data, width); }
    double sum(double local) override { return fix->sum(local); }
    double max(double local) override { return fix->max(local); }

   private:
    FixBinderBridges *fix;
  } exchange;

  // a bridge held by this process in this step: atom i (owned, the smaller ID) and the
  // closest image j of its partner, slot of the bridge in i's list
  struct Held {
    tagint ti, tj;
    int i, j, slot;
  };
  std::vector<Held> held;
  // an overlapping pair of a group atom and one outside it (contacts yes): atom i (owned, the
  // smaller ID), the closest image j of the other; its contact impulse of this step
  struct Touch {
    tagint ti, tj;
    int i, j;
  };
  std::vector<Touch> touches;
  std::vector<double> touch_impulse;    // 3 per touch (xyz, on j)

  std::vector<double> snapshot;    // x, v, omega of the owned atoms before the forces (9 each)
  std::vector<double> atom_virial; // per-atom virial of a step, 6 per owned+ghost atom
  std::vector<double> delta;       // their changes since, forwarded to the ghosts (9 each)
  std::vector<double> inv_mass, inv_inertia;
  std::vector<double> xbuild;      // owned group atoms' positions at the last list build (form > 0)

  double *comm_data;    // buffer of the current forward/reverse communication
  int comm_width;       // values per atom in it

  // global state (the same on every process)
  double nbridges;         // bridges after the last step
  double ruptures;         // since the fix was defined
  double formations;       // since the fix was defined (initial bridges not counted)
  double dissipated;       // energy dissipated by the bridges since the fix was defined
  double rotations;        // integral of the group's rigid-body omega_z dt / 2 pi
  double omega_z;          // the group's rigid-body angular velocity after the last step
  int last_iterations;     // CG iterations of the last solve
  double last_residual;    // its relative residual
  int last_held;           // contact bridges held at zero approach in the last solve
  bigint last_solve_step;  // step of the last solve (-1: none yet)
  int initialised;         // the initial bridges were made
  // steps since the fix was defined whose solve used up its iterations / whose held
  // contacts did not settle (in restart files), and the warnings given of each (capped
  // over all runs: warning_limit.h)
  double unconverged_steps, unsettled_steps;
  wetagg::WarningLimit unconverged_warnings, unsettled_warnings;
  double rmax;             // largest radius in the group
  int release_bits;        // groups a captured atom leaves (integrators of none of the group)
  double captured;         // atoms captured since the fix was defined
  wetagg::CaptureRule capture;    // dry atoms touching members join (binder_capture.h)
  std::vector<int> touching;      // per owned atom: members it overlaps (capture)

  void bridge_step(bool at_setup);
  void tally_virial();
  void sync_ghosts();
  void update_topology(int &nrupt, int &nform);
  void find_touches();
  double closing_speed(double gap) const;
  void force_kick(double sign, bool at_setup);
  int find_bridge(int holder, tagint other) const;
  void remove_bridge(int i, int slot);
  void check_list_reach();
  void capture_dry_atoms();
};

}    // namespace LAMMPS_NS

#endif
#endif
