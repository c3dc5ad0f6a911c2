/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: bond_style meso/visco-elastic.
   The law lives in meso_law.h; this file applies it to LAMMPS's bond list,
   breaks bonds for good and keeps plastic rest lengths per bond (through the
   internal fix MESO_BOND_STATE).
------------------------------------------------------------------------- */

#include "bond_meso_visco_elastic.h"
#include "fix_meso_bond_state.h"
#include "meso_law.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "special.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using MesoLuciani::BondCoeff;

struct BondMesoViscoElastic::Coeffs {
  std::vector<BondCoeff> types;
};

static const char *const STYLE = "bond_style meso/visco-elastic";
static const char *const STATE_ID = "MESO_BOND_STATE";

BondMesoViscoElastic::BondMesoViscoElastic(LAMMPS *lmp) :
    Bond(lmp), k(nullptr), d0(nullptr), z(nullptr), coeffs(new Coeffs()), any_breakable(false),
    any_plastic(false), any_viscous(false), state(nullptr),
    setting(STYLE, MesoSettings::DTCHECK | MesoSettings::CROSSING), broken_at_special_build(0)
{
  writedata = 1;
  reinitflag = 1;
}

BondMesoViscoElastic::~BondMesoViscoElastic()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(k);
    memory->destroy(d0);
    memory->destroy(z);
  }
}

void BondMesoViscoElastic::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes;
  memory->create(setflag, n + 1, "bond:setflag");
  memory->create(k, n + 1, "bond:k");
  memory->create(d0, n + 1, "bond:d0");
  memory->create(z, n + 1, "bond:z");
  for (int i = 0; i <= n; i++) {
    setflag[i] = 0;
    k[i] = d0[i] = z[i] = 0.0;
  }
  coeffs->types.assign(n + 1, BondCoeff());
}

/* ----------------------------------------------------------------------
   bond_coeff N K D0 Z [break Dbreak] [plastic Dyield rate]
------------------------------------------------------------------------- */

void BondMesoViscoElastic::coeff(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "bond_coeff for meso/visco-elastic: missing the bond type");
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  std::vector<std::string> args(arg + 1, arg + narg);
  BondCoeff c;
  MesoLuciani::parse_bond_coeff(args, c, [&](const std::string &msg) {
    error->all(FLERR, "bond_coeff {} for meso/visco-elastic: {}", arg[0], msg);
  });
  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    coeffs->types[i] = c;
    k[i] = c.K;
    d0[i] = c.D0;
    z[i] = c.Z;
    setflag[i] = 1;
    count++;
  }
  if (count == 0)
    error->all(FLERR, "bond_coeff for meso/visco-elastic: bond type '{}' is not in 1-{}", arg[0],
               atom->nbondtypes);
  refresh_flags();
  // read_data reads Bond Coeffs before it knows how many bonds an atom holds
  if (atom->bond_per_atom > 0) find_or_create_state();
}

// What is in force for a type: fix adapt may have changed K, D0 or Z since bond_coeff.
BondCoeff BondMesoViscoElastic::coeff_in_force(int type) const
{
  BondCoeff c = coeffs->types[type];
  c.K = k[type];
  c.D0 = d0[type];
  c.Z = z[type];
  return c;
}

void BondMesoViscoElastic::refresh_flags()
{
  any_breakable = any_plastic = any_viscous = false;
  for (int i = 1; i <= atom->nbondtypes; i++) {
    any_breakable = any_breakable || coeffs->types[i].breakable();
    any_plastic = any_plastic || coeffs->types[i].plastic();
    any_viscous = any_viscous || z[i] != 0.0;
  }
}

// bond_style meso/visco-elastic [dtcheck POLICY [WARN ERROR]] [crossing off|resolved]: the
// time-step advice of the pair style, for the links.
void BondMesoViscoElastic::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    const int next = setting.parse(lmp, narg, arg, iarg);
    if (next == iarg)
      error->all(FLERR, "{}: unknown keyword '{}', expected dtcheck or crossing", STYLE, arg[iarg]);
    iarg = next;
  }
}

// The stiffest bond type, between the two lightest atoms, sets the critical time step.
// Made again when atoms arrive during a run (compute()).
void BondMesoViscoElastic::report_timestep()
{
  if (update->whichflag != 1) return;    // dynamics only (create_bonds, minimize also call init)
  const double mu = 0.5 * MesoTimestepCheck::smallest_mass(lmp, 1);
  double dt_critical = INFINITY;
  std::string origin;
  for (int i = 1; i <= atom->nbondtypes; i++) {
    if (!setflag[i]) continue;
    const BondCoeff c = coeff_in_force(i);
    const double dt_type = MesoLuciani::critical_timestep(c.K, c.Z, mu);
    if (dt_type < dt_critical) {
      dt_critical = dt_type;
      origin = fmt::format("bond type {}: K = {:.6g}, Z = {:.6g}, between two of the lightest "
                           "atoms, reduced mass {:.6g}",
                           i, c.K, c.Z, mu);
    }
  }
  setting.dtcheck.report(lmp, STYLE, dt_critical, origin,
                         std::isfinite(mu) ? "no stiffness or viscosity"
                                           : "no atoms yet to give a mass");
}

void BondMesoViscoElastic::init_style()
{
  // fix adapt changes k, d0 and z behind bond_coeff's back (and calls init through reinit):
  // the values in force pass the same check
  for (int i = 1; i <= atom->nbondtypes; i++)
    if (setflag[i])
      MesoLuciani::check_bond_coeff(coeff_in_force(i), [&](const std::string &msg) {
        error->all(FLERR, "{}: bond type {} (after fix adapt?): {}", STYLE, i, msg);
      });
  refresh_flags();
  report_timestep();
  if (any_viscous && !comm->ghost_velocity)
    error->all(FLERR,
               "{}: Z > 0 needs the velocities of ghost atoms; add 'comm_modify vel yes' to the "
               "input",
               STYLE);
  find_or_create_state();

  // Bonds that broke in an earlier run still exclude their atoms from the pair style through
  // the special list; rebuild it, as create_bonds does, so that they collide again.
  if (state->broken() > broken_at_special_build) {
    Special special(lmp);
    special.build();
    broken_at_special_build = state->broken();
  }
  state->set_breakable(any_breakable);
  // only for a run: create_bonds and others call init too
  if (any_breakable && force->special_lj[1] != 1.0 && update->whichflag > 0 && comm->me == 0)
    error->warning(FLERR,
                   "{}: bonds can break, and special_bonds lj scales the pair force between "
                   "their atoms by {} until the next run rebuilds the special list; "
                   "'special_bonds lj 1 1 1' keeps broken atoms colliding at once",
                   STYLE, force->special_lj[1]);
}

// The state fix exists from the first bond_coeff on (after read_restart or read_data: from the
// first run on), so that thermo can name f_MESO_BOND_STATE before the first run.
void BondMesoViscoElastic::find_or_create_state()
{
  int ifix = modify->find_fix(STATE_ID);
  // `state` is set only by this instance: if it was made and is gone now, it was unfixed
  if (ifix < 0 && state)
    error->all(FLERR,
               "{}: its internal fix {} was removed (unfix), and with it the plastic rest "
               "lengths and the count of broken bonds; it must stay while the bond style is in "
               "use (a new bond_style command starts afresh)",
               STYLE, STATE_ID);
  if (ifix < 0) {
    modify->add_fix(fmt::format("{} all {}", STATE_ID, STATE_ID));
    ifix = modify->find_fix(STATE_ID);
  }
  auto found = dynamic_cast<FixMesoBondState *>(modify->fix[ifix]);
  if (!found) error->all(FLERR, "{}: fix ID {} is taken by another fix", STYLE, STATE_ID);
  if (found != state) broken_at_special_build = found->broken();    // a restart built its own
  state = found;
}

int BondMesoViscoElastic::slot_of(int i, tagint partner) const
{
  for (int m = 0; m < atom->num_bond[i]; m++)
    if (atom->bond_atom[i][m] == partner) return m;
  return -1;
}

// The stored plastic rest length of the bond between local atom i and atom j (on i's slot for
// it), or nullptr when i does not hold that bond here.
double *BondMesoViscoElastic::rest_slot(int i, int j, int type)
{
  const int m = slot_of(i, atom->tag[j]);
  return m < 0 ? nullptr : &state->rest_length(i, m, double(atom->tag[j]), d0[type]);
}

void BondMesoViscoElastic::break_bond(int i1, int i2)
{
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_bond = force->newton_bond;
  int m = slot_of(i1, tag[i2]);
  if (m >= 0) state->remove_slot(i1, m);
  // With newton_bond off both atoms store the bond; a ghost's owner removes its own copy.
  if (!newton_bond && i2 < nlocal) {
    m = slot_of(i2, tag[i1]);
    if (m >= 0) state->remove_slot(i2, m);
  }
  // Count each bond once: with newton_bond off, on the rank that owns its lower-ID atom.
  const bool counts = newton_bond || (tag[i1] < tag[i2] ? i1 < nlocal : i2 < nlocal);
  state->bond_broke(counts);
}

/* ---------------------------------------------------------------------- */

void BondMesoViscoElastic::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!state) error->all(FLERR, "{}: compute() before init", STYLE);
  if (setting.dtcheck.atoms_changed(lmp)) report_timestep();

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;
  const int newton_bond = force->newton_bond;
  const int dimension = domain->dimension;
  // Creep happens once per step, not in the force evaluation of a run's setup.
  const bool creep = any_plastic && !update->setupflag;
  const double dt = update->dt;

  for (int n = 0; n < nbondlist; n++) {
    const int type = bondlist[n][2];
    if (type <= 0) continue;    // broken since the bond list was built
    const int i1 = bondlist[n][0];
    const int i2 = bondlist[n][1];
    const BondCoeff &c = coeffs->types[type];

    MesoLuciani::Contact contact;
    for (int d = 0; d < 3; d++) contact.del[d] = x[i1][d] - x[i2][d];
    contact.rsq = contact.del[0] * contact.del[0] + contact.del[1] * contact.del[1] +
        contact.del[2] * contact.del[2];
    // n = (x_i - x_j)/D, from the IDs for coincident atoms (as in the pair style)
    const double coincident = MesoLuciani::coincident_fraction * d0[type];
    MesoLuciani::contact_direction<MesoLuciani::DirectionForm::RECIPROCAL>(
        contact, coincident * coincident, MesoLuciani::atom_pair_fallback(tag, i1, i2, dimension));
    const double r = contact.r;
    // crossing resolved: a bond that reaches Dbreak within the step acts for the part of the
    // step before (its mean force over the swept lengths below Dbreak), then breaks
    const bool sweep_break = setting.crossing_resolved && c.breakable();
    if (r > c.Dbreak && !sweep_break) {
      break_bond(i1, i2);
      bondlist[n][2] = 0;
      continue;
    }
    const double rdot = MesoLuciani::approach_rate(contact, v[i1][0] - v[i2][0],
                                                   v[i1][1] - v[i2][1], v[i1][2] - v[i2][2]);

    double rest = d0[type];
    if (c.plastic()) {
      // with newton_bond off a local partner holds the same bond, and its copy moves too
      double *here = rest_slot(i1, i2, type);
      double *there = !newton_bond && i2 < nlocal ? rest_slot(i2, i1, type) : nullptr;
      if (here) rest = *here;
      if (creep) {
        const double next = MesoLuciani::crept_rest_length(rest, r, c.Dyield, c.rate, dt);
        if (here) *here = next;
        if (there) *there = next;
      }
    }

    double fmag = MesoLuciani::bond_force(k[type], rest, z[type], r, rdot);
    if (sweep_break) {
      const double h = 0.5 * std::fabs(rdot) * dt;
      if (r > c.Dbreak || (rdot > 0.0 && r + h > c.Dbreak)) {
        double a, b;
        const double w = MesoLuciani::swept_fraction(-INFINITY, c.Dbreak, r, h, a, b);
        // rdot <= 0 beyond Dbreak: the crossing was in an earlier step's sweep, so no force
        fmag = rdot > 0.0 && w > 0.0
            ? w * MesoLuciani::bond_force(k[type], rest, z[type], 0.5 * (a + b), rdot)
            : 0.0;
        break_bond(i1, i2);
        bondlist[n][2] = 0;
        if (fmag == 0.0) continue;
      }
    }
    const double fpair = -fmag * contact.scale;
    const double fx = fpair * contact.dir[0];
    const double fy = fpair * contact.dir[1];
    const double fz = fpair * contact.dir[2];
    if (newton_bond || i1 < nlocal) {
      f[i1][0] += fx;
      f[i1][1] += fy;
      f[i1][2] += fz;
    }
    if (newton_bond || i2 < nlocal) {
      f[i2][0] -= fx;
      f[i2][1] -= fy;
      f[i2][2] -= fz;
    }
    if (evflag) {
      const double ebond = eflag ? MesoLuciani::bond_energy(k[type], rest, r) : 0.0;
      // ev_tally wants f_i = del * fbond; for coincident atoms del is zero, and so is the virial
      const double fbond = r > 0.0 ? -fmag / r : 0.0;
      ev_tally(i1, i2, nlocal, newton_bond, ebond, fbond, contact.del[0], contact.del[1],
               contact.del[2]);
    }
  }
}

/* ----------------------------------------------------------------------
   The conservative part, at the bond's current (plastic) rest length.
------------------------------------------------------------------------- */

double BondMesoViscoElastic::single(int type, double rsq, int i, int j, double &fforce)
{
  const double r = std::sqrt(rsq);
  double rest = d0[type];
  if (coeffs->types[type].plastic() && state) {
    // the state lives on whichever of the two atoms stores the bond here
    double *stored = i < atom->nlocal ? rest_slot(i, j, type) : nullptr;
    if (!stored && j < atom->nlocal) stored = rest_slot(j, i, type);
    if (stored) rest = *stored;
  }
  fforce = r > 0.0 ? -k[type] * (r - rest) / r : 0.0;
  return MesoLuciani::bond_energy(k[type], rest, r);
}

double BondMesoViscoElastic::equilibrium_distance(int type)
{
  return d0[type];
}

void *BondMesoViscoElastic::extract(const char *name, int &dim)
{
  dim = 1;
  if (strcmp(name, "K") == 0) return (void *) k;
  if (strcmp(name, "D0") == 0) return (void *) d0;
  if (strcmp(name, "Z") == 0) return (void *) z;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

namespace {
constexpr int RECORD = 6;    // K D0 Z Dbreak Dyield rate
}

void BondMesoViscoElastic::write_restart(FILE *fp)
{
  std::vector<double> record;
  for (int i = 1; i <= atom->nbondtypes; i++) {
    const BondCoeff c = coeff_in_force(i);
    record.insert(record.end(), {c.K, c.D0, c.Z, c.Dbreak, c.Dyield, c.rate});
  }
  fwrite(record.data(), sizeof(double), record.size(), fp);
  setting.write_restart(fp);
}

void BondMesoViscoElastic::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  std::vector<double> record(size_t(RECORD) * n);
  if (comm->me == 0)
    utils::sfread(FLERR, record.data(), sizeof(double), record.size(), fp, nullptr, error);
  MPI_Bcast(record.data(), int(record.size()), MPI_DOUBLE, 0, world);
  for (int i = 1; i <= n; i++) {
    const double *q = &record[size_t(RECORD) * (i - 1)];
    BondCoeff &c = coeffs->types[i];
    c.K = k[i] = q[0];
    c.D0 = d0[i] = q[1];
    c.Z = z[i] = q[2];
    c.Dbreak = q[3];
    c.Dyield = q[4];
    c.rate = q[5];
    setflag[i] = 1;
  }
  setting.read_restart(lmp, fp, MesoSettings::BOND_BEFORE_VERSIONS);
  if (comm->me == 0)
    utils::logmesg(lmp, "{}: settings from the restart file: {}\n", STYLE, setting.describe());
  refresh_flags();
  // The state fix is made in init_style: made now, it would miss its restart data, which
  // LAMMPS reads after the force fields.
}

void BondMesoViscoElastic::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++)
    fprintf(fp, "%d %s\n", i, MesoLuciani::format_bond_coeff(coeff_in_force(i)).c_str());
}
