/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: the per-bond state of bond_style meso/visco-elastic.
   An internal fix the bond style creates (ID MESO_BOND_STATE): it keeps the
   plastic rest length of every bond slot of every atom, moves it with its atom
   between ranks and into restart files, and counts the bonds that broke
   (its global scalar, f_MESO_BOND_STATE, is that count).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(MESO_BOND_STATE,FixMesoBondState);
// clang-format on
#else

#ifndef LMP_FIX_MESO_BOND_STATE_H
#define LMP_FIX_MESO_BOND_STATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixMesoBondState : public Fix {
 public:
  FixMesoBondState(class LAMMPS *, int, char **);
  ~FixMesoBondState() override;
  int setmask() override;
  void init() override;
  void end_of_step() override;
  void post_run() override;
  double compute_scalar() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;

  // The rest length of slot m of atom i, whose partner has ID `partner`: the stored one if
  // the slot's state belongs to that partner, else `fresh` (and the slot now belongs to it).
  double &rest_length(int i, int m, double partner, double fresh);
  // Drops slot m of local atom i (its bond, its type and its state), keeping the order.
  void remove_slot(int i, int m);
  // A bond broke on this rank; `count` says whether this rank is the one that counts it.
  void bond_broke(bool count) { broken_here += count ? 1 : 0; }
  bigint broken() const { return broken_total; }
  // Whether any bond type can break; if none can, no step needs the count's allreduce.
  void set_breakable(bool flag) { breakable = flag; }

 private:
  int slots;           // atom->bond_per_atom when the fix was made
  double **partner;    // per slot: the partner ID its state belongs to (0: none)
  double **rest;       // per slot: the current rest length
  int allocated_rows;
  bool breakable;
  bigint broken_here;     // broken on this rank since the last end_of_step
  bigint broken_total;    // all ranks, all time (kept in restart files)
  void account_broken();
};

}    // namespace LAMMPS_NS

#endif
#endif
