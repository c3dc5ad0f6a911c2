/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* The one list of the package's styles, shared by the three load paths (plugin load, the
   lmp-meso launcher, meso_luciani.load()). */

#ifndef LMP_MESO_LUCIANI_PLUGIN_H
#define LMP_MESO_LUCIANI_PLUGIN_H

#include "lammpsplugin.h"

extern "C" {

// Hands every style of the package to `regfunc`, as LAMMPS's plugin loader expects.
void meso_luciani_register_all(lammpsplugin_regfunc regfunc, void *regfunc_arg, void *handle);

// Registers every style straight into the style tables of a LAMMPS instance, the way the
// PLUGIN package's loader does; for LAMMPS builds without PLUGIN.  Styles are lost on
// `clear` (LAMMPS 29Sep2021 and 29Aug2024 alike), so call this again after a `clear`.
void meso_luciani_register_styles(void *lmp);

// The LAMMPS version (20240829) whose headers the package was compiled against, and the name
// of the compatibility branch (meso_lammps_compat.h) that version selected.
long meso_luciani_lammps_version();
const char *meso_luciani_lammps_api();

// One line per style ("pair meso/visco-elastic: ..."), for help texts.
const char *meso_luciani_style_list();
}

#endif
