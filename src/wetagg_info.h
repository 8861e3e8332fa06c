/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: command 'wetagg', which reports the loaded package. Placed right after
   'plugin load' it turns a failed load (which LAMMPS only logs) into an immediate
   "ERROR: Unknown command: wetagg". See doc/wetagg.rst.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(wetagg,WetaggInfo);
// clang-format on
#else

#ifndef LMP_WETAGG_INFO_H
#define LMP_WETAGG_INFO_H

#include "command.h"

namespace LAMMPS_NS {

class WetaggInfo : public Command {
 public:
  WetaggInfo(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
