/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: pair_style meso/visco-elastic/omp, the OPENMP package's
   threads around the plain style's own pair loop (pair_meso_visco_elastic_
   kernel.h): each thread takes a share of the neighbour list, writes into its
   own force array, and LAMMPS's ThrOMP reduces them.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(meso/visco-elastic/omp,PairMesoViscoElasticOMP);
// clang-format on
#else

#ifndef LMP_PAIR_MESO_VISCO_ELASTIC_OMP_H
#define LMP_PAIR_MESO_VISCO_ELASTIC_OMP_H

#include "pair_meso_visco_elastic.h"
#include "thr_omp.h"

namespace LAMMPS_NS {

class PairMesoViscoElasticOMP : public PairMesoViscoElastic, public ThrOMP {
 public:
  PairMesoViscoElasticOMP(class LAMMPS *);

  void compute(int, int) override;
  double memory_usage() override;

 protected:
  struct ThreadTally;
};

}    // namespace LAMMPS_NS

#endif
#endif
