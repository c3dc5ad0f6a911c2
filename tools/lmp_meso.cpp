/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   lmp-meso: a drop-in for `lmp` with the MESO-LUCIANI styles registered
   before the input is read.  For LAMMPS builds without the PLUGIN package.
------------------------------------------------------------------------- */

#include "input.h"
#include "lammps.h"

#include "meso_luciani_plugin.h"

#include <cstdio>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

static const char *const CLEAR_NOTE =
    "Note: in LAMMPS 29Sep2021 the 'clear' command rebuilds the style tables, so the\n"
    "MESO-LUCIANI styles are gone after 'clear'; start a new lmp-meso run instead.\n";

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);

  for (int a = 1; a < argc; a++)
    if (strcmp(argv[a], "-h") == 0 || strcmp(argv[a], "-help") == 0) {
      if (me == 0)
        printf("lmp-meso: LAMMPS with the MESO-LUCIANI styles registered.\n\n"
               "MESO-LUCIANI styles:\n%s\n%s\nLAMMPS's own help follows (it does not list the "
               "styles above).\n\n",
               meso_luciani_style_list(), CLEAR_NOTE);
      fflush(stdout);
      break;
    }

  auto lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  meso_luciani_register_styles(lammps);
  lammps->input->file();
  delete lammps;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
