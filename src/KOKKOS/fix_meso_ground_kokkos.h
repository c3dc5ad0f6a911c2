/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: fix meso/ground/kk, the ground contacts of the group's atoms
   in a Kokkos kernel: each atom's walk over the lattice points in reach
   (meso_ground_lattice.h, the plain fix's own), with the energy, the force on
   the ground, the contact count and the dissipation reduced on the device.
   The checks and the time-step advice stay the plain fix's, on the host.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(meso/ground/kk,FixMesoGroundKokkos<LMPDeviceType>);
FixStyle(meso/ground/kk/device,FixMesoGroundKokkos<LMPDeviceType>);
FixStyle(meso/ground/kk/host,FixMesoGroundKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_FIX_MESO_GROUND_KOKKOS_H
#define LMP_FIX_MESO_GROUND_KOKKOS_H

#include "fix_meso_ground.h"
#include "kokkos_type.h"

#include <memory>

namespace LAMMPS_NS {

template <class DeviceType> class FixMesoGroundKokkos : public FixMesoGround {
 public:
  FixMesoGroundKokkos(class LAMMPS *, int, char **);
  ~FixMesoGroundKokkos() override;
  void post_force(int) override;
  void pre_exchange() override;
  void end_of_step() override;

 protected:
  // The table and the per-atom results on the device (defined in the .cpp, so that
  // meso_law.h stays out of the style_fix.h that LAMMPS includes in every file).
  struct DeviceData;
  std::unique_ptr<DeviceData> device;
};

}    // namespace LAMMPS_NS

#endif
#endif
