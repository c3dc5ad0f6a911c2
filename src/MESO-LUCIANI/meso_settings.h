/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: the settings the pair style, the bond style and the ground fix
   share ("dtcheck POLICY [WARN ERROR] [every N]", "crossing off|resolved",
   "kernel auto|general", "size type|radius"), each style accepting its own
   subset.  One owner parses them, says them back as an input would give
   them, and writes and reads them as one tagged, versioned restart record.
------------------------------------------------------------------------- */

#ifndef LMP_MESO_SETTINGS_H
#define LMP_MESO_SETTINGS_H

#include "meso_timestep_check.h"

#include <cstdio>
#include <string>
#include <utility>

namespace LAMMPS_NS {

class MesoSettings {
 public:
  // The keywords, as a style's accepted set.
  enum Keyword { DTCHECK = 1, EVERY = 2, CROSSING = 4, KERNEL = 8, SIZE = 16 };
  // What the restart files of MESO-LUCIANI before the versioned record held in their place,
  // which read_restart still reads: the pair style's (int policy, double WARN, double ERROR,
  // int crossing, int size) and the bond style's (four doubles: policy WARN ERROR crossing).
  enum Layout { PAIR_BEFORE_VERSIONS, BOND_BEFORE_VERSIONS };
  static constexpr int VERSION = 1;

  // `style` names the style (or the fix and its ID) in every message.
  MesoSettings(std::string style, int accepted) : style(std::move(style)), accepted(accepted) {}

  // The time-step advice: the policy, its WARN and ERROR fractions and `every` live here.
  MesoTimestepCheck dtcheck;
  bool crossing_resolved = false;    // "crossing resolved"
  bool general_kernel = false;       // "kernel general": always all effects
  bool size_by_radius = false;       // "size radius": an atom's radius sets its apparent size

  // Reads the keyword at arg[iarg] and its values; returns the index after them, or iarg
  // itself when arg[iarg] is not one of the accepted keywords (the style says what it takes).
  int parse(class LAMMPS *lmp, int narg, char **arg, int iarg);
  // The accepted keywords for an error message: "'dtcheck', 'crossing' and 'size'".
  std::string accepted_keywords() const;
  // The accepted settings as an input would give them: "dtcheck warn 0.5 1 crossing off".
  std::string describe() const;

  // One record: an 8-byte tag, the version, then every setting, accepted or not.
  void write_restart(FILE *fp) const;
  // Rank 0 reads (from a file of this version, or of the layout before versions); every rank
  // gets the settings.  A record of a newer version stops with an error that names it.
  void read_restart(class LAMMPS *lmp, FILE *fp, Layout before_versions);

 private:
  std::string style;
  int accepted;
  void parse_dtcheck(class LAMMPS *lmp, int narg, char **arg, int &iarg);
};

}    // namespace LAMMPS_NS

#endif
