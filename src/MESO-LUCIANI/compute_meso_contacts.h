/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: compute meso/contacts, per-atom counts of elastic contacts
   and viscous links (Luciani 2000, section 5.1.6: elastic confinement and
   viscous cohesion).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(meso/contacts,ComputeMesoContacts);
// clang-format on
#else

#ifndef LMP_COMPUTE_MESO_CONTACTS_H
#define LMP_COMPUTE_MESO_CONTACTS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeMesoContacts : public Compute {
 public:
  ComputeMesoContacts(class LAMMPS *, int, char **);
  ~ComputeMesoContacts() override;
  void init() override;
  void compute_peratom() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 private:
  int nmax;
  double **contacts;    // per atom: [0] elastic contacts, [1] viscous links
  class PairMesoViscoElastic *pair;
};

}    // namespace LAMMPS_NS

#endif
#endif
