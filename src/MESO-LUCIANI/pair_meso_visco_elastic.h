/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: pair_style meso/visco-elastic, Luciani's thresholded
   visco-elastic interaction (Graphicon 2000, sections 3.2 and 5).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(meso/visco-elastic,PairMesoViscoElastic);
// clang-format on
#else

#ifndef LMP_PAIR_MESO_VISCO_ELASTIC_H
#define LMP_PAIR_MESO_VISCO_ELASTIC_H

#include "meso_settings.h"
#include "pair.h"

#include <memory>
#include <vector>

namespace MesoLuciani {
struct PairLaw;
struct TableView;
class PackedTable;
}    // namespace MesoLuciani

namespace LAMMPS_NS {

class PairMesoViscoElastic : public Pair {
 public:
  PairMesoViscoElastic(class LAMMPS *);
  ~PairMesoViscoElastic() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void reinit() override;
  void setup() override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // The law in force for a type pair (after mixing and fix adapt), for computes that
  // classify neighbours by it.
  const MesoLuciani::PairLaw &law_in_force(int itype, int jtype);
  // What the thresholds of atoms i and j are multiplied by: 1, or under "size radius" the sum
  // of their radii (a law's distances are then ratios of the contact distance).
  double threshold_scale(int i, int j) const;
  // The neighbour list of the last force evaluation as host arrays, for the host loops around
  // the kernel (the network advice, compute meso/contacts); `half`: each pair is listed once.
  // The KOKKOS variant copies its device list here.
  struct HostList {
    int inum;
    const int *ilist, *numneigh;
    int *const *firstneigh;
    bool half;
  };
  virtual HostList host_list();

 protected:
  // What pair_coeff said and what is in force after mixing and fix adapt, per type pair,
  // and the packed table the kernels read.  Defined in the .cpp, so that meso_law.h stays
  // out of the style_pair.h that LAMMPS includes in every file.
  struct Laws;
  std::unique_ptr<Laws> laws;
  bool table_stale;
  int table_version = 0;    // counts the rebuilds of the packed table (KOKKOS uploads each)
  const MesoLuciani::PackedTable &packed_table();
  // dtcheck, kernel, crossing and size: parsed, said and kept in restart files by one owner
  MesoSettings setting;

  // Four-parameter values per type pair, exposed through extract() so that
  // fix adapt can ramp them.  NaN marks a piecewise pair, which adapt cannot ramp.
  double **K, **Z, **De, **Dv;

  void allocate();
  size_t index(int i, int j) const;
  MesoLuciani::PairLaw current_law(int i, int j);
  void store_coeff(int i, int j, const MesoLuciani::PairLaw &law);
  bool held_mixed(int i, int j) const;
  void hold_mixed(int i, int j, const MesoLuciani::PairLaw &law);
  void refresh_table();
  void check_data_lines();
  void advise_timestep(bool masses_changed);
  bool excluded_types(int i, int j) const;
  // The contact network's limit, from the contacts in force now (Lanczos vectors per atom).
  double **network = nullptr;
  void advise_network();
  void apply_network(const HostList &pairs, double *contacts);
  // The vectors' values on ghost atoms (the KOKKOS variant sends them from the host).
  virtual void network_forward_comm();
  void warn_about_energy(int i, int j, const MesoLuciani::PairLaw &law);
  void require_ghost_velocities();

  // The effects the kernel is compiled with (MesoLuciani::EffectFlag); init picks the fewest
  // the coefficients need.
  int effects;
  double crossing_margin;    // how much the cutoff is widened for it: half the neighbour skin
  bool crossing_warned;      // an atom moved more than the margin in one step (said once)
  void check_crossing_margin();
  bool neighbor_warned = false;    // the lists may miss contacts at these speeds (said once)
  void check_neighbor_settings();
  // Under "size radius", the largest radius of each type the neighbour lists were built for:
  // of the atoms at init and of what fix pour and fix deposit will insert.
  std::vector<double> largest_radius;
  void find_largest_radii();
  void check_radii();
  bool zero_radius_warned = false;    // atoms of radius 0 under size radius (said once a run)
  // Atoms of one type with different radii under size type, which ignores them (said once);
  // the atom count it last looked at.
  bool sizes_warned = false;
  double sizes_checked_natoms = -1.0;
  void check_sizes_ignored();

  // The force evaluation (pair_meso_visco_elastic_kernel.h): what precedes the pair loop, and
  // the loop over list entries [iifrom, iito) into the force array f (3 per atom), tallying
  // energy and virial through `tally` (ev_tally_xyz here, a thread's tally in /omp).
  void prepare_compute();
  MesoLuciani::TableView table_view() const;
  struct SerialTally;
  template <class Tally> void run_kernel(int iifrom, int iito, double *f, const Tally &tally);
  template <int EVFLAG, int NEWTON_PAIR, int SIZE_FLAG, class Tally>
  void eval_dispatch(int iifrom, int iito, double *f, const Tally &tally);
  template <int EVFLAG, int NEWTON_PAIR, int EFFECTS, class Tally>
  void eval(int iifrom, int iito, double *f, const Tally &tally);
};

}    // namespace LAMMPS_NS

#endif
#endif
