/* ----------------------------------------------------------------------
   WETAGG: the one loader that registers every style of the package.
   Load with:   plugin load /path/to/wetaggplugin.so
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "error.h"
#include "lammps.h"
#include "version.h"

#include "fix_hard_overlap_stats.h"
#include "pair_hard_overlap.h"

using namespace LAMMPS_NS;

namespace {

template <class T> void *make_pair(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> void *make_fix(LAMMPS *lmp, int argc, char **argv)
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
  auto lmp = (LAMMPS *) lmpptr;
  // A plugin is only safe in the exact LAMMPS it was compiled against: class layouts
  // change between versions and LAMMPS itself checks nothing.
  if (lmp->num_ver != WETAGG_LAMMPS_VERSION)
    lmp->error->all(FLERR, "WETAGG plugin was compiled for LAMMPS version {} ({}) but this is "
                    "LAMMPS {} ({}); rebuild the plugin against this LAMMPS source tree",
                    WETAGG_LAMMPS_VERSION, LAMMPS_VERSION, lmp->num_ver, lmp->version);

  auto reg = (lammpsplugin_regfunc) regfunc;
  register_style(reg, handle, lmp, "pair", "hard/overlap",
                 "hard-particle overlap collisions (Hopkins & Louge 1990)",
                 (void *) &make_pair<PairHardOverlap>, false);
  register_style(reg, handle, lmp, "fix", "hard/overlap/stats",
                 "overlap-at-detection statistics and time-step set point for hard/overlap",
                 (void *) &make_fix<FixHardOverlapStats>, true);
}
