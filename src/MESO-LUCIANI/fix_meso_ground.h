/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: fix meso/ground, a floor of virtual ground particles that
   act on atoms through the same law as pair_style meso/visco-elastic.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(meso/ground,FixMesoGround);
// clang-format on
#else

#ifndef LMP_FIX_MESO_GROUND_H
#define LMP_FIX_MESO_GROUND_H

#include "fix.h"
#include "meso_settings.h"

#include <memory>
#include <string>
#include <vector>

namespace MesoLuciani {
class PackedTable;
struct GroundWalk;
}    // namespace MesoLuciani

namespace LAMMPS_NS {

class FixMesoGround : public Fix {
 public:
  FixMesoGround(class LAMMPS *, int, char **);
  ~FixMesoGround() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void post_force_respa(int, int, int) override;
  void min_post_force(int) override;
  void pre_exchange() override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int image(int *&, double **&) override;
  double memory_usage() override;

  // Ground points one atom may see at most; a finer lattice is an error.
  static constexpr double max_points_per_atom = 10000.0;

 protected:
  int axis, dir_a, dir_b;    // plane normal and the in-plane directions (dir_b = -1 in 2d)
  double plane, spacing;
  bool hex;
  double origin[2], ground_velocity[2];
  double time_defined;    // the lattice sits at `origin` at this simulation time
  std::string region_id;
  class Region *region;
  // The ground's law and its packed table (defined in the .cpp: meso_law.h stays out of
  // LAMMPS's style_fix.h).
  struct Law;
  std::unique_ptr<Law> ground;
  double cut;
  int ilevel_respa;
  std::string label;    // "fix meso/ground ID", the start of every message
  // dtcheck and crossing ("crossing resolved": pieces averaged over each step's sweep)
  MesoSettings setting;
  void advise_timestep();
  void warn_about_fixed_faces();
  bool faces_checked = false;
  bool law_checked = false;    // warn_about_energy() said its piece once

  double energy_local, dissipated_local, dissipated_total;
  double force_local[4];    // force on the ground (3) and contact count
  bool sums_current;
  double sums[5];
  double **ground_force;    // per-atom: force of the ground on each atom

  // Atoms pressed through the ground, counted even when LAMMPS would drop them silently
  // (thermo_modify lost ignore).  Each atom's side of the plane (+1, -1; 0 until first seen)
  // travels with it; an atom counts when it is deeper than through_depth on the other side.
  double *home_side;
  double through_depth;    // where the ground's elastic pieces end (De), or its cutoff
  double passed_local, passed_total;
  bool passed_warned = false;
  void count_passed();
  bool summing_step() const;    // end_of_step() counts and sums the ranks' counts now

  // What `dump image ... fix ID type ...` draws: the plane where the lattice has points, as
  // triangles (3d) or line pieces (2d), in the colour of atom type image_type.
  int image_type = 1;
  std::vector<int> image_kinds;
  std::vector<double> image_values;
  std::vector<double *> image_rows;
  bool ground_at(double a, double b) const;
  bool crossed_past_a_hole(const double *position) const;
  void warn_about_passed();

  // What every atom of one force evaluation shares (MesoLuciani::GroundWalk, in `ground`).
  void prepare_step();
  // for the KOKKOS variant, which copies both to the device
  const MesoLuciani::PackedTable &packed_table() const;
  const MesoLuciani::GroundWalk &ground_walk() const;
  // What the contacts of some atoms add up to: this rank's, or one thread's under /omp.
  struct ContactSums {
    double energy = 0.0, dissipated = 0.0;
    double force[4] = {0.0, 0.0, 0.0, 0.0};    // on the ground (3) and the contact count
  };
  void begin_step(int vflag);
  // Atom i's ground force into fi, its contacts' virial (6, when evflag) into virial.
  void visit_contacts(int i, double *fi, ContactSums &sums, double *virial) const;
  void add_sums(const ContactSums &sums);
  void gather_sums();
};

}    // namespace LAMMPS_NS

#endif
#endif
