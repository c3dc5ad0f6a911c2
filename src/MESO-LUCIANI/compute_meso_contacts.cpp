/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: compute meso/contacts.
   A neighbour j of atom i is an elastic contact when an elastic piece of the
   law in force for their types acts at their distance (D < De in the
   four-parameter form), and a viscous link when a viscous piece does
   (D < Dv).  The law is the pair style's own, after mixing and fix adapt.
   The pairs come from the pair style's own half list (its skin covers the
   motion since the last re-neighbouring).  An occasional list of our own would
   be wrong after a second run at the same timestep with new cutoffs: LAMMPS
   29Sep2021 keeps its stencil by timestep (compute coord/atom shows the same).
------------------------------------------------------------------------- */

#include "compute_meso_contacts.h"
#include "meso_lammps_compat.h"
#include "meso_law.h"
#include "pair_meso_visco_elastic.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using MesoLuciani::PieceKind;

static const char *const STYLE = "compute meso/contacts";

ComputeMesoContacts::ComputeMesoContacts(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), contacts(nullptr), pair(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "{}: takes no arguments after 'compute ID group meso/contacts', got {}",
               fmt::format("{} {}", STYLE, id), narg - 3);
  peratom_flag = 1;
  size_peratom_cols = 2;
  comm_reverse = 2;
}

ComputeMesoContacts::~ComputeMesoContacts()
{
  memory->destroy(contacts);
}

void ComputeMesoContacts::init()
{
  pair = dynamic_cast<PairMesoViscoElastic *>(force->pair_match("^meso/visco-elastic", 0, 0));
  if (!pair) {
    int instances = 0;
    while (force->pair_match("^meso/visco-elastic", 0, instances + 1)) instances++;
    if (instances > 1)
      error->all(FLERR,
                 "{}: pair_style hybrid has {} instances of meso/visco-elastic; this compute "
                 "counts the contacts of one law and supports a single instance",
                 fmt::format("{} {}", STYLE, id), instances);
    error->all(FLERR, "{}: needs pair_style meso/visco-elastic (alone or in pair_style hybrid)",
               fmt::format("{} {}", STYLE, id));
  }
}

void ComputeMesoContacts::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(contacts);
    nmax = atom->nmax;
    memory->create(contacts, nmax, 2, "meso/contacts:contacts");
    array_atom = contacts;
  }
  const int newton_pair = force->newton_pair;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + (newton_pair ? atom->nghost : 0);
  for (int i = 0; i < nall; i++) contacts[i][0] = contacts[i][1] = 0.0;

  if (!pair->list)
    error->all(FLERR, "{}: the pair style has no neighbour list yet; use it after a run",
               fmt::format("{} {}", STYLE, id));
  const PairMesoViscoElastic::HostList list = pair->host_list();
  double **x = atom->x;
  const int *type = atom->type;
  const int *mask = atom->mask;
  // Each pair once: with newton on, a ghost j's count is summed into its owner below; with
  // newton off, the rank that owns j sees the pair too and counts it there.  A full list
  // (KOKKOS) holds each pair under both atoms: each counts its own.
  for (int ii = 0; ii < list.inum; ii++) {
    const int i = list.ilist[ii];
    const int *jlist = list.firstneigh[i];
    for (int jj = 0; jj < list.numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0];
      const double dy = x[i][1] - x[j][1];
      const double dz = x[i][2] - x[j][2];
      const double scale = pair->threshold_scale(i, j);    // "size radius": a law of ratios
      if (!(scale > 0.0)) continue;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz) / scale;
      const MesoLuciani::PairLaw &law = pair->law_in_force(type[i], type[j]);
      const double elastic = law.acts(PieceKind::Elastic, r) ? 1.0 : 0.0;
      const double viscous = law.acts(PieceKind::Viscous, r) ? 1.0 : 0.0;
      contacts[i][0] += elastic;
      contacts[i][1] += viscous;
      if (list.half && (newton_pair || j < nlocal)) {
        contacts[j][0] += elastic;
        contacts[j][1] += viscous;
      }
    }
  }
  if (newton_pair) MesoCompat::reverse_comm(comm, this);
  for (int i = 0; i < nlocal; i++)
    if (!(mask[i] & groupbit)) contacts[i][0] = contacts[i][1] = 0.0;
}

int ComputeMesoContacts::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = contacts[i][0];
    buf[m++] = contacts[i][1];
  }
  return m;
}

void ComputeMesoContacts::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    contacts[list[k]][0] += buf[m++];
    contacts[list[k]][1] += buf[m++];
  }
}

double ComputeMesoContacts::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}
