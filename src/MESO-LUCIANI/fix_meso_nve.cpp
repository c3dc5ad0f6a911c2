/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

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
#include "respa.h"
#include "update.h"
#include "utils.h"

#include "meso_law.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STYLE = "fix meso/nve";

FixMesoNVE::FixMesoNVE(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), lambda(0.5), v_half(nullptr), outer_level(-1), step_respa(nullptr),
    innermost_drifts(0), innermost_drifts_per_step(0), predicted_kick(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "lambda") == 0) {
      if (iarg + 1 >= narg || !MesoLuciani::parse_number(arg[iarg + 1], lambda))
        error->all(FLERR, "{}: 'lambda' needs a number, got '{}'", fmt::format("{} {}", STYLE, id),
                   iarg + 1 < narg ? arg[iarg + 1] : "nothing");
      if (lambda < 0.0 || lambda > 1.0)
        error->all(FLERR, "{}: lambda must be in [0, 1], got {}", fmt::format("{} {}", STYLE, id),
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}', expected 'lambda'",
                 fmt::format("{} {}", STYLE, id), arg[iarg]);
    }
  }
  time_integrate = 1;
  create_attribute = 1;    // atoms made mid-step (fix deposit, fix pour) get set_arrays()
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

FixMesoNVE::~FixMesoNVE()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(v_half);
  memory->destroy(predicted_kick);
}

int FixMesoNVE::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | INITIAL_INTEGRATE_RESPA | FINAL_INTEGRATE_RESPA;
}

void FixMesoNVE::init()
{
  reset_dt();
  outer_level = -1;
  if (utils::strmatch(update->integrate_style, "^respa")) {
    auto respa = dynamic_cast<Respa *>(update->integrate);
    outer_level = respa->nlevels - 1;
    step_respa = respa->step;
    innermost_drifts_per_step = 1;
    for (int level = 0; level < outer_level; level++)
      innermost_drifts_per_step *= respa->loop[level];
  }
}

void FixMesoNVE::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

// Calls visit(i, 1/m_i) for every local atom of the group.
template <class Visit> void FixMesoNVE::each_atom(Visit visit)
{
  const int *mask = atom->mask, *type = atom->type;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) visit(i, 1.0 / (rmass ? rmass[i] : mass[type[i]]));
}

void FixMesoNVE::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double predict = 2.0 * lambda;    // lambda dt f/m = predict * dtf/m
  each_atom([&](int i, double inverse_mass) {
    const double dtfm = dtf * inverse_mass;
    for (int d = 0; d < 3; d++) {
      v_half[i][d] = v[i][d] + dtfm * f[i][d];
      x[i][d] += dtv * v_half[i][d];
      v[i][d] = v_half[i][d] + predict * dtfm * f[i][d];
    }
  });
}

void FixMesoNVE::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  each_atom([&](int i, double inverse_mass) {
    for (int d = 0; d < 3; d++) v[i][d] = v_half[i][d] + dtf * inverse_mass * f[i][d];
  });
}

// v += dtf_level f / m for the group: the kick of one rRESPA level with that level's forces.
void FixMesoNVE::kick(double dtf_level)
{
  double **v = atom->v, **f = atom->f;
  each_atom([&](int i, double inverse_mass) {
    for (int d = 0; d < 3; d++) v[i][d] += dtf_level * inverse_mass * f[i][d];
  });
}

void FixMesoNVE::initial_integrate_respa(int, int ilevel, int)
{
  const double dtf_level = 0.5 * step_respa[ilevel] * force->ftm2v;
  if (ilevel == outer_level) {
    // atom->f holds the outermost forces of the last step: remember their predicted kick
    double **f = atom->f;
    const double predict = 2.0 * lambda;
    each_atom([&](int i, double inverse_mass) {
      for (int d = 0; d < 3; d++)
        predicted_kick[i][d] = predict * dtf_level * inverse_mass * f[i][d];
    });
    innermost_drifts = 0;
  }
  kick(dtf_level);
  if (ilevel == 0) {
    double **x = atom->x, **v = atom->v;
    const double dtv_level = step_respa[0];
    const bool last_drift = ++innermost_drifts == innermost_drifts_per_step;
    each_atom([&](int i, double) {
      for (int d = 0; d < 3; d++) {
        x[i][d] += dtv_level * v[i][d];
        if (last_drift) v[i][d] += predicted_kick[i][d];
      }
    });
  }
}

void FixMesoNVE::final_integrate_respa(int ilevel, int)
{
  if (ilevel == outer_level) {
    // the outermost forces have seen the prediction: take it back before their kick
    double **v = atom->v;
    each_atom([&](int i, double) {
      for (int d = 0; d < 3; d++) v[i][d] -= predicted_kick[i][d];
    });
  }
  kick(0.5 * step_respa[ilevel] * force->ftm2v);
}

void FixMesoNVE::grow_arrays(int nmax)
{
  memory->grow(v_half, nmax, 3, "meso/nve:v_half");
  memory->grow(predicted_kick, nmax, 3, "meso/nve:predicted_kick");
}

void FixMesoNVE::copy_arrays(int i, int j, int)
{
  for (int d = 0; d < 3; d++) {
    v_half[j][d] = v_half[i][d];
    predicted_kick[j][d] = predicted_kick[i][d];
  }
}

// An atom made between initial and final integration (fix deposit and fix pour insert in
// pre_exchange) has no half-step velocity of its own: its velocity as given is taken for it, so
// the final half kick treats it as fix nve does.
void FixMesoNVE::set_arrays(int i)
{
  for (int d = 0; d < 3; d++) {
    v_half[i][d] = atom->v[i][d];
    predicted_kick[i][d] = 0.0;
  }
}

// Atoms migrate between initial and final integration (in rRESPA, inside the innermost
// level): what the final step needs must travel along.
int FixMesoNVE::pack_exchange(int i, double *buf)
{
  for (int d = 0; d < 3; d++) {
    buf[d] = v_half[i][d];
    buf[3 + d] = predicted_kick[i][d];
  }
  return 6;
}

int FixMesoNVE::unpack_exchange(int nlocal, double *buf)
{
  for (int d = 0; d < 3; d++) {
    v_half[nlocal][d] = buf[d];
    predicted_kick[nlocal][d] = buf[3 + d];
  }
  return 6;
}

double FixMesoNVE::memory_usage()
{
  return 6.0 * sizeof(double) * atom->nmax;
}
