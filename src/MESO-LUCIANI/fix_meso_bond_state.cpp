/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: per-bond state of bond_style meso/visco-elastic.
------------------------------------------------------------------------- */

#include "fix_meso_bond_state.h"
#include "meso_lammps_compat.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "error.h"
#include "memory.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STYLE = "fix MESO_BOND_STATE (internal to bond_style meso/visco-elastic)";

FixMesoBondState::FixMesoBondState(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), partner(nullptr), rest(nullptr), allocated_rows(0), breakable(true),
    broken_here(0), broken_total(0)
{
  if (narg != 3) error->all(FLERR, "{}: takes no arguments", STYLE);
  if (!atom->molecular || !atom->avec->bonds_allow)
    error->all(FLERR, "{}: atom style {} has no bonds", STYLE, atom->atom_style);
  if (atom->bond_per_atom < 1)
    error->all(FLERR,
               "{}: the atoms have no bond slots; give them some, for example with create_box "
               "... extra/bond/per/atom N or read_data ... extra/bond/per/atom N",
               STYLE);
  slots = atom->bond_per_atom;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  nevery = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixMesoBondState::~FixMesoBondState()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(partner);
  memory->destroy(rest);
}

int FixMesoBondState::setmask()
{
  return END_OF_STEP;
}

void FixMesoBondState::init()
{
  if (atom->bond_per_atom != slots)
    error->all(FLERR, "{}: bonds per atom changed from {} to {}; the plastic state cannot follow",
               STYLE, slots, atom->bond_per_atom);
}

void FixMesoBondState::end_of_step()
{
  account_broken();
}

// Bonds can also break in the setup of a run (run 0 has no step).
void FixMesoBondState::post_run()
{
  account_broken();
}

// Keeps atom->nbonds (thermo 'bonds', write_data, restart headers) equal to the bonds left.
void FixMesoBondState::account_broken()
{
  if (!breakable) return;    // the same on every rank: the coefficients are global
  bigint here = broken_here, all = 0;
  MPI_Allreduce(&here, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  broken_here = 0;
  broken_total += all;
  atom->nbonds -= all;
}

double FixMesoBondState::compute_scalar()
{
  return double(broken_total);
}

double &FixMesoBondState::rest_length(int i, int m, double partner_id, double fresh)
{
  if (partner[i][m] != partner_id) {
    partner[i][m] = partner_id;
    rest[i][m] = fresh;
  }
  return rest[i][m];
}

void FixMesoBondState::remove_slot(int i, int m)
{
  const int last = atom->num_bond[i] - 1;
  for (int k = m; k < last; k++) {
    atom->bond_type[i][k] = atom->bond_type[i][k + 1];
    atom->bond_atom[i][k] = atom->bond_atom[i][k + 1];
    partner[i][k] = partner[i][k + 1];
    rest[i][k] = rest[i][k + 1];
  }
  partner[i][last] = 0.0;
  rest[i][last] = 0.0;
  atom->num_bond[i] = last;
}

// New rows start empty: read_data adds atoms without set_arrays().
void FixMesoBondState::grow_arrays(int nmax)
{
  memory->grow(partner, nmax, slots, "meso/bond/state:partner");
  memory->grow(rest, nmax, slots, "meso/bond/state:rest");
  for (int i = allocated_rows; i < nmax; i++) set_arrays(i);
  allocated_rows = nmax;
}

void FixMesoBondState::copy_arrays(int i, int j, int)
{
  std::memcpy(partner[j], partner[i], sizeof(double) * slots);
  std::memcpy(rest[j], rest[i], sizeof(double) * slots);
}

void FixMesoBondState::set_arrays(int i)
{
  for (int m = 0; m < slots; m++) partner[i][m] = rest[i][m] = 0.0;
}

int FixMesoBondState::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < slots; m++) {
    buf[2 * m] = partner[i][m];
    buf[2 * m + 1] = rest[i][m];
  }
  return 2 * slots;
}

int FixMesoBondState::unpack_exchange(int i, double *buf)
{
  for (int m = 0; m < slots; m++) {
    partner[i][m] = buf[2 * m];
    rest[i][m] = buf[2 * m + 1];
  }
  return 2 * slots;
}

int FixMesoBondState::pack_restart(int i, double *buf)
{
  buf[0] = 2 * slots + 1;    // LAMMPS's convention: the first value counts the values
  return pack_exchange(i, buf + 1) + 1;
}

void FixMesoBondState::unpack_restart(int i, int nth)
{
  double **extra = atom->extra;
  int offset = 0;
  for (int k = 0; k < nth; k++) offset += static_cast<int>(extra[i][offset]);
  if (static_cast<int>(extra[i][offset]) != 2 * slots + 1)
    MesoCompat::error_one(lmp, FLERR,
                          fmt::format("{}: the restart file holds a state for {} bonds per atom, "
                                      "not {}",
                                      STYLE, (static_cast<int>(extra[i][offset]) - 1) / 2, slots));
  unpack_exchange(i, &extra[i][offset + 1]);
}

int FixMesoBondState::size_restart(int)
{
  return 2 * slots + 1;
}

int FixMesoBondState::maxsize_restart()
{
  return 2 * slots + 1;
}

void FixMesoBondState::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    const double total = double(broken_total);
    const int size = sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&total, sizeof(double), 1, fp);
  }
}

void FixMesoBondState::restart(char *buf)
{
  double total;
  std::memcpy(&total, buf, sizeof(double));
  broken_total = bigint(total);
}

double FixMesoBondState::memory_usage()
{
  return 2.0 * sizeof(double) * slots * atom->nmax;
}
