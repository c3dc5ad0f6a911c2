/* -*- c++ -*- -------------------------------------------------------------
   MESO-LUCIANI: the one list of the package's styles, shared by the three
   load paths (plugin load, the lmp-meso launcher, meso_luciani.load()).
------------------------------------------------------------------------- */

#ifndef LMP_MESO_LUCIANI_PLUGIN_H
#define LMP_MESO_LUCIANI_PLUGIN_H

#include "lammpsplugin.h"

extern "C" {

// Hands every style of the package to `regfunc`, as LAMMPS's plugin loader expects.
void meso_luciani_register_all(lammpsplugin_regfunc regfunc, void *regfunc_arg, void *handle);

// Registers every style straight into the style tables of a LAMMPS instance, the way the
// PLUGIN package's loader does; for LAMMPS builds without PLUGIN.  Styles are lost on
// `clear` in LAMMPS 29Sep2021, so call this again after a `clear`.
void meso_luciani_register_styles(void *lmp);

// One line per style ("pair meso/visco-elastic: ..."), for help texts.
const char *meso_luciani_style_list();
}

#endif
