/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

#include "fix_meso_ground_omp.h"
#include "omp_compat.h"

#include "atom.h"
#include "comm.h"
#include "memory.h"

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace LAMMPS_NS;

FixMesoGroundOMP::FixMesoGroundOMP(LAMMPS *lmp, int narg, char **arg) :
    FixMesoGround(lmp, narg, arg)
{
}

FixMesoGroundOMP::~FixMesoGroundOMP()
{
  memory->destroy(atom_virial);
}

void FixMesoGroundOMP::post_force(int vflag)
{
  begin_step(vflag);
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nthreads = comm->nthreads;
  thread_sums.assign(nthreads, ContactSums());
  if (evflag && atom->nmax > virial_nmax) {
    memory->destroy(atom_virial);
    virial_nmax = atom->nmax;
    memory->create(atom_virial, virial_nmax, 6, "meso/ground/omp:atom_virial");
  }
  const bool tally = evflag != 0;

#if defined(_OPENMP)
#pragma omp parallel num_threads(nthreads)
#endif
  {
#if defined(_OPENMP)
    const int tid = omp_get_thread_num();
#else
    const int tid = 0;
#endif
    ContactSums &sums = thread_sums[tid];
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
    for (int i = 0; i < nlocal; i++) {
      ground_force[i][0] = ground_force[i][1] = ground_force[i][2] = 0.0;
      double virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
      if (mask[i] & groupbit) {
        visit_contacts(i, ground_force[i], sums, virial);
        f[i][0] += ground_force[i][0];
        f[i][1] += ground_force[i][1];
        f[i][2] += ground_force[i][2];
      }
      if (tally)
        for (int k = 0; k < 6; k++) atom_virial[i][k] = virial[k];
    }
  }
  // Fix::v_tally adds to one global sum: after the threads, atom by atom.
  if (tally)
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) v_tally(i, atom_virial[i]);
  for (const ContactSums &sums : thread_sums) add_sums(sums);
}
