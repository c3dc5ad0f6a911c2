/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

#include "pair_meso_visco_elastic_omp.h"
#include "omp_compat.h"
#include "pair_meso_visco_elastic_kernel.h"

#include "atom.h"
#include "comm.h"
#include "neigh_list.h"
#include "suffix.h"

using namespace LAMMPS_NS;

// One thread's energy and virial tally, into its ThrData.
struct PairMesoViscoElasticOMP::ThreadTally {
  PairMesoViscoElasticOMP *pair;
  ThrData *thr;
  void operator()(int i, int j, int nlocal, int newton_pair, double evdwl, double fx, double fy,
                  double fz, const double *del) const
  {
    pair->ev_tally_xyz_thr(pair, i, j, nlocal, newton_pair, evdwl, 0.0, fx, fy, fz, del[0], del[1],
                           del[2], thr);
  }
};

PairMesoViscoElasticOMP::PairMesoViscoElasticOMP(LAMMPS *lmp) :
    PairMesoViscoElastic(lmp), ThrOMP(lmp, THR_PAIR)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

void PairMesoViscoElasticOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // the table, the checks and the network advice: once, before the threads start
  prepare_compute();

  const int nall = atom->nlocal + atom->nghost;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;

#if defined(_OPENMP)
#pragma omp parallel LMP_DEFAULT_NONE LMP_SHARED(eflag, vflag)
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag, vflag, nall, eatom, vatom, nullptr, thr);
    run_kernel(ifrom, ito, thr->get_f()[0], ThreadTally{this, thr});
    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag, vflag, thr);
  }
}

double PairMesoViscoElasticOMP::memory_usage()
{
  return PairMesoViscoElastic::memory_usage() + memory_usage_thr();
}
