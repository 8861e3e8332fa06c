/* -*- c++ -*- ----------------------------------------------------------
   WETAGG: keeps LAMMPS's screen and log output line-buffered once the package is in use.

   Why: an error that only one rank detects (Error::one) ends the run with MPI_Abort,
   which kills the process without flushing stdio. LAMMPS 29 Sep 2021 built with
   LAMMPS_EXCEPTIONS writes the message into the buffered screen and log and then aborts
   in main() without a flush, so in a batch run (-screen none, or stdout redirected to a
   file) the ERROR line, and often the whole log, is lost. With line buffering each line
   reaches its file when it is written, whatever ends the process afterwards, and a
   log followed with `tail -f` shows a run's progress as it happens. The cost is one
   write per output line (thermo lines, messages), which is negligible against a step.

   Called when the plugin is loaded and again by each style's init, so that a log file
   opened later with the `log` command is covered too. setvbuf() with a null buffer and
   _IOLBF only changes the buffering mode of a stream already in use on glibc (the data
   already buffered is kept and written at the next newline).
------------------------------------------------------------------------- */

#ifndef WETAGG_OUTPUT_H
#define WETAGG_OUTPUT_H

#include "lammps.h"
#include "universe.h"

#include <cstdio>

namespace wetagg {

inline void line_buffer(FILE *fp)
{
  if (fp && fp != stderr) setvbuf(fp, nullptr, _IOLBF, BUFSIZ);
}

inline void keep_output_line_buffered(LAMMPS_NS::LAMMPS *lmp)
{
  line_buffer(lmp->screen);
  line_buffer(lmp->logfile);
  if (lmp->universe) {
    line_buffer(lmp->universe->uscreen);
    line_buffer(lmp->universe->ulogfile);
  }
}

}    // namespace wetagg

#endif
