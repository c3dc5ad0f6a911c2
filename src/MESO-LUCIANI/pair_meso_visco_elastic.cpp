/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: pair_style meso/visco-elastic.
   The force law itself lives in meso_law.h; this file applies it to the
   pairs of a LAMMPS half neighbour list.
------------------------------------------------------------------------- */

#include "pair_meso_visco_elastic.h"
#include "meso_lammps_compat.h"
#include "meso_law.h"
#include "pair_meso_visco_elastic_kernel.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using MesoLuciani::ALL_EFFECTS;
using MesoLuciani::CROSSING;
using MesoLuciani::ELASTIC;
using MesoLuciani::PackedPair;
using MesoLuciani::PairLaw;
using MesoLuciani::PIECEWISE;
using MesoLuciani::SIZED;
using MesoLuciani::VISCOUS;

struct PairMesoViscoElastic::Laws {
  std::vector<PairLaw> coeff_law;     // as pair_coeff said (i <= j; mirrored)
  std::vector<PairLaw> active_law;    // in force after mixing and fix adapt
  MesoLuciani::PackedTable table;     // built from active_law
  std::vector<PairLaw> warned_law;    // the laws warn_about_energy() last looked at
  // K De Z Dv last given to each mixed pair (NaN: none yet).  Values that differ from them were
  // set by someone else (fix adapt): from then on the pair is held at the values it is given
  // and no longer mixed, until a pair_coeff of either of its types.  A held pair cannot be told
  // apart from a mixed one by its values alone (fix adapt may give the same value again), so
  // the flag is kept, and restart and data files carry the pair.
  std::vector<double> mixed_given;
  std::vector<char> held;
  // The lightest atom of each type now in the box, and of those of it that forces move
  // (infinite for none), remade when atoms come or go, not at every fix adapt change.
  std::vector<double> lightest_present, lightest_moving;
};

static const char *const STYLE = "pair_style meso/visco-elastic";

// The model this style computes: LAMMPS's citation notice (and -cite FILE) names it for every
// run that uses the style.
static const char cite_meso_luciani[] =
    "pair_style meso/visco-elastic (the MESO-LUCIANI package): the mesoscopic model of "
    "Luciani (2000)\n\n"
    "@inproceedings{Luciani2000,\n"
    " author = {Luciani, Annie},\n"
    " title = {From granular avalanches to fluid turbulences through oozing pastes:\n"
    "    a mesoscopic physically-based particle model},\n"
    " booktitle = {Proceedings of Graphicon 2000},\n"
    " year = {2000}\n"
    "}\n\n";

PairMesoViscoElastic::PairMesoViscoElastic(LAMMPS *lmp) :
    Pair(lmp), laws(new Laws()), table_stale(true),
    setting(STYLE,
            MesoSettings::DTCHECK | MesoSettings::EVERY | MesoSettings::CROSSING |
                MesoSettings::KERNEL | MesoSettings::SIZE),
    K(nullptr), Z(nullptr), De(nullptr), Dv(nullptr), effects(ALL_EFFECTS), crossing_margin(0.0),
    crossing_warned(false)
{
  if (lmp->citeme) lmp->citeme->add(cite_meso_luciani);
  // the contact network's Lanczos vectors (advise_network): stiffness and damping, 3 each
  comm_forward = comm_reverse = 6;
  writedata = 1;
  reinitflag = 1;
  single_enable = 1;
  restartinfo = 1;
}

PairMesoViscoElastic::~PairMesoViscoElastic()
{
  memory->destroy(network);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(K);
    memory->destroy(Z);
    memory->destroy(De);
    memory->destroy(Dv);
  }
}

void PairMesoViscoElastic::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(K, n + 1, n + 1, "pair:K");
  memory->create(Z, n + 1, n + 1, "pair:Z");
  memory->create(De, n + 1, n + 1, "pair:De");
  memory->create(Dv, n + 1, n + 1, "pair:Dv");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      cutsq[i][j] = 0.0;
      K[i][j] = Z[i][j] = De[i][j] = Dv[i][j] = 0.0;
    }
  laws->coeff_law.assign(size_t(n + 1) * (n + 1), PairLaw());
  laws->active_law.assign(size_t(n + 1) * (n + 1), PairLaw());
  laws->mixed_given.assign(4 * size_t(n + 1) * (n + 1), std::numeric_limits<double>::quiet_NaN());
  laws->held.assign(size_t(n + 1) * (n + 1), 0);
  table_stale = true;
}

bool PairMesoViscoElastic::held_mixed(int i, int j) const
{
  if (i > j) std::swap(i, j);
  return !setflag[i][j] && laws->held[index(i, j)];
}

// Mixed pair i j takes the four-parameter law `law` and holds it, as fix adapt had left it
// (current_law() then reads it from K, De, Z, Dv).
void PairMesoViscoElastic::hold_mixed(int i, int j, const PairLaw &law)
{
  K[i][j] = law.K;
  De[i][j] = law.De;
  Z[i][j] = law.Z;
  Dv[i][j] = law.Dv;
  laws->held[index(i, j)] = 1;
  table_stale = true;
}

size_t PairMesoViscoElastic::index(int i, int j) const
{
  return size_t(i) * (atom->ntypes + 1) + j;
}

void PairMesoViscoElastic::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    const int next = setting.parse(lmp, narg, arg, iarg);
    if (next == iarg)
      error->all(FLERR, "{}: unknown keyword '{}' (settings are {}; coefficients go in pair_coeff)",
                 STYLE, arg[iarg], setting.accepted_keywords());
    iarg = next;
  }
  table_stale = true;
}

/* ----------------------------------------------------------------------
   pair_coeff I J K De Z Dv
   pair_coeff I J elastic K D0 Dlo Dhi [elastic ...] [viscous Z Dlo Dhi ...]
------------------------------------------------------------------------- */

void PairMesoViscoElastic::coeff(int narg, char **arg)
{
  if (narg < 3)
    error->all(FLERR,
               "pair_coeff for meso/visco-elastic: expected 'I J K De Z Dv' or "
               "'I J elastic ...', got {} arguments",
               narg);
  if (!allocated) allocate();

  const int ntypes = atom->ntypes;
  for (int a = 0; a < 2; a++) {
    const std::string word = arg[a];
    if (word.find('*') == std::string::npos) {
      char *end = nullptr;
      const long t = std::strtol(arg[a], &end, 10);
      if (*end != '\0' || t < 1 || t > ntypes)
        error->all(FLERR, "pair_coeff for meso/visco-elastic: atom type '{}' is not in 1-{}", word,
                   ntypes);
    }
  }
  // "2*1" names no type; LAMMPS's own bounds check would only say "out of bounds (1-N)"
  for (int a = 0; a < 2; a++) {
    const std::string range = arg[a];
    const size_t star = range.find('*');
    if (star == std::string::npos || star == 0 || star + 1 == range.size()) continue;
    double lo, hi;
    if (MesoLuciani::parse_number(range.substr(0, star), lo) &&
        MesoLuciani::parse_number(range.substr(star + 1), hi) && lo > hi)
      error->all(FLERR,
                 "pair_coeff {} {} meso/visco-elastic: the type range '{}' is empty (its "
                 "lower bound is above its upper bound)",
                 arg[0], arg[1], range);
  }
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, ntypes, jlo, jhi, error);

  std::vector<std::string> words(arg + 2, arg + narg);
  PairLaw law;
  MesoLuciani::parse_law(words, law, [&](const std::string &msg) {
    error->all(FLERR, "pair_coeff {} {} meso/visco-elastic: {}", arg[0], arg[1], msg);
  });

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      store_coeff(i, j, law);
      count++;
    }
  if (count == 0) error->all(FLERR, "pair_coeff for meso/visco-elastic: no type pair in range");
}

void PairMesoViscoElastic::store_coeff(int i, int j, const PairLaw &law)
{
  laws->coeff_law[index(i, j)] = law;
  laws->coeff_law[index(j, i)] = law;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  K[i][j] = law.four_parameter ? law.K : nan;
  De[i][j] = law.four_parameter ? law.De : nan;
  Z[i][j] = law.four_parameter ? law.Z : nan;
  Dv[i][j] = law.four_parameter ? law.Dv : nan;
  setflag[i][j] = 1;
  // A new law for a type mixes its pairs again, fix adapt's held values included.
  for (int k = 1; k <= atom->ntypes; k++) {
    if (i != j && k != j) continue;
    const size_t at = index(std::min(i, k), std::max(i, k));
    laws->held[at] = 0;
    for (int v = 0; v < 4; v++)
      laws->mixed_given[4 * at + v] = std::numeric_limits<double>::quiet_NaN();
  }
  table_stale = true;
}

// The law in force for I <= J, from the four-parameter arrays that fix adapt may have
// changed, from the stored pieces, or by mixing the I,I and J,J laws in force.
PairLaw PairMesoViscoElastic::current_law(int i, int j)
{
  if (i > j) std::swap(i, j);
  // The four-parameter values of pair i j as they stand, checked as pair_coeff checks them.
  auto four_parameter_in_force = [&](const char *what) {
    MesoLuciani::check_four_parameter(
        K[i][j], De[i][j], Z[i][j], Dv[i][j], [&](const std::string &msg) {
          error->all(FLERR, "{}: {} {} {} (after fix adapt?): {}", STYLE, what, i, j, msg);
        });
    return MesoLuciani::four_parameter_law(K[i][j], De[i][j], Z[i][j], Dv[i][j]);
  };
  if (setflag[i][j]) {
    const PairLaw &said = laws->coeff_law[index(i, j)];
    if (!said.four_parameter) {
      if (!std::isnan(K[i][j]) || !std::isnan(Z[i][j]) || !std::isnan(De[i][j]) ||
          !std::isnan(Dv[i][j]))
        error->all(FLERR,
                   "{}: fix adapt can ramp K, Z, De, Dv only of four-parameter pairs; "
                   "pair {} {} uses the piecewise form",
                   STYLE, i, j);
      return said;
    }
    return four_parameter_in_force("pair");
  }
  // A mixed pair whose values fix adapt changed since they were mixed holds what it is given.
  double *given = &laws->mixed_given[4 * index(i, j)];
  double *now[4] = {&K[i][j], &De[i][j], &Z[i][j], &Dv[i][j]};
  auto remember = [&]() {
    for (int v = 0; v < 4; v++) given[v] = *now[v];
  };
  char &held = laws->held[index(i, j)];
  if (!std::isnan(given[0]) &&
      (*now[0] != given[0] || *now[1] != given[1] || *now[2] != given[2] || *now[3] != given[3]))
    held = 1;
  if (held) {
    const PairLaw adapted = four_parameter_in_force("mixed pair (changed by fix adapt)");
    remember();
    return adapted;
  }
  PairLaw mixed;
  if (!MesoLuciani::mix(current_law(i, i), current_law(j, j), mixed))
    error->all(FLERR,
               "{}: pair_coeff {} {} is not set and cannot be mixed, because {} uses the "
               "piecewise form; set it with pair_coeff {} {}",
               STYLE, i, j,
               laws->coeff_law[index(i, i)].four_parameter ? fmt::format("{} {}", j, j)
                                                           : fmt::format("{} {}", i, i),
               i, j);
  K[i][j] = mixed.K;
  De[i][j] = mixed.De;
  Z[i][j] = mixed.Z;
  Dv[i][j] = mixed.Dv;
  remember();
  return mixed;
}

void PairMesoViscoElastic::init_style()
{
  if (!atom->tag_enable)
    error->all(FLERR, "{} needs atom IDs (atom_modify id yes) to treat coincident atoms", STYLE);
  if (setting.size_by_radius && !atom->radius_flag)
    error->all(FLERR,
               "{}: 'size radius' needs per-atom radii (atom_style sphere, or hybrid with "
               "sphere); with this atom style use 'size type' and a type per size",
               STYLE);
  MesoCompat::request_half_list(neighbor, this, instance_me);
  if (setting.size_by_radius) find_largest_radii();
  zero_radius_warned = false;
  sizes_checked_natoms = -1.0;
  crossing_margin = 0.5 * neighbor->skin;
  crossing_warned = false;
  neighbor_warned = false;
  table_stale = true;
  check_data_lines();
}

// read_data reads lines of at most this many characters (LAMMPS's MAXLINE, 256, less the
// newline and the terminating zero) and cuts longer ones without a word.
static const size_t READ_DATA_LINE = 254;

// write_data writes the laws in force; a piecewise law can take more than a read_data line
// holds.  Then write_data leaves the pair coefficients out (writedata = 0) and says so: a
// restart file keeps every law exactly, whatever its length.
void PairMesoViscoElastic::check_data_lines()
{
  std::string too_long;
  for (int i = 1; i <= atom->ntypes && too_long.empty(); i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (!setflag[i][j]) continue;    // mixed pairs are four-parameter: short lines
      const std::string line =
          fmt::format("{} {} {}", i, j, MesoLuciani::format_law(current_law(i, j)));
      if (line.size() > READ_DATA_LINE) {
        too_long = fmt::format("{} {} ({} characters)", i, j, line.size());
        break;
      }
    }
  const int fits = too_long.empty() ? 1 : 0;
  if (!fits && writedata && comm->me == 0)
    error->warning(FLERR,
                   "{}: the law of pair {} is longer than a read_data line ({} characters): "
                   "write_data leaves the pair coefficients out; give them with pair_coeff "
                   "after read_data, or use write_restart, which keeps them exactly",
                   STYLE, too_long, READ_DATA_LINE);
  writedata = fits;
}

double PairMesoViscoElastic::init_one(int i, int j)
{
  const PairLaw law = current_law(i, j);
  laws->active_law[index(i, j)] = law;
  laws->active_law[index(j, i)] = law;
  K[j][i] = K[i][j];
  Z[j][i] = Z[i][j];
  De[j][i] = De[i][j];
  Dv[j][i] = Dv[i][j];
  table_stale = true;
  // A pair that exerts no force is left out of the neighbour lists altogether; with
  // "crossing resolved" a pair is seen a margin beyond its last threshold (swept_force).
  // Under "size radius" the thresholds are ratios of the largest contact distance the pair
  // can have.
  if (!law.interacts()) return 0.0;
  const double scale = setting.size_by_radius ? largest_radius[i] + largest_radius[j] : 1.0;
  return law.cutoff() * scale + (setting.crossing_resolved ? crossing_margin : 0.0);
}

double PairMesoViscoElastic::threshold_scale(int i, int j) const
{
  return setting.size_by_radius ? atom->radius[i] + atom->radius[j] : 1.0;
}

// As LAMMPS's granular pair styles do: the atoms there now, and the largest radius fix pour
// and fix deposit will insert of each type (their extract("radius")).
void PairMesoViscoElastic::find_largest_radii()
{
  const int n = atom->ntypes;
  std::vector<double> local(n + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  for (int f = 0; f < modify->nfix; f++) {
    const std::string style = modify->fix[f]->style;
    if (style.compare(0, 4, "pour") != 0 && style.compare(0, 7, "deposit") != 0) continue;
    for (int t = 1; t <= n; t++) {
      int itype = t;
      const double *inserted = (const double *) modify->fix[f]->extract("radius", itype);
      if (inserted) local[t] = std::max(local[t], *inserted);
    }
  }
  largest_radius.assign(n + 1, 0.0);
  MPI_Allreduce(local.data(), largest_radius.data(), n + 1, MPI_DOUBLE, MPI_MAX, world);
}

// An atom larger than its type's largest radius at init would have neighbours beyond the
// lists' reach: its contacts would be missed without a word.  Looked at when the lists are
// rebuilt (atoms inserted by other fixes, set diameter between runs is caught at init).
void PairMesoViscoElastic::check_radii()
{
  struct {
    double excess;
    int type;
  } local = {0.0, 1}, global;
  double pointlike = 0.0;    // atoms of radius 0: two of them never touch
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->radius[i] > 0.0)) pointlike += 1.0;
    const double excess = atom->radius[i] - largest_radius[atom->type[i]];
    if (excess > local.excess) {
      local.excess = excess;
      local.type = atom->type[i];
    }
  }
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (!zero_radius_warned) {
    double pointlike_total = 0.0;
    MPI_Allreduce(&pointlike, &pointlike_total, 1, MPI_DOUBLE, MPI_SUM, world);
    if (pointlike_total > 0.0 && comm->me == 0)
      error->warning(FLERR,
                     "{}: size radius: {:.0f} atoms have radius 0, so their thresholds are "
                     "ratios of a contact distance R_i + R_j that is 0 between two of them: such "
                     "pairs exert no force at all.  Give every atom a radius (set ... diameter), "
                     "or use 'size type'",
                     STYLE, pointlike_total);
    zero_radius_warned = true;
  }
  const double known = largest_radius[global.type];
  if (global.excess > 1.0e-12 * std::max(1.0, known))
    error->all(FLERR,
               "{}: size radius: an atom of type {} has radius {:.6g}, larger than the {:.6g} "
               "the neighbour lists were built for (the largest of its type at the run's "
               "start, or of fix pour/deposit); contacts would be missed.  Start the run with "
               "the largest grain present, or insert them with fix pour or fix deposit",
               STYLE, global.type, known + global.excess, known);
}

// Under "size type" a law's distances are the same for every atom of a pair of types, so
// grains of one type with different radii (fix pour ... diam range, set ... diameter) touch at
// the same distance whatever their sizes.  Said once, when such atoms are first there.
void PairMesoViscoElastic::check_sizes_ignored()
{
  sizes_checked_natoms = double(atom->natoms);    // the same on every rank
  const int n = atom->ntypes;
  std::vector<double> local(2 * (n + 1), -INFINITY), global(2 * (n + 1));
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->type[i];
    local[2 * t] = std::max(local[2 * t], atom->radius[i]);
    local[2 * t + 1] = std::max(local[2 * t + 1], -atom->radius[i]);    // the smallest, negated
  }
  MPI_Allreduce(local.data(), global.data(), 2 * (n + 1), MPI_DOUBLE, MPI_MAX, world);
  for (int t = 1; t <= n; t++) {
    const double largest = global[2 * t], smallest = -global[2 * t + 1];
    if (!(largest > smallest * (1.0 + 1.0e-9))) continue;
    sizes_warned = true;
    if (comm->me == 0)
      error->warning(FLERR,
                     "{}: atoms of type {} have radii from {:.6g} to {:.6g}, but under 'size "
                     "type' (the default) the thresholds are distances, the same for every "
                     "size: their radii do not enter the contacts.  Use 'pair_style "
                     "meso/visco-elastic size radius' to make the thresholds ratios of "
                     "R_i + R_j, or a type per size",
                     STYLE, t, smallest, largest);
    return;
  }
}

// fix adapt calls this each time it changes K, Z, De or Dv.  The cutoffs follow the new
// thresholds, but the neighbour lists were sized for the cutoffs at the start of the run.
void PairMesoViscoElastic::reinit()
{
  Pair::reinit();
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      const PairLaw &law = laws->active_law[index(i, j)];
      const double scale = setting.size_by_radius ? largest_radius[i] + largest_radius[j] : 1.0;
      const double cut = law.interacts() ? law.cutoff() * scale : 0.0;
      if (cut * cut > cutsq[i][j] * (1.0 + 1.0e-12))
        error->all(FLERR,
                   "{}: fix adapt raised the cutoff of pair {} {} to {} beyond the {} the "
                   "neighbour lists were built for; start the run with the largest "
                   "thresholds",
                   STYLE, i, j, cut, std::sqrt(cutsq[i][j]));
    }
  refresh_table();
  advise_timestep(false);
}

void PairMesoViscoElastic::setup()
{
  advise_timestep(true);
}

// The stiffest type pair sets the critical time step (meso_law.h derives it for velocity
// Verlet).  A pair's reduced mass is that of the lightest atoms of its two types now in the box
// that forces move: a type whose atoms no integrator moves (a frozen wall, or one turned by fix
// move) counts as infinitely heavy, so a grain against it has its own mass; a pair of two such
// types, a type with no atoms yet and a pair that neigh_modify exclude removes set no limit.
// So the advice is made again whenever atoms arrive (compute()) or fix adapt changes a
// coefficient (reinit()), which changes no mass: then the masses found last are used.
void PairMesoViscoElastic::advise_timestep(bool masses_changed)
{
  const int n = atom->ntypes;
  std::vector<double> &present = laws->lightest_present, &moving = laws->lightest_moving;
  if (masses_changed || moving.size() != size_t(n + 1)) {
    present = MesoTimestepCheck::smallest_mass_per_type(lmp, 1);
    moving =
        MesoTimestepCheck::smallest_mass_per_type(lmp, MesoTimestepCheck::moving_groupbits(lmp));
  }
  const char *const masses = atom->rmass_flag ? "lightest per-atom masses" : "per-type masses";
  double dt_critical = INFINITY;
  std::string origin;
  bool any_stiffness = false, any_present = false;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      const PairLaw &law = laws->active_law[index(i, j)];
      double k, z;
      MesoLuciani::stiffest(law, k, z);
      any_stiffness = any_stiffness || k > 0.0 || z > 0.0;
      warn_about_energy(i, j, law);
      if (!std::isfinite(present[i]) || !std::isfinite(present[j])) continue;    // no atoms yet
      any_present = true;
      if (excluded_types(i, j)) continue;
      const double mi = moving[i], mj = moving[j];
      if (!std::isfinite(mi) && !std::isfinite(mj)) continue;    // neither moves
      const double mu = !std::isfinite(mi) ? mj
          : !std::isfinite(mj)             ? mi
                                           : MesoLuciani::reduced_mass(mi, mj);
      const double dt_pair = MesoLuciani::critical_timestep(k, z, mu);
      if (dt_pair < dt_critical) {
        dt_critical = dt_pair;
        if (std::isfinite(mi) && std::isfinite(mj))
          origin = fmt::format("types {} {}: K = {:.6g}, Z = {:.6g}, {} {:.6g} and {:.6g}, "
                               "reduced mass {:.6g}",
                               i, j, k, z, masses, mi, mj, mu);
        else
          origin = fmt::format("types {} {}: K = {:.6g}, Z = {:.6g}, mass {:.6g} against type {}, "
                               "which no integrator moves",
                               i, j, k, z, mu, std::isfinite(mi) ? j : i);
      }
    }
  setting.dtcheck.report(lmp, STYLE, dt_critical, origin,
                         !any_stiffness ? "no stiffness or viscosity"
                             : !any_present
                             ? "no atoms yet to give a mass"
                             : "no interacting pair of types with an atom that moves");
  laws->warned_law = laws->active_law;
}

// Whether "neigh_modify exclude type" removes every pair of types i and j from the lists.
bool PairMesoViscoElastic::excluded_types(int i, int j) const
{
  for (int e = 0; e < neighbor->nex_type; e++)
    if ((neighbor->ex1_type[e] == i && neighbor->ex2_type[e] == j) ||
        (neighbor->ex1_type[e] == j && neighbor->ex2_type[e] == i))
      return true;
  return false;
}

/* ----------------------------------------------------------------------
   The contact network's limit (meso_law.h, network_timestep): the largest
   eigenvalues of the mass-scaled stiffness and damping matrices of the
   contacts in force now, by Lanczos iterations that run side by side, one
   pass over the neighbour list each, with the vectors' ghost values sent
   forward and, with newton on, their images summed back.  Made in the force
   evaluation of a run's setup, and every N steps with "dtcheck ... every N".
------------------------------------------------------------------------- */

// Columns of `network`: the Lanczos vector q and its image w (3 per problem, stiffness then
// damping, on owned and ghost atoms), the previous q (owned atoms), and 1/sqrt(m), 0 for an
// atom that does not move.
enum NetworkColumn { NET_Q = 0, NET_W = 6, NET_PREVIOUS = 12, NET_SCALE = 18, NET_COLUMNS = 19 };
static const int LANCZOS_STEPS = 200;

void PairMesoViscoElastic::advise_network()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  memory->create(network, std::max(atom->nmax, 1), NET_COLUMNS, "meso/visco-elastic:network");
  const int moving = MesoTimestepCheck::moving_groupbits(lmp);
  const int *type = atom->type;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int dims = domain->dimension;
  double started[2] = {0.0, 0.0};    // |q|^2 of each problem's start
  for (int i = 0; i < nall; i++) {
    double *row = network[i];
    for (int v = 0; v < NET_COLUMNS; v++) row[v] = 0.0;
    if (!(mask[i] & moving)) continue;
    row[NET_SCALE] = 1.0 / std::sqrt(atom->rmass_flag ? atom->rmass[i] : atom->mass[type[i]]);
    if (i >= nlocal) continue;
    // the start: the same for an atom whatever its rank (a hash of its ID), no special direction
    for (int a = 0; a < dims; a++) {
      const uint64_t h = MesoLuciani::mix_bits(uint64_t(tag[i]) * 8 + uint64_t(a));
      const double value = 2.0 * double(h >> 11) * (1.0 / 9007199254740992.0) - 1.0;
      row[NET_Q + a] = row[NET_Q + 3 + a] = value;
      started[0] += value * value;
    }
  }
  started[1] = started[0];
  MesoLuciani::LanczosEstimate estimate[2];
  bool running[2] = {true, true};
  double norm[2];
  MPI_Allreduce(started, norm, 2, MPI_DOUBLE, MPI_SUM, world);
  for (int p = 0; p < 2; p++) {
    running[p] = norm[p] > 0.0;
    norm[p] = running[p] ? 1.0 / std::sqrt(norm[p]) : 0.0;
  }
  for (int i = 0; i < nlocal; i++)
    for (int v = 0; v < 6; v++) network[i][NET_Q + v] *= norm[v / 3];

  double contacts = 0.0;    // elastic contacts of moving atoms, counted in the first pass
  int steps = 0;
  const HostList pairs = host_list();
  while ((running[0] || running[1]) && steps < LANCZOS_STEPS) {
    network_forward_comm();
    apply_network(pairs, steps == 0 ? &contacts : nullptr);
    double sums[2] = {0.0, 0.0}, alpha[2];
    for (int i = 0; i < nlocal; i++)
      for (int v = 0; v < 6; v++) {
        network[i][NET_W + v] *= network[i][NET_SCALE];
        sums[v / 3] += network[i][NET_Q + v] * network[i][NET_W + v];
      }
    MPI_Allreduce(sums, alpha, 2, MPI_DOUBLE, MPI_SUM, world);
    const double previous_beta[2] = {estimate[0].beta.empty() ? 0.0 : estimate[0].beta.back(),
                                     estimate[1].beta.empty() ? 0.0 : estimate[1].beta.back()};
    sums[0] = sums[1] = 0.0;
    for (int i = 0; i < nlocal; i++)
      for (int v = 0; v < 6; v++) {
        double *row = network[i];
        row[NET_W + v] -=
            alpha[v / 3] * row[NET_Q + v] + previous_beta[v / 3] * row[NET_PREVIOUS + v];
        sums[v / 3] += row[NET_W + v] * row[NET_W + v];
      }
    double beta[2];
    MPI_Allreduce(sums, beta, 2, MPI_DOUBLE, MPI_SUM, world);
    for (int p = 0; p < 2; p++) {
      beta[p] = std::sqrt(beta[p]);
      if (running[p]) running[p] = estimate[p].add(alpha[p], beta[p]);
      const double inverse = running[p] ? 1.0 / beta[p] : 0.0;
      for (int i = 0; i < nlocal; i++)
        for (int a = 0; a < 3; a++) {
          double *row = network[i];
          const int v = 3 * p + a;
          row[NET_PREVIOUS + v] = row[NET_Q + v];
          row[NET_Q + v] = row[NET_W + v] * inverse;
        }
    }
    steps++;
  }
  memory->destroy(network);
  network = nullptr;

  double contacts_total = 0.0;
  MPI_Allreduce(&contacts, &contacts_total, 1, MPI_DOUBLE, MPI_SUM, world);
  const double dt_c = MesoLuciani::network_timestep(estimate[0].largest(), estimate[1].largest());
  setting.dtcheck.report(
      lmp, STYLE, dt_c,
      fmt::format("the fastest mode of {:.0f} elastic contact{} of moving atoms, {} Lanczos "
                  "steps",
                  contacts_total, contacts_total == 1.0 ? "" : "s", steps),
      "no contacts now", MesoTimestepCheck::NETWORK);
}

void PairMesoViscoElastic::network_forward_comm()
{
  MesoCompat::forward_comm(comm, this);
}

// w = S u and C u over the contacts in force, with u = M^-1/2 q: every neighbour-list entry
// that holds a contact adds to the image of its atoms (to j too when the list holds the pair
// once, and j is owned or its image goes back to its owner).
void PairMesoViscoElastic::apply_network(const HostList &pairs, double *contacts)
{
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int nall = nlocal + atom->nghost;
  for (int i = 0; i < nall; i++)
    for (int v = 0; v < 6; v++) network[i][NET_W + v] = 0.0;
  double **x = atom->x;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  for (int ii = 0; ii < pairs.inum; ii++) {
    const int i = pairs.ilist[ii];
    for (int jj = 0; jj < pairs.numneigh[i]; jj++) {
      const int jentry = pairs.firstneigh[i][jj];
      const int j = jentry & NEIGHMASK;
      double *ri = network[i], *rj = network[j];
      if (ri[NET_SCALE] == 0.0 && rj[NET_SCALE] == 0.0) continue;    // two walls
      MesoLuciani::Contact c;
      for (int d = 0; d < 3; d++) c.del[d] = x[i][d] - x[j][d];
      c.rsq = c.del[0] * c.del[0] + c.del[1] * c.del[1] + c.del[2] * c.del[2];
      if (c.rsq >= cutsq[type[i]][type[j]]) continue;
      const double scale = threshold_scale(i, j);
      if (!(scale > 0.0)) continue;
      const PackedPair &p = laws->table.pair(type[i], type[j]);
      MesoLuciani::contact_direction(c, p.coincident_sq * scale * scale,
                                     MesoLuciani::atom_pair_fallback(tag, i, j, domain->dimension));
      double k, z;
      MesoLuciani::active_slopes(laws->active_law[index(type[i], type[j])], c.r / scale, k, z);
      const int special = sbmask(jentry);
      if (special) {
        k *= force->special_lj[special];
        z *= force->special_lj[special];
      }
      if (k == 0.0 && z == 0.0) continue;
      const double n[3] = {c.dir[0] * c.scale, c.dir[1] * c.scale, c.dir[2] * c.scale};
      const bool to_j = pairs.half && (newton_pair || j < nlocal);
      // each contact once over all ranks: a pair that two list entries hold counts half in each
      if (contacts && k > 0.0) *contacts += to_j ? 1.0 : 0.5;
      for (int part = 0; part < 2; part++) {
        const double slope = part == 0 ? k : z;
        if (slope == 0.0) continue;
        const int at = 3 * part;
        double ui[3], uj[3];
        for (int a = 0; a < 3; a++) {
          ui[a] = ri[NET_Q + at + a] * ri[NET_SCALE];
          uj[a] = rj[NET_Q + at + a] * rj[NET_SCALE];
        }
        MesoLuciani::add_contact_image(slope, n, ui, uj, &ri[NET_W + at]);
        if (to_j) MesoLuciani::add_contact_image(slope, n, uj, ui, &rj[NET_W + at]);
      }
    }
  }
  if (newton_pair) MesoCompat::reverse_comm(comm, this);
}

PairMesoViscoElastic::HostList PairMesoViscoElastic::host_list()
{
  return HostList{list->inum, list->ilist, list->numneigh, list->firstneigh, true};
}

const MesoLuciani::PackedTable &PairMesoViscoElastic::packed_table()
{
  if (table_stale) refresh_table();
  return laws->table;
}

int PairMesoViscoElastic::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int v = 0; v < 6; v++) buf[m++] = network[list[k]][NET_Q + v];
  return m;
}

void PairMesoViscoElastic::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int v = 0; v < 6; v++) network[i][NET_Q + v] = buf[m++];
}

int PairMesoViscoElastic::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int v = 0; v < 6; v++) buf[m++] = network[i][NET_W + v];
  return m;
}

void PairMesoViscoElastic::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int v = 0; v < 6; v++) network[list[k]][NET_W + v] += buf[m++];
}

// Laws that no time step integrates faithfully: said once for each law in force.
void PairMesoViscoElastic::warn_about_energy(int i, int j, const PairLaw &law)
{
  if (setting.dtcheck.policy == MesoTimestepCheck::NO) return;
  if (index(i, j) < laws->warned_law.size() && laws->warned_law[index(i, j)].same_pieces(law))
    return;
  MesoTimestepCheck::warn_about_energy(lmp, STYLE, fmt::format("pair {} {}", i, j), law);
}

void PairMesoViscoElastic::write_restart_settings(FILE *fp)
{
  setting.write_restart(fp);
}

void PairMesoViscoElastic::read_restart_settings(FILE *fp)
{
  setting.read_restart(lmp, fp, MesoSettings::PAIR_BEFORE_VERSIONS);
  if (comm->me == 0)
    utils::logmesg(lmp, "{}: settings from the restart file: {}\n", STYLE, setting.describe());
}

void PairMesoViscoElastic::refresh_table()
{
  laws->table.build(atom->ntypes, laws->active_law,
                    setting.crossing_resolved ? crossing_margin : 0.0);
  table_stale = false;
  ++table_version;
  effects = (laws->table.any_elastic ? ELASTIC : 0) | (laws->table.any_viscous ? VISCOUS : 0) |
      (laws->table.all_four_parameter ? 0 : PIECEWISE);
  if (setting.general_kernel) effects = ALL_EFFECTS;
  if (setting.crossing_resolved && effects) effects = ALL_EFFECTS | CROSSING;
}

void PairMesoViscoElastic::require_ghost_velocities()
{
  if (laws->table.any_viscous && !comm->ghost_velocity)
    error->all(FLERR,
               "{}: viscous pieces (Z > 0) need the velocities of ghost atoms; add "
               "'comm_modify vel yes' to the input",
               STYLE);
  if (setting.crossing_resolved && !comm->ghost_velocity)
    error->all(FLERR,
               "{}: 'crossing resolved' needs the velocities of ghost atoms (the distance a pair "
               "sweeps in a step); add 'comm_modify vel yes' to the input",
               STYLE);
}

// The largest speed of this rank's atoms.
static double fastest_local_speed(const Atom *atom)
{
  const double *const v = atom->v[0];
  double vmax_sq = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    vmax_sq = std::max(
        vmax_sq, v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
  return std::sqrt(vmax_sq);
}

// The cutoff was widened by crossing_margin; a pair is swept over [D - h, D + h] with
// h = |dD/dt| dt / 2 <= v_max dt, so an atom faster than margin / dt could bring a pair into
// the sweep from beyond the neighbour lists' reach.  Looked at when the lists are rebuilt (an
// atom that fast makes them be rebuilt at every step), not at every step; said once per run,
// by each rank that sees it.
void PairMesoViscoElastic::check_crossing_margin()
{
  if (crossing_warned) return;
  const double step = fastest_local_speed(atom) * update->dt;
  if (step > crossing_margin) {
    crossing_warned = true;
    error->warning(FLERR,
                   "{}: crossing resolved: an atom moves {:.3g} in one step, more than the {:.3g} "
                   "(half the neighbour skin) by which the cutoff is widened, so a pair may "
                   "enter a threshold's sweep unseen; raise the skin (neighbor command)",
                   STYLE, step, crossing_margin);
  }
}

// LAMMPS rebuilds the lists only once an atom has moved half the skin, and with "delay D" or
// "every E" not before D or E steps.  An atom that covers more than half the skin in that
// time can enter a pair's cutoff unlisted: the contact is missed, the pair overlaps deeply
// when it is found, and the elastic energy it then releases is energy gained (under
// 29Sep2021's default "delay 10", a head-on IP1 collision at 0.24 dt_c in test_robustness.py
// gains 62%).  LAMMPS counts such builds as "Dangerous builds" at the end; this says why, and
// what to change, while it happens.
void PairMesoViscoElastic::check_neighbor_settings()
{
  if (neighbor_warned || update->whichflag != 1) return;
  const int unwatched = std::max(neighbor->delay, neighbor->every);
  if (unwatched <= 1 && neighbor->dist_check) return;    // rebuilt whenever needed
  const double local = fastest_local_speed(atom);
  double speed = 0.0;
  MPI_Allreduce(&local, &speed, 1, MPI_DOUBLE, MPI_MAX, world);
  const double covered = speed * update->dt * std::max(unwatched, 1);
  if (!(covered > 0.5 * neighbor->skin)) return;
  neighbor_warned = true;
  if (comm->me == 0)
    error->warning(FLERR,
                   "{}: the fastest atom covers {:.3g} in the {} steps that the neighbour "
                   "settings (neigh_modify delay {} every {} check {}) may go without a list "
                   "rebuild, more than half the skin ({:.3g}): contacts can be missed, and a "
                   "missed contact gains energy.  Use 'neigh_modify delay 0 every 1 check yes'",
                   STYLE, covered, std::max(unwatched, 1), neighbor->delay, neighbor->every,
                   neighbor->dist_check ? "yes" : "no", 0.5 * neighbor->skin);
}

/* ---------------------------------------------------------------------- */

void PairMesoViscoElastic::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  prepare_compute();
  run_kernel(0, list->inum, atom->f[0], SerialTally{this});
  if (vflag_fdotr) virial_fdotr_compute();
}

// Everything a force evaluation does before the pair loop, for this style and its /omp variant.
void PairMesoViscoElastic::prepare_compute()
{
  if (table_stale) refresh_table();
  if (setting.dtcheck.atoms_changed(lmp)) advise_timestep(true);
  // Checked here rather than in init_style(): pair_write and single() need no velocities.
  require_ghost_velocities();
  if (setting.crossing_resolved && neighbor->ago == 0) check_crossing_margin();
  if (neighbor->ago == 0) check_neighbor_settings();
  if (setting.size_by_radius && neighbor->ago == 0) check_radii();
  // radii change where atoms arrive (fix pour, fix deposit) or between runs (set): looked at
  // when the atom count changes at a rebuild, and at a run's start (init_style resets it)
  if (!setting.size_by_radius && atom->radius_flag && !sizes_warned && neighbor->ago == 0 &&
      double(atom->natoms) != sizes_checked_natoms)
    check_sizes_ignored();
  if (setting.dtcheck.network_due(lmp)) advise_network();
}

MesoLuciani::TableView PairMesoViscoElastic::table_view() const
{
  return laws->table.view();
}

/* ----------------------------------------------------------------------
   The conservative part only, as pair dpd does: fforce is such that the force
   on i is del * fforce.
------------------------------------------------------------------------- */

double PairMesoViscoElastic::single(int i, int j, int itype, int jtype, double rsq, double,
                                    double factor_lj, double &fforce)
{
  if (table_stale) refresh_table();
  const PackedPair &p = laws->table.pair(itype, jtype);
  fforce = 0.0;
  // pair_write asks for atoms 0 and 1, whichever they are: under "size radius" the law is one of
  // ratios, and the answer is for their radii (doc/pair_meso_visco_elastic.rst).
  if (setting.size_by_radius && std::max(i, j) >= atom->nlocal + atom->nghost)
    MesoCompat::error_one(lmp, FLERR,
                          fmt::format("{}: size radius: single() or pair_write needs atoms {} and "
                                      "{} for their radii, and this rank has {}; create two "
                                      "atoms of the sizes to tabulate first",
                                      STYLE, i, j, atom->nlocal + atom->nghost));
  const double s = threshold_scale(i, j);
  if (rsq >= p.cutsq * s * s || !(s > 0.0)) return 0.0;
  const double r = std::sqrt(rsq);
  // At D = 0 the direction is undefined and del is zero, so no fforce can express the force.
  if (rsq > p.coincident_sq * s * s)
    fforce = -factor_lj * s * MesoLuciani::elastic_force<true>(laws->table, p, r / s) / r;
  return factor_lj * s * s * MesoLuciani::elastic_energy<true>(laws->table, p, r / s);
}

const PairLaw &PairMesoViscoElastic::law_in_force(int itype, int jtype)
{
  if (table_stale) refresh_table();
  return laws->active_law[index(itype, jtype)];
}

void *PairMesoViscoElastic::extract(const char *name, int &dim)
{
  dim = 2;
  if (strcmp(name, "K") == 0) return (void *) K;
  if (strcmp(name, "Z") == 0) return (void *) Z;
  if (strcmp(name, "De") == 0) return (void *) De;
  if (strcmp(name, "Dv") == 0) return (void *) Dv;
  return nullptr;
}

/* ----------------------------------------------------------------------
   Restart files: rank 0 reads, everyone receives.
------------------------------------------------------------------------- */

void PairMesoViscoElastic::write_restart(FILE *fp)
{
  // the settings first, as LAMMPS's pair styles do (pair hybrid asks for them alone)
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      // 1: set by pair_coeff; 2: mixed, then held by fix adapt (read back as held)
      const int flag = setflag[i][j] ? 1 : held_mixed(i, j) ? 2 : 0;
      fwrite(&flag, sizeof(int), 1, fp);
      if (!flag) continue;
      // the law in force: fix adapt may have changed K, De, Z or Dv since pair_coeff
      const std::vector<double> record = MesoLuciani::serialize_law(current_law(i, j));
      const int size = int(record.size());
      fwrite(&size, sizeof(int), 1, fp);
      fwrite(record.data(), sizeof(double), record.size(), fp);
    }
}

void PairMesoViscoElastic::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  // held pairs after every pair_coeff law: a law stored for J J would release a held I J
  std::vector<std::pair<std::pair<int, int>, PairLaw>> held_pairs;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      int flag = 0;
      if (me == 0) utils::sfread(FLERR, &flag, sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&flag, 1, MPI_INT, 0, world);
      if (!flag) continue;
      int size = 0;
      if (me == 0) utils::sfread(FLERR, &size, sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&size, 1, MPI_INT, 0, world);
      if (size < 6 || size > 1000000)
        error->all(FLERR, "{}: restart file has a corrupt record for pair {} {}", STYLE, i, j);
      std::vector<double> record(size);
      if (me == 0) utils::sfread(FLERR, record.data(), sizeof(double), size, fp, nullptr, error);
      MPI_Bcast(record.data(), size, MPI_DOUBLE, 0, world);
      PairLaw law;
      if (!MesoLuciani::deserialize_law(record, law) || flag < 1 || flag > 2 ||
          (flag == 2 && (i == j || !law.four_parameter)))
        error->all(FLERR, "{}: restart file has a corrupt record for pair {} {}", STYLE, i, j);
      if (flag == 1)
        store_coeff(i, j, law);
      else
        held_pairs.push_back({{i, j}, law});
    }
  for (const auto &pair : held_pairs) hold_mixed(pair.first.first, pair.first.second, pair.second);
}

// "Pair Coeffs" sections hold I,I only (the laws in force; the piecewise form fits there as
// well).  read_data then mixes the other pairs, which a pair set on its own or a piecewise
// law cannot survive: say so, rank 0 being the only one that writes.
void PairMesoViscoElastic::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    fmt::print(fp, "{} {}\n", i, MesoLuciani::format_law(current_law(i, i)));
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i + 1; j <= atom->ntypes; j++)
      if (setflag[i][j] || held_mixed(i, j) || !laws->active_law[index(i, i)].four_parameter ||
          !laws->active_law[index(j, j)].four_parameter) {
        error->warning(FLERR,
                       "{}: write_data's Pair Coeffs (pair ii) cannot hold pair {} {}, which "
                       "was set on its own, changed by fix adapt, or is piecewise: after "
                       "read_data give it with "
                       "pair_coeff {} {}, or write the file with 'write_data FILE pair ij'",
                       STYLE, i, j, i, j);
        return;
      }
}

void PairMesoViscoElastic::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fmt::print(fp, "{} {} {}\n", i, j, MesoLuciani::format_law(laws->active_law[index(i, j)]));
}
