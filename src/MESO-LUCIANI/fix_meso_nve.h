/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: fix meso/nve, velocity Verlet whose force evaluation sees a
   predicted full-step velocity, so that dashpots are second-order accurate.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(meso/nve,FixMesoNVE);
// clang-format on
#else

#ifndef LMP_FIX_MESO_NVE_H
#define LMP_FIX_MESO_NVE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixMesoNVE : public Fix {
 public:
  FixMesoNVE(class LAMMPS *, int, char **);
  ~FixMesoNVE() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void initial_integrate_respa(int, int, int) override;
  void final_integrate_respa(int, int) override;
  void reset_dt() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 protected:
  double lambda;    // predicted v(t+dt) = v(t+dt/2) + lambda dt f(t)/m
  double dtv, dtf;
  double **v_half;    // the true half-step velocity, kept while atom->v holds the prediction

  // rRESPA: the prediction is made for the outermost level's forces (the pair style's, where
  // the dashpots are), from their kick of the previous step; atom->v holds it from the last
  // innermost drift of the step (so that the ghost atoms get it too) until the outermost
  // forces have been computed.
  int outer_level;
  double *step_respa;
  int innermost_drifts, innermost_drifts_per_step;
  double **predicted_kick;
  void kick(double dtf_level);
  template <class Visit> void each_atom(Visit visit);
};

}    // namespace LAMMPS_NS

#endif
#endif
