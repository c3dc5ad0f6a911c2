/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   MESO-LUCIANI: fix meso/ground.
   Each atom of the group meets the ground points within the law's cutoff; the
   points are never stored: they are enumerated from the lattice around each atom.
------------------------------------------------------------------------- */

#include "fix_meso_ground.h"
#include "meso_ground_lattice.h"
#include "meso_lammps_compat.h"
#include "meso_law.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "output.h"
#include "region.h"
#include "respa.h"
#include "thermo.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

struct FixMesoGround::Law {
  MesoLuciani::PairLaw law;
  MesoLuciani::PackedTable table;
  MesoLuciani::GroundWalk walk;    // set by prepare_step() for every force evaluation
};

FixMesoGround::FixMesoGround(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dir_b(-1), hex(false), region(nullptr), ground(new Law()), cut(0.0),
    ilevel_respa(0),
    // Two floors are two fixes: every message says which one speaks.
    label(fmt::format("fix meso/ground {}", id)),
    setting(label, MesoSettings::DTCHECK | MesoSettings::CROSSING), energy_local(0.0),
    dissipated_local(0.0), dissipated_total(0.0), sums_current(false), ground_force(nullptr),
    home_side(nullptr), through_depth(0.0), passed_local(0.0), passed_total(0.0)
{
  const char *const STYLE = label.c_str();
  if (narg < 7)
    error->all(FLERR,
               "{}: expected 'fix ID group meso/ground AXIS POS SPACING K De Z Dv "
               "[keywords]', got {} arguments",
               STYLE, narg);
  auto number = [&](int iarg, const char *name) {
    double value;
    if (iarg >= narg || !MesoLuciani::parse_number(arg[iarg], value))
      error->all(FLERR, "{}: expected a number for {}, got '{}'", STYLE, name,
                 iarg < narg ? arg[iarg] : "nothing");
    return value;
  };

  const std::string axis_word = arg[3];
  if (axis_word == "x")
    axis = 0;
  else if (axis_word == "y")
    axis = 1;
  else if (axis_word == "z")
    axis = 2;
  else
    error->all(FLERR, "{}: unknown AXIS '{}', expected x, y or z", STYLE, axis_word);
  if (domain->dimension == 2 && axis == 2)
    error->all(FLERR, "{}: in 2d the ground is a line, so AXIS must be x or y", STYLE);
  dir_a = axis == 0 ? 1 : 0;
  if (domain->dimension == 3) dir_b = axis == 2 ? 1 : 2;

  plane = number(4, "POS");
  spacing = number(5, "SPACING");
  if (spacing <= 0.0) error->all(FLERR, "{}: SPACING must be > 0, got {}", STYLE, arg[5]);

  // The law parser says how many words the law takes; the keywords follow them.
  const std::vector<std::string> words(arg + 6, arg + narg);
  const size_t law_words = MesoLuciani::law_extent(words, 0);
  const std::vector<std::string> law_args(words.begin(), words.begin() + law_words);
  int iarg = 6 + int(law_words);
  MesoLuciani::parse_law(law_args, ground->law, [&](const std::string &msg) {
    error->all(FLERR, "{}: {}", STYLE, msg);
  });

  origin[0] = origin[1] = 0.0;
  ground_velocity[0] = ground_velocity[1] = 0.0;
  while (iarg < narg) {
    const int after_setting = setting.parse(lmp, narg, arg, iarg);    // dtcheck, crossing
    if (after_setting != iarg) {
      iarg = after_setting;
      continue;
    }
    const std::string word = arg[iarg];
    if (word == "lattice") {
      if (iarg + 1 >= narg) error->all(FLERR, "{}: 'lattice' needs square or hex", STYLE);
      const std::string kind = arg[iarg + 1];
      if (kind == "square")
        hex = false;
      else if (kind == "hex")
        hex = true;
      else
        error->all(FLERR, "{}: unknown lattice '{}', expected square or hex", STYLE, kind);
      iarg += 2;
    } else if (word == "origin") {
      origin[0] = number(iarg + 1, "origin A");
      origin[1] = number(iarg + 2, "origin B");
      iarg += 3;
    } else if (word == "velocity") {
      ground_velocity[0] = number(iarg + 1, "velocity VA");
      ground_velocity[1] = number(iarg + 2, "velocity VB");
      iarg += 3;
    } else if (word == "image") {
      if (iarg + 1 >= narg || !utils::is_integer(arg[iarg + 1]))
        error->all(FLERR, "{}: 'image' needs an atom type, got '{}'", STYLE,
                   iarg + 1 < narg ? arg[iarg + 1] : "nothing");
      image_type = std::atoi(arg[iarg + 1]);
      if (image_type < 1 || image_type > atom->ntypes)
        error->all(FLERR, "{}: 'image' needs an atom type from 1 to {}, got {}", STYLE,
                   atom->ntypes, arg[iarg + 1]);
      iarg += 2;
    } else if (word == "region") {
      if (iarg + 1 >= narg) error->all(FLERR, "{}: 'region' needs a region ID", STYLE);
      region_id = arg[iarg + 1];
      if (!MesoCompat::find_region(domain, region_id))
        error->all(FLERR, "{}: region '{}' does not exist", STYLE, region_id);
      iarg += 2;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}'", STYLE, word);
    }
  }
  if (hex && domain->dimension == 2) hex = false;    // a line of points either way

  ground->table.build(
      1, {MesoLuciani::PairLaw(), MesoLuciani::PairLaw(), MesoLuciani::PairLaw(), ground->law});
  cut = ground->law.cutoff();
  for (const MesoLuciani::Piece &piece : ground->law.pieces)
    if (piece.kind == MesoLuciani::PieceKind::Elastic && piece.k != 0.0)
      through_depth = std::max(through_depth, piece.hi);
  if (through_depth == 0.0) through_depth = cut;    // a ground that only drags
  const double across = 2.0 * cut / spacing + 1.0;
  const double points =
      domain->dimension == 2 ? across : across * across * (hex ? 2.0 / std::sqrt(3.0) : 1.0);
  if (points > max_points_per_atom)
    error->all(FLERR,
               "{}: SPACING {} is so fine against the cutoff {} that an atom would see "
               "about {:.0f} ground points (at most {:.0f})",
               STYLE, spacing, cut, points, max_points_per_atom);

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extscalar = 1;
  // a count of atoms is not divided by the atoms in the box under thermo_modify norm yes
  extvector = -1;
  extlist = new int[6]{1, 1, 1, 1, 1, 0};
  energy_global_flag = 1;
  virial_global_flag = virial_peratom_flag = 1;
  respa_level_support = 1;
  peratom_flag = 1;
  size_peratom_cols = 3;
  peratom_freq = 1;
  force_local[0] = force_local[1] = force_local[2] = force_local[3] = 0.0;

  // The lattice sits at `origin` now; a moving ground carries it along from here.
  time_defined = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  create_attribute = 1;    // atoms inserted later (fix pour, deposit) start unseen
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; i++) {
    ground_force[i][0] = ground_force[i][1] = ground_force[i][2] = 0.0;
    home_side[i] = 0.0;
  }
}

FixMesoGround::~FixMesoGround()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(ground_force);
  memory->destroy(home_side);
  delete[] extlist;
}

int FixMesoGround::setmask()
{
  return POST_FORCE | POST_FORCE_RESPA | MIN_POST_FORCE | PRE_EXCHANGE | END_OF_STEP;
}

void FixMesoGround::init()
{
  region = nullptr;
  if (!region_id.empty()) {
    region = MesoCompat::find_region(domain, region_id);
    if (!region) error->all(FLERR, "{}: region '{}' does not exist", label, region_id);
  }
  if (utils::strmatch(update->integrate_style, "^respa")) {
    ilevel_respa = ((Respa *) update->integrate)->nlevels - 1;
    if (respa_level >= 0) ilevel_respa = std::min(respa_level, ilevel_respa);
  }
}

void FixMesoGround::setup(int vflag)
{
  advise_timestep();
  if (!faces_checked) warn_about_fixed_faces();
  faces_checked = true;
  if (utils::strmatch(update->integrate_style, "^verlet")) {
    post_force(vflag);
  } else {
    auto respa = (Respa *) update->integrate;
    respa->copy_flevel_f(ilevel_respa);
    post_force_respa(vflag, ilevel_respa, 0);
    respa->copy_f_flevel(ilevel_respa);
  }
}

// A grain resting on the ground settles at the centre of the lattice cell under it.  Next to
// a fixed ('f') face, the cell that holds the face may have its centre on the face or beyond
// it: a grain there is drawn out of the box and lost.  Said once, with what to do.
void FixMesoGround::warn_about_fixed_faces()
{
  if (comm->me != 0) return;
  // An atom pressed through the ground is counted once it is through_depth beyond the plane;
  // a fixed face of the box nearer the plane than that drops it from the box first, unseen
  // under thermo_modify lost ignore (else LAMMPS itself says so, or stops)
  const bool lost_ignored =
      output->thermo && output->thermo->lostflag == MesoCompat::thermo_lost_ignore;
  if (lost_ignored && !domain->periodicity[axis])
    for (int side = 0; side < 2; side++) {
      const double face = side == 0 ? domain->boxlo[axis] : domain->boxhi[axis];
      const double beyond = side == 0 ? plane - face : face - plane;
      if (domain->boundary[axis][side] == 1 && beyond >= 0.0 && beyond < through_depth)
        error->warning(FLERR,
                       "{}: the {} {} face of the box is fixed (boundary f) and {:.3g} beyond "
                       "the ground's plane, less than its reach {:.3g}: an atom pressed "
                       "through the ground leaves the box there before it can be counted.  "
                       "Move the face beyond the plane by more than {:.3g}, or make it "
                       "shrink-wrapped",
                       label, side == 0 ? "lower" : "upper", "xyz"[axis], beyond, through_depth,
                       through_depth);
    }
  const int dir[2] = {dir_a, dir_b};
  const char *const side_name[2] = {"lower", "upper"};
  const char *const axis_name = "xyz";
  const double row = hex ? spacing * std::sqrt(3.0) / 2.0 : spacing;
  for (int d = 0; d < 2; d++) {
    const int k = dir[d];
    if (k < 0 || domain->periodicity[k]) continue;
    const double pitch = d == 0 ? spacing : row;
    // along A, the odd rows of a hex lattice are shifted by half a spacing
    const int nshift = d == 0 && hex && dir_b >= 0 ? 2 : 1;
    for (int side = 0; side < 2; side++) {
      if (domain->boundary[k][side] != 1) continue;    // only a fixed face loses atoms
      const double face = side == 0 ? domain->boxlo[k] : domain->boxhi[k];
      double worst = HUGE_VAL;
      for (int sh = 0; sh < nshift; sh++) {
        const double u = (face - origin[d] - sh * 0.5 * spacing) / pitch;
        // how far inside the box the centre of the face's cell lies, in cell widths
        const double inside = side == 0 ? std::floor(u) + 0.5 - u : u - std::ceil(u) + 0.5;
        worst = std::min(worst, inside);
      }
      if (worst < 0.05)
        error->warning(FLERR,
                       "{}: the {} {} face of the box is fixed (boundary f) and a dimple of the "
                       "ground lattice lies on it or beyond it ({:.3g} cell widths inside): a "
                       "grain resting there is drawn out of the box and lost.  Put the face on "
                       "a lattice point (origin), make that direction periodic or shrink-wrapped, "
                       "or keep the ground away from it with a region",
                       label, side_name[side], axis_name[k], worst);
    }
  }
}

// Ground points have infinite mass: the reduced mass is the atom's own, the lightest of the
// group now in the box.  Made again when atoms arrive during a run (post_force()).
void FixMesoGround::advise_timestep()
{
  double k, z;
  MesoLuciani::stiffest(ground->law, k, z);
  const double mass = MesoTimestepCheck::smallest_mass(lmp, groupbit);
  setting.dtcheck.report(
      lmp, label.c_str(), MesoLuciani::critical_timestep(k, z, mass),
      fmt::format("one contact: K = {:.6g}, Z = {:.6g}, lightest atom of group {}: "
                  "m = {:.6g}",
                  k, z, group->names[igroup], mass),
      std::isfinite(mass) ? "no stiffness or viscosity" : "its group has no atoms yet");
  if (!law_checked && setting.dtcheck.policy != MesoTimestepCheck::NO)
    MesoTimestepCheck::warn_about_energy(lmp, label.c_str(), "the atom-ground law", ground->law);
  law_checked = true;
}

void FixMesoGround::min_setup(int vflag)
{
  post_force(vflag);
}

void FixMesoGround::min_post_force(int vflag)
{
  post_force(vflag);
}

void FixMesoGround::post_force_respa(int vflag, int ilevel, int)
{
  if (ilevel == ilevel_respa) post_force(vflag);
}

void FixMesoGround::post_force(int vflag)
{
  begin_step(vflag);
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  ContactSums sums;
  for (int i = 0; i < nlocal; i++) {
    ground_force[i][0] = ground_force[i][1] = ground_force[i][2] = 0.0;
    if (!(mask[i] & groupbit)) continue;
    double virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    visit_contacts(i, ground_force[i], sums, virial);
    f[i][0] += ground_force[i][0];
    f[i][1] += ground_force[i][1];
    f[i][2] += ground_force[i][2];
    if (evflag) v_tally(i, virial);
  }
  add_sums(sums);
}

// Counted on each rank before atoms are exchanged, which is where LAMMPS drops the atoms that
// have left the box, so an atom that has gone through is seen first; between two exchanges an
// atom moves less than half the skin (neigh_modify check yes), far less than through_depth.
// The ranks' counts are summed every PASSED_CHECK steps and at a run's last step (counted then
// too), and the first passage is said once.
static const bigint PASSED_CHECK = 100;

void FixMesoGround::pre_exchange()
{
  count_passed();
}

bool FixMesoGround::summing_step() const
{
  return !passed_warned &&
      (update->ntimestep % PASSED_CHECK == 0 || update->ntimestep == update->laststep);
}

void FixMesoGround::end_of_step()
{
  if (!summing_step()) return;
  count_passed();
  MPI_Allreduce(&passed_local, &passed_total, 1, MPI_DOUBLE, MPI_SUM, world);
  if (passed_total > 0.0) warn_about_passed();
}

void FixMesoGround::count_passed()
{
  double **x = atom->x;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double height = x[i][axis] - plane;
    if (home_side[i] == 0.0) {
      home_side[i] = height < 0.0 ? -1.0 : 1.0;
      continue;
    }
    if (home_side[i] * height >= -through_depth) continue;
    home_side[i] = -home_side[i];    // its side now: each passage counts once
    if (!crossed_past_a_hole(x[i])) passed_local += 1.0;
  }
}

// Through a hole (the region keyword leaves the lattice out there), or past its rim within
// through_depth of it, an atom falls past the ground, not through it.
bool FixMesoGround::crossed_past_a_hole(const double *position) const
{
  if (!region) return false;
  double crossing[3] = {position[0], position[1], position[2]};
  crossing[axis] = plane;
  if (!region->match(crossing[0], crossing[1], crossing[2])) return true;
  for (const int d : {dir_a, dir_b}) {
    if (d < 0) continue;
    for (const double shift : {-through_depth, through_depth}) {
      double probe[3] = {crossing[0], crossing[1], crossing[2]};
      probe[d] += shift;
      if (!region->match(probe[0], probe[1], probe[2])) return true;
    }
  }
  return false;
}

void FixMesoGround::warn_about_passed()
{
  passed_warned = true;
  if (comm->me != 0) return;
  double k, z;
  MesoLuciani::stiffest(ground->law, k, z);
  error->warning(FLERR,
                 "{}: {:.0f} atom(s) of group {} went through the ground (more than {:.6g} "
                 "beyond its plane, where its elastic force ends) by step {}: the ground is too "
                 "soft for their weight or speed.  Stiffen it (its K is {:.6g}; the atoms' own "
                 "K is a guide), lower the time step, or make SPACING finer.  Said once; "
                 "f_{}[6] counts them, lost to the box or not",
                 label, passed_total, group->names[igroup], through_depth, update->ntimestep, k,
                 id);
}

void FixMesoGround::begin_step(int vflag)
{
  if (setting.dtcheck.atoms_changed(lmp)) advise_timestep();
  v_init(vflag);
  energy_local = 0.0;
  force_local[0] = force_local[1] = force_local[2] = force_local[3] = 0.0;
  sums_current = false;
  prepare_step();
}

void FixMesoGround::add_sums(const ContactSums &sums)
{
  energy_local += sums.energy;
  for (int d = 0; d < 4; d++) force_local[d] += sums.force[d];
  dissipated_local += sums.dissipated;
}

/* ----------------------------------------------------------------------
   All ground points within the cutoff of atom i.  In a periodic in-plane
   direction the lattice is the set of its points inside the box, repeated
   with the box; so the atom is shifted by whole box lengths instead, and the
   point is kept only if it lies inside the box.
------------------------------------------------------------------------- */

// Lattice indices and image counts are whole numbers held in doubles; beyond 2^52 a double no
// longer tells consecutive whole numbers apart, so every such quantity is checked against it.
static const double EXACT_INTEGERS = 4503599627370496.0;    // 2^52

void FixMesoGround::prepare_step()
{
  // A moving ground carries its lattice along: the anchor moves with the ground velocity.
  // The lattice is the same after a shift by one period (a spacing along A; a row along B,
  // two rows for hex, whose odd rows are shifted), so the anchor is kept within one period of
  // zero: lattice indices then stay small wherever the origin is.
  const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  const int dir[2] = {dir_a, dir_b};
  const double row = hex ? spacing * std::sqrt(3.0) / 2.0 : spacing;
  const double period[2] = {spacing, hex ? 2.0 * row : row};
  const char *const name[2] = {"A", "B"};
  MesoLuciani::GroundWalk &walk = ground->walk;
  walk.axis = axis;
  walk.dir_a = dir_a;
  walk.dir_b = dir_b;
  walk.plane = plane;
  walk.spacing = spacing;
  walk.hex = hex;
  walk.ground_velocity[0] = ground_velocity[0];
  walk.ground_velocity[1] = ground_velocity[1];
  walk.cut = cut;
  walk.dt = update->dt;
  walk.crossing_resolved = setting.crossing_resolved;
  walk.virial = evflag != 0;
  // The reach this rank's atoms scan: the cutoff, and under "crossing resolved" the sweep of
  // the fastest one against the ground (visit_contacts).  The guard below bounds that reach,
  // not the cutoff: one blown-up atom would otherwise scan millions of points a step without a
  // word.  Each rank scans only its own atoms, so no collective is needed.
  double scanned = cut;
  if (setting.crossing_resolved) {
    double fastest = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit)
        fastest = std::max(fastest, MesoLuciani::speed_against_ground(walk, atom->v[i]));
    scanned += 0.5 * update->dt * fastest;
    if (!std::isfinite(scanned))
      MesoCompat::error_one(lmp, FLERR,
                            fmt::format("{}: crossing resolved: an atom of the group has a speed "
                                        "that is not a finite number (the scene has blown up; "
                                        "lower the time step)",
                                        label));
  }
  double work = 1.0;    // ground points an atom may visit, images included
  for (int d = 0; d < 2; d++) {
    walk.anchor[d] = 0.0;
    walk.length[d] = 0.0;
    walk.images[d] = 0;
    walk.periodic[d] = dir[d] >= 0 && domain->periodicity[dir[d]];
    walk.boxlo[d] = dir[d] >= 0 ? domain->boxlo[dir[d]] : 0.0;
    walk.boxhi[d] = dir[d] >= 0 ? domain->boxhi[dir[d]] : 0.0;
    if (dir[d] < 0) continue;
    const double anchor = origin[d] + ground_velocity[d] * (now - time_defined);
    if (!(std::fabs(anchor) / period[d] < EXACT_INTEGERS))
      error->all(FLERR,
                 "{}: the ground lattice is anchored at {} = {:.6g}, {:.3g} lattice periods from "
                 "0, where round-off loses its position (origin and velocity x time must stay "
                 "below 2^52 = 4.5e15 periods)",
                 label, name[d], anchor, std::fabs(anchor) / period[d]);
    walk.anchor[d] = std::fmod(anchor, period[d]);
    double across = 2.0 * scanned / spacing + 1.0;
    const double far = std::max(std::fabs(domain->boxlo[dir[d]]), std::fabs(domain->boxhi[dir[d]]));
    if (domain->periodicity[dir[d]]) {
      walk.length[d] = domain->prd[dir[d]];
      const double images = std::ceil(scanned / walk.length[d]);
      across += 2.0 * images + 1.0;
      if (images < max_points_per_atom) walk.images[d] = int(images);
      if (!((far + images * walk.length[d] + scanned) / spacing < EXACT_INTEGERS))
        across = HUGE_VAL;
    } else if (!((far + scanned) / spacing < EXACT_INTEGERS)) {
      across = HUGE_VAL;
    }
    work *= across;
  }
  if (!(work <= max_points_per_atom)) {
    if (scanned > cut)    // this rank's atoms alone: the other ranks may not have one so fast
      MesoCompat::error_one(
          lmp, FLERR,
          fmt::format("{}: crossing resolved: the fastest atom of the group sweeps {:.3g} in a "
                      "step beyond the cutoff {} and would visit about {:.3g} ground points (at "
                      "most {:.0f}) with SPACING {}: the scene has blown up or the time step is "
                      "too long for its speeds",
                      label, scanned - cut, cut, work, max_points_per_atom, spacing));
    error->all(FLERR,
               "{}: an atom would visit about {:.3g} ground points and periodic images (at most "
               "{:.0f}): the cutoff {} is too large for SPACING {} or for the periodic box, or "
               "the box reaches too far for lattice indices",
               label, work, max_points_per_atom, cut, spacing);
  }
  walk.tally = update->setupflag == 0;
}

const MesoLuciani::PackedTable &FixMesoGround::packed_table() const
{
  return ground->table;
}

const MesoLuciani::GroundWalk &FixMesoGround::ground_walk() const
{
  return ground->walk;
}

void FixMesoGround::visit_contacts(int i, double *fi, ContactSums &sums, double *virial) const
{
  // fix meso/ground's region keyword: the points of the lattice inside it
  struct InRegion {
    Region *region;
    bool operator()(const double *point) const
    {
      return !region || region->match(point[0], point[1], point[2]);
    }
  };
  MesoLuciani::visit_ground(ground->walk, ground->table.view(), atom->x[i], atom->v[i],
                            InRegion{region}, fi, sums, virial);
}

void FixMesoGround::gather_sums()
{
  if (sums_current) return;
  double local[7] = {energy_local,   force_local[0],   force_local[1], force_local[2],
                     force_local[3], dissipated_local, passed_local};
  double global[7];
  MPI_Allreduce(local, global, 7, MPI_DOUBLE, MPI_SUM, world);
  sums[0] = global[0];
  sums[1] = global[1];
  sums[2] = global[2];
  sums[3] = global[3];
  sums[4] = global[4];
  dissipated_total = global[5];
  passed_total = global[6];
  sums_current = true;
}

double FixMesoGround::compute_scalar()
{
  gather_sums();
  return sums[0];
}

// 1-3: force on the ground, 4: contacts, 5: energy dissipated by the ground so far, 6: atoms
// that went through it so far.
double FixMesoGround::compute_vector(int n)
{
  gather_sums();
  if (n < 4) return sums[n + 1];
  return n == 4 ? dissipated_total : passed_total;
}

void FixMesoGround::grow_arrays(int nmax)
{
  memory->grow(ground_force, nmax, 3, "meso/ground:ground_force");
  memory->grow(home_side, nmax, "meso/ground:home_side");
  array_atom = ground_force;
}

void FixMesoGround::copy_arrays(int i, int j, int)
{
  ground_force[j][0] = ground_force[i][0];
  ground_force[j][1] = ground_force[i][1];
  ground_force[j][2] = ground_force[i][2];
  home_side[j] = home_side[i];
}

void FixMesoGround::set_arrays(int i)
{
  ground_force[i][0] = ground_force[i][1] = ground_force[i][2] = 0.0;
  home_side[i] = 0.0;
}

// The in-plane point (a, b) of the plane is ground where the region (if any) holds it.
bool FixMesoGround::ground_at(double a, double b) const
{
  if (!region) return true;
  double point[3] = {0.0, 0.0, 0.0};
  point[axis] = plane;
  point[dir_a] = a;
  if (dir_b >= 0) point[dir_b] = b;
  return region->match(point[0], point[1], point[2]) != 0;
}

// The plane across the box, cut into cells (one cell without a region; with one, cells no
// coarser than SPACING, at most IMAGE_CELLS a side) of which those whose centre is ground are
// drawn: two triangles each in 3d, a line piece in 2d.  Rank 0 gives them all: dump image
// merges the ranks' pictures.
static const int IMAGE_CELLS = 200;
static const int LINE = 1, TRI = 2;    // dump_image.cpp's codes, in both versions

int FixMesoGround::image(int *&kinds, double **&rows)
{
  image_kinds.clear();
  image_values.clear();
  image_rows.clear();
  if (comm->me == 0) {
    const double lo_a = domain->boxlo[dir_a], hi_a = domain->boxhi[dir_a];
    const double lo_b = dir_b >= 0 ? domain->boxlo[dir_b] : 0.0;
    const double hi_b = dir_b >= 0 ? domain->boxhi[dir_b] : 0.0;
    auto cells = [&](double length) {
      return region ? std::max(1, std::min(IMAGE_CELLS, int(std::ceil(length / spacing)))) : 1;
    };
    const int na = cells(hi_a - lo_a), nb = dir_b >= 0 ? cells(hi_b - lo_b) : 1;
    const double da = (hi_a - lo_a) / na, db = (hi_b - lo_b) / nb;
    auto corner = [&](double a, double b, double *out) {
      out[axis] = plane;
      out[dir_a] = a;
      if (dir_b >= 0)
        out[dir_b] = b;
      else
        out[3 - axis - dir_a] = 0.0;
    };
    // each row's runs of ground cells are one piece: few triangles, no seams along a row
    for (int j = 0; j < nb; j++)
      for (int i = 0; i < na;) {
        const double b0 = lo_b + j * db;
        if (!ground_at(lo_a + (i + 0.5) * da, b0 + 0.5 * db)) {
          i++;
          continue;
        }
        int end = i + 1;
        while (end < na && ground_at(lo_a + (end + 0.5) * da, b0 + 0.5 * db)) end++;
        const double a0 = lo_a + i * da, a1 = lo_a + end * da;
        i = end;
        if (dir_b < 0) {
          double row[7] = {double(image_type)};
          corner(a0, 0.0, row + 1);
          corner(a1, 0.0, row + 4);
          image_kinds.push_back(LINE);
          image_values.insert(image_values.end(), row, row + 7);
          continue;
        }
        // a piece overlaps the next row by a fifth: the rasteriser leaves shared edges open
        const double b1 = std::min(hi_b, b0 + 1.2 * db);
        // dump image lights a triangle on one side, (p2 - p0) x (p1 - p0): both halves are
        // wound so that it is +AXIS (B x A, or A x B for AXIS y), else each cell showed in two
        // shades, and a floor seen from above was dark
        const int second = axis == 1 ? 7 : 4, third = axis == 1 ? 4 : 7;
        for (int half = 0; half < 2; half++) {
          double row[10] = {double(image_type)};
          corner(a0, b0, row + 1);
          corner(half ? a1 : a0, b1, row + second);
          corner(a1, half ? b0 : b1, row + third);
          image_kinds.push_back(TRI);
          image_values.insert(image_values.end(), row, row + 10);
        }
      }
  }
  // rows point into the values: a line's 7 numbers, a triangle's 10
  size_t at = 0;
  for (const int kind : image_kinds) {
    image_rows.push_back(image_values.data() + at);
    at += kind == LINE ? 7 : 10;
  }
  kinds = image_kinds.data();
  rows = image_rows.data();
  return int(image_kinds.size());
}

int FixMesoGround::pack_exchange(int i, double *buf)
{
  buf[0] = home_side[i];
  return 1;
}

int FixMesoGround::unpack_exchange(int nlocal, double *buf)
{
  home_side[nlocal] = buf[0];
  return 1;
}

double FixMesoGround::memory_usage()
{
  return 4.0 * sizeof(double) * atom->nmax;
}
