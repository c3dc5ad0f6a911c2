/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: fix meso/ground/omp, the ground contacts of the group's atoms
   shared out over the OPENMP package's threads.  Each atom is one thread's:
   its force is the plain fix's to the last bit; the sums (energy, force on the
   ground, contacts, dissipation) are added thread by thread in a fixed order.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(meso/ground/omp,FixMesoGroundOMP);
// clang-format on
#else

#ifndef LMP_FIX_MESO_GROUND_OMP_H
#define LMP_FIX_MESO_GROUND_OMP_H

#include "fix_meso_ground.h"

#include <vector>

namespace LAMMPS_NS {

class FixMesoGroundOMP : public FixMesoGround {
 public:
  FixMesoGroundOMP(class LAMMPS *, int, char **);
  ~FixMesoGroundOMP() override;
  void post_force(int) override;

 protected:
  std::vector<ContactSums> thread_sums;
  double **atom_virial = nullptr;    // per atom, when the virial is tallied
  int virial_nmax = 0;
};

}    // namespace LAMMPS_NS

#endif
#endif
