/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

#include "fix_meso_ground_kokkos.h"
#include "meso_ground_lattice.h"
#include "meso_kokkos_table.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "update.h"

#include <string>
#include <type_traits>
#include <utility>

using namespace LAMMPS_NS;

namespace {

// What the walks of all atoms add up to (the reduction's value).
struct GroundSumsKK {
  double energy, dissipated;
  double force[4];
  KOKKOS_INLINE_FUNCTION GroundSumsKK() : energy(0.0), dissipated(0.0)
  {
    for (int k = 0; k < 4; k++) force[k] = 0.0;
  }
  KOKKOS_INLINE_FUNCTION void operator+=(const GroundSumsKK &other)
  {
    energy += other.energy;
    dissipated += other.dissipated;
    for (int k = 0; k < 4; k++) force[k] += other.force[k];
  }
};

template <class DeviceType> struct GroundKernel {
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef GroundSumsKK value_type;

  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_f_array f;
  typename AT::t_int_1d_randomread mask;
  Kokkos::View<double *[3], DeviceType> ground_force;
  Kokkos::View<double *[6], DeviceType> virial;
  MesoLuciani::GroundWalk walk;
  MesoLuciani::TableView table;
  int groupbit;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, GroundSumsKK &sums) const
  {
    double fi[3] = {0.0, 0.0, 0.0};
    double w[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (mask(i) & groupbit) {
      const double xi[3] = {x(i, 0), x(i, 1), x(i, 2)};
      const double vi[3] = {v(i, 0), v(i, 1), v(i, 2)};
      MesoLuciani::visit_ground(walk, table, xi, vi, MesoLuciani::EveryPoint(), fi, sums, w);
      for (int k = 0; k < 3; k++) f(i, k) += fi[k];
    }
    for (int k = 0; k < 3; k++) ground_force(i, k) = fi[k];
    if (walk.virial)
      for (int k = 0; k < 6; k++) virial(i, k) = w[k];
  }
};

}    // namespace

template <class DeviceType> struct FixMesoGroundKokkos<DeviceType>::DeviceData {
  MesoDeviceTable<DeviceType> table;
  Kokkos::View<double *[3], DeviceType> ground_force;
  Kokkos::View<double *[6], DeviceType> virial;
};

template <class DeviceType>
FixMesoGroundKokkos<DeviceType>::FixMesoGroundKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixMesoGround(lmp, narg, arg), device(new DeviceData)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | F_MASK | MASK_MASK;
  datamask_modify = F_MASK;
  // the ground's law is fixed when the fix is defined: its table goes to the device once
  device->table.upload(packed_table(), "meso/ground/kk");
}

template <class DeviceType> FixMesoGroundKokkos<DeviceType>::~FixMesoGroundKokkos() = default;

// The count of atoms gone through the ground reads their positions on the host: before an
// exchange (a reneighbouring step) and on the steps that sum it, not every step.
template <class DeviceType> void FixMesoGroundKokkos<DeviceType>::pre_exchange()
{
  atomKK->sync(Host, X_MASK | MASK_MASK);
  FixMesoGround::pre_exchange();
}

template <class DeviceType> void FixMesoGroundKokkos<DeviceType>::end_of_step()
{
  if (!summing_step()) return;
  atomKK->sync(Host, X_MASK | MASK_MASK);
  FixMesoGround::end_of_step();
}

template <class DeviceType> void FixMesoGroundKokkos<DeviceType>::post_force(int vflag)
{
  // A region is a host object: with one, the plain fix's walk runs on the host.
  if (region) {
    atomKK->sync(Host, datamask_read);
    FixMesoGround::post_force(vflag);
    atomKK->modified(Host, F_MASK);
    return;
  }
  // prepare_step() scans the velocities under crossing resolved, on the host
  if (setting.crossing_resolved) atomKK->sync(Host, V_MASK | MASK_MASK);
  begin_step(vflag);
  atomKK->sync(execution_space, datamask_read);

  const int nlocal = atom->nlocal;
  if (int(device->ground_force.extent(0)) < nlocal)
    device->ground_force =
        Kokkos::View<double *[3], DeviceType>("meso/ground/kk:force", atom->nmax);
  if (evflag && int(device->virial.extent(0)) < nlocal)
    device->virial = Kokkos::View<double *[6], DeviceType>("meso/ground/kk:virial", atom->nmax);

  GroundKernel<DeviceType> k;
  k.x = atomKK->k_x.view<DeviceType>();
  k.v = atomKK->k_v.view<DeviceType>();
  k.f = atomKK->k_f.view<DeviceType>();
  k.mask = atomKK->k_mask.view<DeviceType>();
  k.ground_force = device->ground_force;
  k.virial = device->virial;
  k.walk = ground_walk();
  k.table = device->table.view;
  k.groupbit = groupbit;
  GroundSumsKK sums;
  Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, nlocal), k, sums);
  atomKK->modified(execution_space, F_MASK);

  // the per-atom ground force (f_ID) and virial stay host arrays: copied back each step
  using HostForce = Kokkos::View<double *[3], Kokkos::LayoutRight, Kokkos::HostSpace,
                                 Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
  if (nlocal > 0)
    Kokkos::deep_copy(
        HostForce(ground_force[0], nlocal),
        Kokkos::subview(device->ground_force, std::make_pair(0, nlocal), Kokkos::ALL));
  if (evflag && nlocal > 0) {
    atomKK->sync(Host, MASK_MASK);
    auto virial = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device->virial);
    const int *mask = atom->mask;
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        double w[6] = {virial(i, 0), virial(i, 1), virial(i, 2),
                       virial(i, 3), virial(i, 4), virial(i, 5)};
        v_tally(i, w);
      }
  }
  ContactSums total;
  total.energy = sums.energy;
  total.dissipated = sums.dissipated;
  for (int d = 0; d < 4; d++) total.force[d] = sums.force[d];
  add_sums(total);
}

namespace LAMMPS_NS {
template class FixMesoGroundKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixMesoGroundKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
