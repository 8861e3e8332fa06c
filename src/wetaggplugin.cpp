/* ----------------------------------------------------------------------
   WETAGG: the one loader that registers every style of the package.
   Load with:   plugin load /path/to/wetaggplugin.so
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "fmt/format.h"
#include "lammps.h"
#include "library.h"
#include "version.h"

#include "compute_agglomerate.h"
#include "compute_fragments.h"
#include "fix_binder_bridges.h"
#include "fix_binder_stokes.h"
#include "fix_flip_guard.h"
#include "fix_hard_overlap_stats.h"
#include "fix_neighbor_shear.h"
#include "fix_recenter_shear.h"
#include "pair_hard_overlap.h"
#include "wetagg_info.h"
#include "wetagg_output.h"

#include <string>

using namespace LAMMPS_NS;

// The version the plugin accepts; the tests build a copy that claims another one.
#ifndef WETAGG_PLUGIN_BUILT_FOR
#define WETAGG_PLUGIN_BUILT_FOR WETAGG_LAMMPS_VERSION
#endif

namespace {

template <class T> void *make_pair(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> void *make_command(LAMMPS *lmp)
{
  return new T(lmp);
}
// fixes and computes take their arguments
template <class T> void *make_with_args(LAMMPS *lmp, int argc, char **argv)
{
  return new T(lmp, argc, argv);
}

void register_style(lammpsplugin_regfunc register_plugin, void *handle, void *lmp,
                    const char *style, const char *name, const char *info, void *creator,
                    bool with_args)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = style;
  plugin.name = name;
  plugin.info = info;
  plugin.author = "WETAGG developers";
  if (with_args)
    plugin.creator.v2 = (lammpsplugin_factory2 *) creator;
  else
    plugin.creator.v1 = (lammpsplugin_factory1 *) creator;
  plugin.handle = handle;
  (*register_plugin)(&plugin, lmp);
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmpptr, void *handle, void *regfunc)
{
  // A plugin is only safe in the exact LAMMPS it was compiled against: class layouts
  // change between versions and LAMMPS itself checks nothing. Only the C library
  // interface is used until the version is known to match, and a mismatch ends the
  // run with an error rather than registering styles that would crash.
  const int running = lammps_version(lmpptr);
  if (running != WETAGG_PLUGIN_BUILT_FOR) {
    const std::string msg = fmt::format(
        "ERROR: WETAGG plugin was compiled for LAMMPS {} ({}) but this is LAMMPS {}; "
        "rebuild it against the source tree of this LAMMPS (tools/bootstrap.sh or -DLAMMPS_SOURCE_DIR)",
        LAMMPS_VERSION, WETAGG_PLUGIN_BUILT_FOR, running);
    // (no quote characters in msg: the 4 Jul 2026 LAMMPS reads one as an unmatched quote)
    lammps_command(lmpptr, fmt::format("print \"{}\"", msg).c_str());
    lammps_command(lmpptr, "quit 1");
    return;
  }
  wetagg::keep_output_line_buffered(static_cast<LAMMPS *>(lmpptr));
  auto reg = (lammpsplugin_regfunc) regfunc;
  register_style(reg, handle, lmpptr, "pair", "hard/overlap",
                 "hard-particle overlap collisions (Hopkins & Louge 1990)",
                 (void *) &make_pair<PairHardOverlap>, false);
  register_style(reg, handle, lmpptr, "fix", "hard/overlap/stats",
                 "overlap-at-detection statistics and time-step set point for hard/overlap",
                 (void *) &make_with_args<FixHardOverlapStats>, true);
  register_style(reg, handle, lmpptr, "fix", "WETAGG/FLIPGUARD",
                 "internal: neighbor rebuilds around box flips for Lees-Edwards velocities",
                 (void *) &make_with_args<FixFlipGuard>, true);
  register_style(reg, handle, lmpptr, "fix", "binder/stokes",
                 "Stokes drag of a binder relative to the agglomerate's rigid-body motion",
                 (void *) &make_with_args<FixBinderStokes>, true);
  register_style(reg, handle, lmpptr, "fix", "binder/bridges",
                 "viscous liquid bridges between wet particles, integrated implicitly",
                 (void *) &make_with_args<FixBinderBridges>, true);
  register_style(reg, handle, lmpptr, "fix", "recenter/shear",
                 "holds a group's centre of mass at the box centre in Lees-Edwards shear",
                 (void *) &make_with_args<FixRecenterShear>, true);
  register_style(reg, handle, lmpptr, "fix", "neighbor/shear",
                 "neighbor-list rebuilds from displacements relative to the box's deformation",
                 (void *) &make_with_args<FixNeighborShear>, true);
  register_style(reg, handle, lmpptr, "compute", "agglomerate",
                 "major axis, elongation, orientation and gyration of a group",
                 (void *) &make_with_args<ComputeAgglomerate>, true);
  register_style(reg, handle, lmpptr, "compute", "fragments",
                 "fragments of the bridge network: count, largest mass ratio, shape, chipped singles",
                 (void *) &make_with_args<ComputeFragments>, true);
  register_style(reg, handle, lmpptr, "command", "wetagg", "reports the loaded WETAGG package",
                 (void *) &make_command<WetaggInfo>, false);
}
