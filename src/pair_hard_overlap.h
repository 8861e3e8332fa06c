/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: pair_style hard/overlap, the hard-particle overlap collision rule of
   Hopkins & Louge (1990). See doc/pair_hard_overlap.rst.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hard/overlap,PairHardOverlap);
// clang-format on
#else

#ifndef LMP_PAIR_HARD_OVERLAP_H
#define LMP_PAIR_HARD_OVERLAP_H

#include "core/contact_solver.h"
#include "core/hard_collision.h"
#include "core/overlap_stats.h"
#include "core/size_neighbors.h"
#include "core/stamp_marks.h"
#include "fault_watch.h"
#include "ghost_exchange.h"
#include "neighbor_pairs.h"
#include "pair.h"

#include <cfloat>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairHardOverlap : public Pair {
 public:
  PairHardOverlap(class LAMMPS *);
  ~PairHardOverlap() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  void *extract(const char *, int &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // statistics of the last step on this rank (pairs with a ghost count one half)
  const wetagg::OverlapStats &step_stats() const { return last_step; }

  // The neighbor pairs (half, radius-sized cutoffs, newton off) as of LAMMPS's last
  // neighbor build: the style's own list (core/size_neighbors.h), made again after each
  // build, or LAMMPS's where the style cannot make its own (see init_style).
  // A fix that reads them calls want_neighbors() in its init(), so that the list is made at
  // each of LAMMPS's builds (the pair style alone may look only within contact each step).
  wetagg::NeighborPairs neighbors();
  bool makes_own_list() const { return own_list; }
  void want_neighbors();

 protected:
  double **restitution;             // e[I][J]
  int drag_groupbits;               // groups of fix binder/stokes (no free-flight correction)
  std::vector<double> maxrad;       // largest radius of each type, for the cutoffs
  enum { RULE_CONTACT, RULE_OVERLAP } rule;    // where a fresh collision acts
  bool chains;                      // collisions brought about within a step collide in it
  static constexpr int MAX_CHAIN_ROUNDS = 20;
  std::vector<double> chain_window; // per owned+ghost atom: time since its bounce (chains)
  std::vector<char> pressed;        // owned atoms held by a persistent contact this step
  int max_sweeps;                   // limit of solver sweeps per step
  double tolerance;                 // relative violation of the restitution targets accepted
  enum { COMM_COUNTS, COMM_INCREMENTS, COMM_DIRECTION, COMM_WINDOW, COMM_OWNERS } comm_mode;
  int sweeps_done;                  // in the last step
  bigint unconverged_steps;         // steps that hit max_sweeps
  bigint cascades;                  // rounds of collisions caused by other collisions
  bigint last_solve_step;           // step of the last solve (-1: none); kept in restart files
  double activation;                // pushed-into-approach threshold, times the fastest approach
  // floor of the tolerance and of the threshold, times the step's largest velocity
  // component: the rounding of a relative velocity computed from such velocities
  static constexpr double ROUNDOFF = 16.0 * DBL_EPSILON;
  double separation;                // fraction of binder-held overlaps removed per step (0: off)
  double reach;                     // pairs short of contact by this fraction of it join the
                                    // step's cascade when pushed to close the gap (0: off)
  bool whole_network;               // e = 0 binder pairs answer a push as one network
  double max_overlap;               // overlap (of the contact distance) that warns (0: never)
  FaultWatch faults;                // non-finite or lost atoms, deep overlaps, unconverged steps
  wetagg::ContactSolver solver;
  enum { LIST_CONTACTS, LIST_OWN, LIST_LAMMPS } list_choice;    // keyword 'neighbors'
  bool own_list = false;                         // this run uses the style's own list
  bool contact_pairs_only = false;               // the step's pairs come from contact_pairs
  double contact_reach = 0.0;                    // the skin of contact_pairs (reach)
  wetagg::SizeNeighborList contact_pairs;        // pairs within reach of contact, each step
  int logged_source = -1;                        // where pairs came from, as last logged
  wetagg::NeighborPairs step_pairs();
  wetagg::SizeNeighborList own_pairs;
  bigint own_pairs_build = -1;                   // neighbor->ncalls it was made after
  std::vector<double> dv;           // velocity increments in a step, 3 per owned+ghost atom
  std::vector<double> dvy;          // increments along the warm start's direction (warm_start)
  std::vector<double> counts;       // coupling sums (ContactSolver::COUPLING_SUMS) per owned+ghost atom
  std::vector<double> inv_mass;
  std::vector<double> dx;           // position corrections of owned atoms (rule contact)
  // owned atoms that some rank or periodic image holds as a ghost, found at the start of
  // each solve (find_owners): a phase none of whose pairs has such an atom or
  // a ghost, on any rank, changes no ghost's increments, so the exchange after it is skipped
  std::vector<char> shared;
  // each ghost's owner, found at the start of each solve (core/ghost_owners.h). On one rank
  // the solver's exchanges copy the rows of the phase's ghosts from their owners, and after
  // a phase the rows of the images of its particles, instead of communicating every
  // ghost's (the same values where anyone reads them); on several ranks they send the rows
  // of the phase's owned particles that ghosts copy (phase_sent) straight to the ranks
  // holding those ghosts (ghost_exchange.h)
  bool direct_images = false;       // one rank
  wetagg::GhostExchange direct;
  // several ranks, each exchanging with every other both ways (two ranks, always): the
  // iterations' restart sum travels with their exchange of increments instead of taking a
  // reduction of its own (the same sum, see GhostExchange::exchange)
  bool sums_travel = false;
  std::vector<int> phase_ghosts;    // one rank: the ghosts in the phase's pairs
  std::vector<int> phase_imaged;    // one rank: the phase's owned particles that have images
  std::vector<int> phase_sent;      // several ranks: the phase's owned particles ghosts copy
  wetagg::StampMarks listed;        // list_phase_atoms(): the atoms of the current phase
  void find_owners(int nlocal, int nall);
  void list_phase_atoms(int nlocal);
  void exchange(decltype(comm_mode) mode, double *sum = nullptr);
  double *exchanged_rows();
  int exchanged_width() const;
  wetagg::OverlapStats last_step;

  void allocate();
  bool already_solved();
  void report_run_counts();
  // or'ed with ContactSolver::phase_flags() in the phase loop's one reduction
  static constexpr int PHASE_ADDED = 8;
  static_assert((PHASE_ADDED & (wetagg::ContactSolver::WARM_ANY | wetagg::ContactSolver::PHASE_GHOSTS |
                                wetagg::ContactSolver::PHASE_SHARED)) == 0,
                "the phase loop's flags share one int");
  void warm_start(int nlocal, int flags);
  bool solve_contacts(int nlocal, int nall, double accept, bool phase_ghosts);
  bool solve_step(int nlocal, int nall, double &fastest);
  bool cascade_complete(double threshold, int flags);
  void apply_solution(int nlocal);
  bool add_pair(int i, int j, const wetagg::PairContact &c, double r, const wetagg::ContactTiming &timing);
  void add_near(int i, int j, const wetagg::PairContact &c, double **v, double dt);
  bool add_at_overlap(int i, int j, const wetagg::PairContact &c, double r, bool collide);
  bool next_chain_round(int nlocal, double fastest);
  bool first_of(const char *keyword, const char *value, const char *first, const char *second);
  void separate_binder_pairs(int nlocal);
  void set_coeff(int ilo, int ihi, int jlo, int jhi, double e);
  void coeff_from_file(int narg, char **arg);
  std::string read_potential_text(const std::string &file);
};

}    // namespace LAMMPS_NS

#endif
#endif
