/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: bond_style meso/visco-elastic, Luciani's permanent
   visco-(plasto-)elastic links (Graphicon 2000, section 4.1), breakable.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS
// clang-format off
BondStyle(meso/visco-elastic,BondMesoViscoElastic);
// clang-format on
#else

#ifndef LMP_BOND_MESO_VISCO_ELASTIC_H
#define LMP_BOND_MESO_VISCO_ELASTIC_H

#include "bond.h"
#include "meso_settings.h"

#include <memory>

namespace MesoLuciani {
struct BondCoeff;
}

namespace LAMMPS_NS {

class BondMesoViscoElastic : public Bond {
 public:
  BondMesoViscoElastic(class LAMMPS *);
  ~BondMesoViscoElastic() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  void *extract(const char *, int &) override;

 protected:
  // Per bond type; k, d0 and z are separate arrays so that fix adapt can ramp them.
  double *k, *d0, *z;
  struct Coeffs;    // per bond type; in the .cpp, so that meso_law.h stays out of style_bond.h
  std::unique_ptr<Coeffs> coeffs;
  bool any_breakable, any_plastic, any_viscous;
  class FixMesoBondState *state;
  // dtcheck and crossing ("crossing resolved": a bond breaks within its step)
  MesoSettings setting;
  void report_timestep();
  bigint broken_at_special_build;

  void allocate();
  void refresh_flags();
  void find_or_create_state();
  MesoLuciani::BondCoeff coeff_in_force(int type) const;
  int slot_of(int i, tagint partner) const;
  double *rest_slot(int i, int j, int type);
  void break_bond(int i1, int i2);
};

}    // namespace LAMMPS_NS

#endif
#endif
