/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: the time-step advice shared by the pair style, the bond style
   and the ground fix: the report of dt against the critical step under the
   "dtcheck" policy (MesoSettings parses it), and the warning about laws that
   no step integrates faithfully.
------------------------------------------------------------------------- */

#ifndef LMP_MESO_TIMESTEP_CHECK_H
#define LMP_MESO_TIMESTEP_CHECK_H

#include "pointers.h"

#include <string>
#include <vector>

namespace MesoLuciani {
struct PairLaw;
}

namespace LAMMPS_NS {

class MesoTimestepCheck {
 public:
  enum Policy { NO = 0, WARN = 1, ERROR = 2 };
  int policy = WARN;
  double warn_fraction = 0.5;     // warn above this fraction of dt_c
  double error_fraction = 1.0;    // the run is unstable above this fraction of dt_c

  int every = 0;    // "every N": the pair style checks its contact network every N steps too
  // (MesoSettings parses these four, and writes and reads them in restart files.)

  // The limits a style reports, each said when it is news: the two-body one from the
  // coefficients, and the contact network's from the contacts in force (pair style).
  enum Limit { TWO_BODY = 0, NETWORK = 1 };

  // Prints (rank 0) the smallest critical time step, where it comes from and dt as a
  // fraction of it, whenever that is news, and applies the policy.  `style` names the style,
  // or the fix and its ID, that speaks.
  // `unlimited` says why there is no limit when dt_critical is infinite.
  void report(class LAMMPS *lmp, const char *style, double dt_critical, const std::string &origin,
              const std::string &unlimited = "no stiffness or viscosity", Limit limit = TWO_BODY);

  // Warns (rank 0) where `law` (of `what`: "pair 1 2", "the ground") is one that no time step
  // integrates faithfully: a net negative stiffness, or a force that jumps at a threshold.
  static void warn_about_energy(class LAMMPS *lmp, const char *style, const std::string &what,
                                const MesoLuciani::PairLaw &law);

  // True, on all ranks alike, in a force evaluation of a run right after atoms came or went
  // (fix pour, fix deposit, fix evaporate, lost atoms): the advice must be made again, from
  // the atoms now there, before the step they would take with a dt that is too large.
  // Asked only on reneighbouring steps, when atoms can change, and costs nothing otherwise.
  bool atoms_changed(class LAMMPS *lmp);
  // Whether the pair style checks its contact network on this step: at the setup of a run,
  // and every N steps of it under "every N"; never in a minimization or under "dtcheck no".
  bool network_due(class LAMMPS *lmp) const;

  // The group bits of the atoms that forces move: those of every time-integrating fix but
  // fix move, which prescribes the motion (a wall it turns has, for the advice, an infinite
  // mass).  With no integrator at all (a run 0 made to see the advice), every atom's.
  static int moving_groupbits(class LAMMPS *lmp);
  // The smallest atom mass: per type or per atom (rmass), over `groupbit`'s atoms on all ranks.
  static double smallest_mass(class LAMMPS *lmp, int groupbit);
  // The same per atom type (index 1..ntypes); infinite for a type with no atoms in the group.
  static std::vector<double> smallest_mass_per_type(class LAMMPS *lmp, int groupbit);

 private:
  struct Reported {
    double dt = -1.0, critical = -1.0;
    int level = -1;
  } reported[2];                   // what each Limit last said
  double checked_natoms = -1.0;    // atoms in the system when the advice was last made
};

}    // namespace LAMMPS_NS

#endif
