/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: time-step advice.  The critical step itself is computed in
   meso_law.h (critical_timestep); this applies the user's policy to it.
------------------------------------------------------------------------- */

#include "meso_timestep_check.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include "meso_law.h"

#include <cmath>
#include <limits>

using namespace LAMMPS_NS;

// dt_c is the limit of one two-body contact.  A gas collides again and again, sometimes three
// atoms at once, and its energy runs away at shorter steps: from this fraction of dt_c, as
// measured by bench/accuracy/gas_stability.py (doc/accuracy.md) and asserted by
// test_stability.py.  The advice says so above it.
static const double GAS_LIMIT = 0.6;

static std::string repeated_collisions()
{
  return fmt::format("one contact is stable up to 1 dt_c, but an undamped gas of repeated "
                     "collisions was measured to gain energy without bound from {:g} dt_c",
                     GAS_LIMIT);
}

void MesoTimestepCheck::report(LAMMPS *lmp, const char *style, double dt_critical,
                               const std::string &origin, const std::string &unlimited, Limit limit)
{
  const char *const what = limit == NETWORK ? "the contact network's critical time step"
                                            : "critical velocity-Verlet time step";
  Reported &last = reported[limit];
  if (policy == NO || lmp->update->whichflag != 1) return;    // dynamics only
  checked_natoms = double(lmp->atom->natoms);
  const double dt = lmp->update->dt;
  const bool limited = std::isfinite(dt_critical);
  const double fraction = limited ? dt / dt_critical : 0.0;
  const int level = fraction > error_fraction ? 2 : fraction > warn_fraction ? 1 : 0;
  // Said again only when it is news: another dt, another verdict, or a limit that moved by
  // more than 10% (a fix adapt ramp would otherwise repeat it every step).
  const bool same_limit = limited ? std::isfinite(last.critical) &&
          std::fabs(dt_critical - last.critical) <= 0.1 * last.critical
                                  : !std::isfinite(last.critical);
  if (dt == last.dt && level == last.level && same_limit) return;
  last.dt = dt;
  last.critical = dt_critical;
  last.level = level;
  const bool me0 = lmp->comm->me == 0;
  const std::string when =
      lmp->update->setupflag ? "" : fmt::format(" (step {})", lmp->update->ntimestep);
  if (!limited) {
    if (me0) utils::logmesg(lmp, "{}{}: {}, no time-step limit\n", style, when, unlimited);
    return;
  }
  if (me0)
    utils::logmesg(lmp, "{}{}: {} dt_c = {:.6g} ({}); dt = {:.6g} is {:.3g} dt_c.\n", style, when,
                   what, dt_critical, origin, dt, fraction);
  // What is known above the error threshold: one contact is unstable above 1 dt_c; the fastest
  // mode of the network's contacts grows above its dt_c for as long as those contacts last.
  const std::string unstable = limit == NETWORK
      ? "the fastest mode of the contacts in force now grows at this step while they last"
      : repeated_collisions();
  if (level == 2) {
    if (policy == ERROR)
      lmp->error->all(FLERR,
                      "{}{}: dt = {:.6g} is {:.3g} dt_c, above the error threshold {} "
                      "(dtcheck error): the run would be unstable; use dt <= {:.6g}",
                      style, when, dt, fraction, error_fraction, warn_fraction * dt_critical);
    if (me0)
      lmp->error->warning(FLERR,
                          "{}{}: dt = {:.6g} is {:.3g} dt_c, above {}: the run is likely "
                          "unstable ({}); use dt <= {:.6g}",
                          style, when, dt, fraction, error_fraction, unstable,
                          warn_fraction * dt_critical);
  } else if (level == 1 && me0) {
    lmp->error->warning(
        FLERR, "{}{}: dt = {:.6g} is {:.3g} dt_c, above the warn threshold {}{}", style, when, dt,
        fraction, warn_fraction,
        limit == TWO_BODY && fraction >= GAS_LIMIT ? " (" + repeated_collisions() + ")" : "");
  }
}

void MesoTimestepCheck::warn_about_energy(LAMMPS *lmp, const char *style, const std::string &what,
                                          const MesoLuciani::PairLaw &law)
{
  if (lmp->comm->me != 0) return;
  double K, lo, hi, at;
  if (MesoLuciani::softest(law, K, lo, hi))
    lmp->error->warning(FLERR,
                        "{}: {} has a net stiffness K = {:.6g} for {:.6g} <= D < {:.6g}: there two "
                        "atoms accelerate apart or together instead of oscillating, and the "
                        "time-step advice, made from the positive stiffness, does not cover it",
                        style, what, K, lo, hi);
  const double jump = MesoLuciani::largest_force_jump(law, at);
  if (jump > 0.0)
    lmp->error->warning(FLERR,
                        "{}: {}: the force jumps by {:.6g} at D = {:.6g}: each crossing there "
                        "changes the energy by up to {:.6g} |dD/dt| dt, so the energy is kept "
                        "only to first order in dt",
                        style, what, jump, at, jump);
}

bool MesoTimestepCheck::atoms_changed(LAMMPS *lmp)
{
  // natoms and the reneighbouring step are the same on every rank, so all ranks answer alike
  // and the advice that follows may use collectives.
  return policy != NO && lmp->update->whichflag == 1 && lmp->neighbor->ago == 0 &&
      double(lmp->atom->natoms) != checked_natoms;
}

int MesoTimestepCheck::moving_groupbits(LAMMPS *lmp)
{
  int bits = 0;
  bool integrated = false;
  Modify *modify = lmp->modify;
  for (int f = 0; f < modify->nfix; f++) {
    const Fix *fix = modify->fix[f];
    if (!fix->time_integrate) continue;
    integrated = true;
    if (!utils::strmatch(fix->style, "^move")) bits |= fix->groupbit;
  }
  return integrated ? bits : ~0;
}

std::vector<double> MesoTimestepCheck::smallest_mass_per_type(LAMMPS *lmp, int groupbit)
{
  Atom *atom = lmp->atom;
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, std::numeric_limits<double>::infinity());
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int t = atom->type[i];
    local[t] = std::min(local[t], atom->rmass_flag ? atom->rmass[i] : atom->mass[t]);
  }
  std::vector<double> global(local);
  MPI_Allreduce(local.data(), global.data(), ntypes + 1, MPI_DOUBLE, MPI_MIN, lmp->world);
  return global;
}

double MesoTimestepCheck::smallest_mass(LAMMPS *lmp, int groupbit)
{
  Atom *atom = lmp->atom;
  double local = std::numeric_limits<double>::infinity();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    local = std::min(local, m);
  }
  double global = local;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MIN, lmp->world);
  return global;
}

bool MesoTimestepCheck::network_due(LAMMPS *lmp) const
{
  const Update *update = lmp->update;
  return policy != NO && update->whichflag == 1 &&
      (update->setupflag || (every > 0 && update->ntimestep % every == 0));
}
