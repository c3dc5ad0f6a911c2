/* -*- c++ -*- -------------------------------------------------------------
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
  void reset_dt() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 protected:
  double lambda; // predicted v(t+dt) = v(t+dt/2) + lambda dt f(t)/m
  double dtv, dtf;
  double **v_half; // the true half-step velocity, kept while atom->v holds the prediction
};

} // namespace LAMMPS_NS

#endif
#endif
