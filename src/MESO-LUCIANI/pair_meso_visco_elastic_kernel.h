/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: the pair loop of pair_style meso/visco-elastic, over a range
   of a half neighbour list, into a given force array, tallying through a
   given functor.  pair_meso_visco_elastic.cpp runs it over the whole list into
   atom->f; the /omp variant runs it over each thread's share into the thread's
   force array.  Every contact goes through meso_law.h's evaluate_contact.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_MESO_VISCO_ELASTIC_KERNEL_H
#define LMP_PAIR_MESO_VISCO_ELASTIC_KERNEL_H

#include "meso_law.h"
#include "pair_meso_visco_elastic.h"

#include "atom.h"
#include "domain.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"

namespace LAMMPS_NS {

// The plain style's energy and virial tally.
struct PairMesoViscoElastic::SerialTally {
  PairMesoViscoElastic *pair;
  void operator()(int i, int j, int nlocal, int newton_pair, double evdwl, double fx, double fy,
                  double fz, const double *del) const
  {
    pair->ev_tally_xyz(i, j, nlocal, newton_pair, evdwl, 0.0, fx, fy, fz, del[0], del[1], del[2]);
  }
};

// Each kernel carries only the terms this scene uses: no velocity reads without viscous
// pieces, no piece loop when every pair is four-parameter.
template <class Tally>
void PairMesoViscoElastic::run_kernel(int iifrom, int iito, double *f, const Tally &tally)
{
  if (setting.size_by_radius) {
    if (evflag)
      force->newton_pair ? eval_dispatch<1, 1, MesoLuciani::SIZED>(iifrom, iito, f, tally)
                         : eval_dispatch<1, 0, MesoLuciani::SIZED>(iifrom, iito, f, tally);
    else
      force->newton_pair ? eval_dispatch<0, 1, MesoLuciani::SIZED>(iifrom, iito, f, tally)
                         : eval_dispatch<0, 0, MesoLuciani::SIZED>(iifrom, iito, f, tally);
  } else {
    if (evflag)
      force->newton_pair ? eval_dispatch<1, 1, 0>(iifrom, iito, f, tally)
                         : eval_dispatch<1, 0, 0>(iifrom, iito, f, tally);
    else
      force->newton_pair ? eval_dispatch<0, 1, 0>(iifrom, iito, f, tally)
                         : eval_dispatch<0, 0, 0>(iifrom, iito, f, tally);
  }
}

template <int EVFLAG, int NEWTON_PAIR, int SIZE_FLAG, class Tally>
void PairMesoViscoElastic::eval_dispatch(int iifrom, int iito, double *f, const Tally &tally)
{
  using namespace MesoLuciani;
  switch (effects) {
    case 0:
      return;    // no pair interacts: nothing is even in the neighbour lists
    case ELASTIC:
      return eval<EVFLAG, NEWTON_PAIR, ELASTIC | SIZE_FLAG>(iifrom, iito, f, tally);
    case VISCOUS:
      return eval<EVFLAG, NEWTON_PAIR, VISCOUS | SIZE_FLAG>(iifrom, iito, f, tally);
    case ELASTIC | VISCOUS:
      return eval<EVFLAG, NEWTON_PAIR, ELASTIC | VISCOUS | SIZE_FLAG>(iifrom, iito, f, tally);
    case PIECEWISE:
      return;
    case ELASTIC | PIECEWISE:
      return eval<EVFLAG, NEWTON_PAIR, ELASTIC | PIECEWISE | SIZE_FLAG>(iifrom, iito, f, tally);
    case VISCOUS | PIECEWISE:
      return eval<EVFLAG, NEWTON_PAIR, VISCOUS | PIECEWISE | SIZE_FLAG>(iifrom, iito, f, tally);
    case ALL_EFFECTS | CROSSING:
      return eval<EVFLAG, NEWTON_PAIR, ALL_EFFECTS | CROSSING | SIZE_FLAG>(iifrom, iito, f, tally);
    default:
      return eval<EVFLAG, NEWTON_PAIR, ALL_EFFECTS | SIZE_FLAG>(iifrom, iito, f, tally);
  }
}

template <int EVFLAG, int NEWTON_PAIR, int EFFECTS, class Tally>
void PairMesoViscoElastic::eval(int iifrom, int iito, double *const f, const Tally &tally)
{
  constexpr bool HAS_ELASTIC = (EFFECTS & MesoLuciani::ELASTIC) != 0;
  constexpr bool HAS_VISCOUS = (EFFECTS & MesoLuciani::VISCOUS) != 0;
  constexpr bool IS_SIZED = (EFFECTS & MesoLuciani::SIZED) != 0;
  const double half_dt = 0.5 * update->dt;
  if (iito <= iifrom) return;
  // Flat views of x and v (LAMMPS stores them contiguously): one indirection less per pair.
  const double *const __restrict x = atom->x[0];
  const double *const __restrict v = HAS_VISCOUS ? atom->v[0] : nullptr;
  const double *const radius = IS_SIZED ? atom->radius : nullptr;
  const int *const type = atom->type;
  const tagint *const tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double *const special_lj = force->special_lj;
  const int dimension = domain->dimension;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  const MesoLuciani::TableView t = table_view();

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double radius_i = IS_SIZED ? radius[i] : 0.0;
    const MesoLuciani::PackedPair *const row = &t.pairs[type[i] * t.stride];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const int special = sbmask(j);
      j &= NEIGHMASK;

      MesoLuciani::Contact c;
      c.del[0] = xi - x[3 * j];
      c.del[1] = yi - x[3 * j + 1];
      c.del[2] = zi - x[3 * j + 2];
      c.rsq = c.del[0] * c.del[0] + c.del[1] * c.del[1] + c.del[2] * c.del[2];
      const MesoLuciani::PackedPair &p = row[type[j]];
      const double s = IS_SIZED ? radius_i + radius[j] : 1.0;
      if (!MesoLuciani::within_reach<EFFECTS>(p, c.rsq, s, t.margin)) continue;

      double dv[3] = {0.0, 0.0, 0.0};
      if (HAS_VISCOUS) {
        dv[0] = v[3 * i] - v[3 * j];
        dv[1] = v[3 * i + 1] - v[3 * j + 1];
        dv[2] = v[3 * i + 2] - v[3 * j + 2];
      }
      double viscous;
      double fmag = MesoLuciani::evaluate_contact<EFFECTS>(
          t, p, c, dv, s, half_dt, MesoLuciani::atom_pair_fallback(tag, i, j, dimension), viscous);
      if (special) fmag *= special_lj[special];

      const double fpair = -fmag * c.scale;
      const double fx = fpair * c.dir[0], fy = fpair * c.dir[1], fz = fpair * c.dir[2];
      fxi += fx;
      fyi += fy;
      fzi += fz;
      if (NEWTON_PAIR || j < nlocal) {
        f[3 * j] -= fx;
        f[3 * j + 1] -= fy;
        f[3 * j + 2] -= fz;
      }
      if (EVFLAG) {
        const double factor_lj = special ? special_lj[special] : 1.0;
        const double evdwl = eflag_either && HAS_ELASTIC
            ? MesoLuciani::contact_energy<EFFECTS>(t, p, c, s, factor_lj)
            : 0.0;
        tally(i, j, nlocal, NEWTON_PAIR, evdwl, fx, fy, fz, c.del);
      }
    }
    f[3 * i] += fxi;
    f[3 * i + 1] += fyi;
    f[3 * i + 2] += fzi;
  }
}

}    // namespace LAMMPS_NS

#endif
