/* ----------------------------------------------------------------------
   MESO-LUCIANI: fix meso/nve.

   LAMMPS's fix nve evaluates F(x(t+dt), v(t+dt/2)): a dashpot then sees a
   velocity half a step old, which makes the dissipative part first-order
   accurate.  Here the force sees the prediction
       v~(t+dt) = v(t+dt/2) + lambda dt f(t)/m,
   (Groot and Warren's modified velocity Verlet; lambda = 1/2 here is their
   lambda = 1, and lambda = 0 is fix nve), and the velocity is then completed
   from the true half-step velocity:  v(t+dt) = v(t+dt/2) + dt/2 f(t+dt)/m.
------------------------------------------------------------------------- */

#include "fix_meso_nve.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include "meso_law.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STYLE = "fix meso/nve";

FixMesoNVE::FixMesoNVE(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), lambda(0.5), v_half(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "lambda") == 0) {
      if (iarg + 1 >= narg || !MesoLuciani::parse_number(arg[iarg + 1], lambda))
        error->all(FLERR, "{}: 'lambda' needs a number, got '{}'", STYLE,
                   iarg + 1 < narg ? arg[iarg + 1] : "nothing");
      if (lambda < 0.0 || lambda > 1.0)
        error->all(FLERR, "{}: lambda must be in [0, 1], got {}", STYLE, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}', expected 'lambda'", STYLE, arg[iarg]);
    }
  }
  time_integrate = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

FixMesoNVE::~FixMesoNVE()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(v_half);
}

int FixMesoNVE::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixMesoNVE::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "{} does not support run_style respa; use fix nve", STYLE);
  reset_dt();
}

void FixMesoNVE::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixMesoNVE::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const int *mask = atom->mask, *type = atom->type;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int nlocal = atom->nlocal;
  const double predict = 2.0 * lambda; // lambda dt f/m = predict * dtf/m
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    for (int d = 0; d < 3; d++) {
      v_half[i][d] = v[i][d] + dtfm * f[i][d];
      x[i][d] += dtv * v_half[i][d];
      v[i][d] = v_half[i][d] + predict * dtfm * f[i][d];
    }
  }
}

void FixMesoNVE::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  const int *mask = atom->mask, *type = atom->type;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    for (int d = 0; d < 3; d++) v[i][d] = v_half[i][d] + dtfm * f[i][d];
  }
}

void FixMesoNVE::grow_arrays(int nmax)
{
  memory->grow(v_half, nmax, 3, "meso/nve:v_half");
}

void FixMesoNVE::copy_arrays(int i, int j, int)
{
  for (int d = 0; d < 3; d++) v_half[j][d] = v_half[i][d];
}

// Atoms migrate between initial_integrate and final_integrate: v_half must travel along.
int FixMesoNVE::pack_exchange(int i, double *buf)
{
  for (int d = 0; d < 3; d++) buf[d] = v_half[i][d];
  return 3;
}

int FixMesoNVE::unpack_exchange(int nlocal, double *buf)
{
  for (int d = 0; d < 3; d++) v_half[nlocal][d] = buf[d];
  return 3;
}

double FixMesoNVE::memory_usage()
{
  return 3.0 * sizeof(double) * atom->nmax;
}
