/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: pair_style meso/visco-elastic/kk, the KOKKOS package's
   variant: the pair loop on the device (or on the host's threads), every
   contact through meso_law.h's evaluate_contact, with the packed table copied
   to the device each time it is rebuilt (pair_coeff, fix adapt).  What the
   plain style does around the loop (settings, restart, data files, single(),
   the time-step advice and its checks) is inherited unchanged and runs on the
   host.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(meso/visco-elastic/kk,PairMesoViscoElasticKokkos<LMPDeviceType>);
PairStyle(meso/visco-elastic/kk/device,PairMesoViscoElasticKokkos<LMPDeviceType>);
PairStyle(meso/visco-elastic/kk/host,PairMesoViscoElasticKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_PAIR_MESO_VISCO_ELASTIC_KOKKOS_H
#define LMP_PAIR_MESO_VISCO_ELASTIC_KOKKOS_H

#include "kokkos_type.h"
#include "pair_kokkos.h"
#include "pair_meso_visco_elastic.h"

#include <memory>
#include <vector>

namespace LAMMPS_NS {

template <class DeviceType> class PairMesoViscoElasticKokkos : public PairMesoViscoElastic {
 public:
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;

  PairMesoViscoElasticKokkos(class LAMMPS *);
  ~PairMesoViscoElasticKokkos() override;
  void compute(int, int) override;
  void init_style() override;

 protected:
  int neighflag;
  // The packed table on the device (defined in the .cpp, so that meso_law.h stays out of the
  // style_pair.h that LAMMPS includes in every file), and the table_version it was copied from.
  struct DeviceTable;
  std::unique_ptr<DeviceTable> device_table;
  int uploaded_version = -1;
  void upload_table();

  DAT::tdual_efloat_1d k_eatom;
  DAT::tdual_virial_array k_vatom;

  HostList host_list() override;
  void network_forward_comm() override;
  // the host copy host_list() hands out: each atom's neighbours, one row after another
  std::vector<int> host_ilist, host_numneigh, host_entries;
  std::vector<int *> host_rows;
  void sync_for_host_checks();

  template <int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG, int EFFECTS> EV_FLOAT launch();
  template <int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG> EV_FLOAT launch_effects();
};

}    // namespace LAMMPS_NS

#endif
#endif
