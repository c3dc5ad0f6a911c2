/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

#include "pair_meso_visco_elastic_kokkos.h"
#include "meso_kokkos_table.h"
#include "meso_law.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "neigh_list_kokkos.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <string>
#include <type_traits>

using namespace LAMMPS_NS;

namespace {

// The pair loop for one atom of the list: the plain style's kernel (pair_meso_visco_elastic_
// kernel.h) with Kokkos views, scatter access for the forces of half lists, and the
// energy and virial reduced in EV_FLOAT.  A functor of its own rather than the style (the
// style holds host-only members that cannot be copied to a device).
template <class DeviceType, int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG, int EFFECTS>
struct MesoPairKernel {
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;
  using KKDeviceType = typename KKDevice<DeviceType>::value;
  using DUP = NeedDup_v<NEIGHFLAG, DeviceType>;
  static constexpr bool HALF_LIST = NEIGHFLAG != FULL;

  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_int_1d_randomread type;
  typename AT::t_tagint_1d_randomread tag;
  typename AT::t_float_1d_randomread radius;
  typename AT::t_neighbors_2d neighbors;
  typename AT::t_int_1d_randomread ilist, numneigh;
  KKScatterView<F_FLOAT *[3], typename DAT::t_f_array::array_layout, KKDeviceType, KKScatterSum,
                DUP>
      dup_f;
  KKScatterView<E_FLOAT *, typename DAT::t_efloat_1d::array_layout, KKDeviceType, KKScatterSum, DUP>
      dup_eatom;
  KKScatterView<F_FLOAT *[6], typename DAT::t_virial_array::array_layout, KKDeviceType,
                KKScatterSum, DUP>
      dup_vatom;
  MesoLuciani::TableView table;
  double special_lj[4];
  double half_dt;
  int nlocal, dimension;
  int eflag_global, eflag_atom, vflag_global, vflag_atom;

  KOKKOS_INLINE_FUNCTION void operator()(const int ii) const
  {
    EV_FLOAT ev;
    (*this)(ii, ev);
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int ii, EV_FLOAT &ev) const
  {
    constexpr bool HAS_ELASTIC = (EFFECTS & MesoLuciani::ELASTIC) != 0;
    constexpr bool HAS_VISCOUS = (EFFECTS & MesoLuciani::VISCOUS) != 0;
    constexpr bool IS_SIZED = (EFFECTS & MesoLuciani::SIZED) != 0;
    auto a_f = dup_f.template access<AtomicDup_v<NEIGHFLAG, DeviceType>>();
    const int i = ilist(ii);
    const double xi = x(i, 0), yi = x(i, 1), zi = x(i, 2);
    const double radius_i = IS_SIZED ? radius(i) : 0.0;
    const MesoLuciani::PackedPair *const row = &table.pairs[type(i) * table.stride];
    const int jnum = numneigh(i);
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      int j = neighbors(i, jj);
      const int special = j >> SBBITS & 3;
      j &= NEIGHMASK;

      MesoLuciani::Contact c;
      c.del[0] = xi - x(j, 0);
      c.del[1] = yi - x(j, 1);
      c.del[2] = zi - x(j, 2);
      c.rsq = c.del[0] * c.del[0] + c.del[1] * c.del[1] + c.del[2] * c.del[2];
      const MesoLuciani::PackedPair &p = row[type(j)];
      const double s = IS_SIZED ? radius_i + radius(j) : 1.0;
      if (!MesoLuciani::within_reach<EFFECTS>(p, c.rsq, s, table.margin)) continue;

      double dv[3] = {0.0, 0.0, 0.0};
      if (HAS_VISCOUS) {
        dv[0] = v(i, 0) - v(j, 0);
        dv[1] = v(i, 1) - v(j, 1);
        dv[2] = v(i, 2) - v(j, 2);
      }
      double viscous;
      double fmag = MesoLuciani::evaluate_contact<EFFECTS>(
          table, p, c, dv, s, half_dt, MesoLuciani::atom_pair_fallback(tag, i, j, dimension),
          viscous);
      if (special) fmag *= special_lj[special];

      const double fpair = -fmag * c.scale;
      const double fx = fpair * c.dir[0], fy = fpair * c.dir[1], fz = fpair * c.dir[2];
      fxi += fx;
      fyi += fy;
      fzi += fz;
      const bool to_j = HALF_LIST && (NEWTON_PAIR || j < nlocal);
      if (to_j) {
        a_f(j, 0) -= fx;
        a_f(j, 1) -= fy;
        a_f(j, 2) -= fz;
      }
      if (EVFLAG) tally(ev, i, j, to_j, p, c, s, special, fx, fy, fz);
    }
    a_f(i, 0) += fxi;
    a_f(i, 1) += fyi;
    a_f(i, 2) += fzi;
  }

  // As Pair::ev_tally_xyz: a half list's pair is counted once (newton on) or half for each
  // local atom; a full list's, seen from both atoms, half each time.
  KOKKOS_INLINE_FUNCTION void tally(EV_FLOAT &ev, int i, int j, bool to_j,
                                    const MesoLuciani::PackedPair &p, const MesoLuciani::Contact &c,
                                    double s, int special, double fx, double fy, double fz) const
  {
    const double share = HALF_LIST ? (NEWTON_PAIR ? 1.0 : 0.5 * (1.0 + (j < nlocal ? 1.0 : 0.0)))
                                   : 0.5;
    if (eflag_global || eflag_atom) {
      const double factor = special ? special_lj[special] : 1.0;
      const double evdwl = (EFFECTS & MesoLuciani::ELASTIC)
          ? MesoLuciani::contact_energy<EFFECTS>(table, p, c, s, factor)
          : 0.0;
      if (eflag_global) ev.evdwl += share * evdwl;
      if (eflag_atom) {
        auto a_eatom = dup_eatom.template access<AtomicDup_v<NEIGHFLAG, DeviceType>>();
        a_eatom[i] += 0.5 * evdwl;
        if (to_j) a_eatom[j] += 0.5 * evdwl;
      }
    }
    if (vflag_global || vflag_atom) {
      const double w[6] = {c.del[0] * fx, c.del[1] * fy, c.del[2] * fz,
                           c.del[0] * fy, c.del[0] * fz, c.del[1] * fz};
      if (vflag_global)
        for (int k = 0; k < 6; k++) ev.v[k] += share * w[k];
      if (vflag_atom) {
        auto a_vatom = dup_vatom.template access<AtomicDup_v<NEIGHFLAG, DeviceType>>();
        for (int k = 0; k < 6; k++) {
          a_vatom(i, k) += 0.5 * w[k];
          if (to_j) a_vatom(j, k) += 0.5 * w[k];
        }
      }
    }
  }
};

}    // namespace

template <class DeviceType>
struct PairMesoViscoElasticKokkos<DeviceType>::DeviceTable : MesoDeviceTable<DeviceType> {
  // The per-thread copies of f that half lists on threads need (Kokkos's OpenMP backend):
  // kept from step to step, as allocating them anew each step costs more than the pair loop
  // on a large, sparse system (bench/throughput/run.py, the 1M pile).
  KKScatterView<F_FLOAT *[3], typename DAT::t_f_array::array_layout,
                typename KKDevice<DeviceType>::value, KKScatterSum,
                NeedDup_v<HALFTHREAD, DeviceType>>
      dup_f;
};

template <class DeviceType>
PairMesoViscoElasticKokkos<DeviceType>::PairMesoViscoElasticKokkos(LAMMPS *lmp) :
    PairMesoViscoElastic(lmp), device_table(new DeviceTable)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read =
      X_MASK | V_MASK | F_MASK | TYPE_MASK | TAG_MASK | RADIUS_MASK | ENERGY_MASK | VIRIAL_MASK;
  datamask_modify = F_MASK | ENERGY_MASK | VIRIAL_MASK;
  // the virial is tallied pair by pair, with half and full lists alike
  no_virial_fdotr_compute = 1;
}

template <class DeviceType> PairMesoViscoElasticKokkos<DeviceType>::~PairMesoViscoElasticKokkos()
{
  if (copymode) return;
  memoryKK->destroy_kokkos(k_eatom, eatom);
  memoryKK->destroy_kokkos(k_vatom, vatom);
  eatom = nullptr;
  vatom = nullptr;
}

template <class DeviceType> void PairMesoViscoElasticKokkos<DeviceType>::init_style()
{
  PairMesoViscoElastic::init_style();
  neighflag = lmp->kokkos->neighflag;
  auto request = neighbor->find_request(this);
  request->set_kokkos_host(std::is_same<DeviceType, LMPHostType>::value &&
                           !std::is_same<DeviceType, LMPDeviceType>::value);
  request->set_kokkos_device(std::is_same<DeviceType, LMPDeviceType>::value);
  if (neighflag == FULL) request->enable_full();
}

// The packed table on the device: copied when it was rebuilt, not at every step.
template <class DeviceType> void PairMesoViscoElasticKokkos<DeviceType>::upload_table()
{
  const MesoLuciani::PackedTable &t = packed_table();
  if (table_version == uploaded_version) return;
  device_table->upload(t, "meso/visco-elastic/kk");
  uploaded_version = table_version;
}

// The checks and the network advice of prepare_compute() read the host's atoms: brought up
// to date on the steps that run them (at list rebuilds, and when the network is checked).
template <class DeviceType> void PairMesoViscoElasticKokkos<DeviceType>::sync_for_host_checks()
{
  if (neighbor->ago == 0 || setting.dtcheck.network_due(lmp))
    atomKK->sync(Host,
                 X_MASK | V_MASK | TYPE_MASK | TAG_MASK | MASK_MASK | RADIUS_MASK | RMASS_MASK);
}

// CommKokkos sends a pair's forward messages from the device unless the pair runs on the host;
// the network's vectors are host arrays, sent as the plain style sends them.
template <class DeviceType> void PairMesoViscoElasticKokkos<DeviceType>::network_forward_comm()
{
  const ExecutionSpace space = execution_space;
  execution_space = Host;
  PairMesoViscoElastic::network_forward_comm();
  execution_space = space;
}

// The network advice and compute meso/contacts on the host, from a host copy of the Kokkos
// list: they run at setup and every N steps, so one copy of the list then costs less than
// kernels of their own and their reverse communication on the device.
template <class DeviceType>
PairMesoViscoElastic::HostList PairMesoViscoElasticKokkos<DeviceType>::host_list()
{
  auto k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  auto ilist = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k_list->d_ilist);
  auto numneigh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k_list->d_numneigh);
  auto neighbors = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k_list->d_neighbors);
  const int inum = list->inum;
  const int rows = int(numneigh.extent(0));
  host_ilist.assign(ilist.data(), ilist.data() + inum);
  host_numneigh.assign(rows, 0);
  size_t total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh(ilist(ii));
  host_entries.resize(total);
  host_rows.assign(rows, nullptr);
  size_t at = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist(ii);
    host_numneigh[i] = numneigh(i);
    host_rows[i] = host_entries.data() + at;
    for (int jj = 0; jj < numneigh(i); jj++) host_entries[at++] = neighbors(i, jj);
  }
  return HostList{inum, host_ilist.data(), host_numneigh.data(), host_rows.data(),
                  neighflag != FULL};
}

template <class DeviceType>
void PairMesoViscoElasticKokkos<DeviceType>::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag, 0);
  if (eflag_atom) {
    memoryKK->destroy_kokkos(k_eatom, eatom);
    memoryKK->create_kokkos(k_eatom, eatom, maxeatom, "pair:eatom");
  }
  if (vflag_atom) {
    memoryKK->destroy_kokkos(k_vatom, vatom);
    memoryKK->create_kokkos(k_vatom, vatom, maxvatom, "pair:vatom");
  }
  sync_for_host_checks();
  prepare_compute();
  upload_table();

  atomKK->sync(execution_space, datamask_read);
  if (eflag || vflag)
    atomKK->modified(execution_space, datamask_modify);
  else
    atomKK->modified(execution_space, F_MASK);

  EV_FLOAT ev;
  if (neighflag == FULL)
    ev = evflag ? launch_effects<FULL, 0, 1>() : launch_effects<FULL, 0, 0>();
  else if (neighflag == HALFTHREAD)
    ev = force->newton_pair
        ? (evflag ? launch_effects<HALFTHREAD, 1, 1>() : launch_effects<HALFTHREAD, 1, 0>())
        : (evflag ? launch_effects<HALFTHREAD, 0, 1>() : launch_effects<HALFTHREAD, 0, 0>());
  else
    ev = force->newton_pair
        ? (evflag ? launch_effects<HALF, 1, 1>() : launch_effects<HALF, 1, 0>())
        : (evflag ? launch_effects<HALF, 0, 1>() : launch_effects<HALF, 0, 0>());

  if (eflag_global) eng_vdwl += ev.evdwl;
  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (eflag_atom) {
    k_eatom.template modify<DeviceType>();
    k_eatom.template sync<LMPHostType>();
  }
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.template sync<LMPHostType>();
  }
}

// The same choice of kernel as the plain style's run_kernel(): the fewest effects.
template <class DeviceType>
template <int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG>
EV_FLOAT PairMesoViscoElasticKokkos<DeviceType>::launch_effects()
{
  using namespace MesoLuciani;
  const int sized = setting.size_by_radius ? SIZED : 0;
  switch (effects | sized) {
    case ELASTIC:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC>();
    case VISCOUS:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, VISCOUS>();
    case ELASTIC | VISCOUS:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC | VISCOUS>();
    case ELASTIC | PIECEWISE:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC | PIECEWISE>();
    case VISCOUS | PIECEWISE:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, VISCOUS | PIECEWISE>();
    case ALL_EFFECTS:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ALL_EFFECTS>();
    case ALL_EFFECTS | CROSSING:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ALL_EFFECTS | CROSSING>();
    case ELASTIC | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC | SIZED>();
    case VISCOUS | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, VISCOUS | SIZED>();
    case ELASTIC | VISCOUS | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC | VISCOUS | SIZED>();
    case ELASTIC | PIECEWISE | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ELASTIC | PIECEWISE | SIZED>();
    case VISCOUS | PIECEWISE | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, VISCOUS | PIECEWISE | SIZED>();
    case ALL_EFFECTS | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ALL_EFFECTS | SIZED>();
    case ALL_EFFECTS | CROSSING | SIZED:
      return launch<NEIGHFLAG, NEWTON_PAIR, EVFLAG, ALL_EFFECTS | CROSSING | SIZED>();
    default:    // no pair interacts (0, PIECEWISE alone): nothing is even in the neighbour lists
      return EV_FLOAT();
  }
}

template <class DeviceType>
template <int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG, int EFFECTS>
EV_FLOAT PairMesoViscoElasticKokkos<DeviceType>::launch()
{
  using Kernel = MesoPairKernel<DeviceType, NEIGHFLAG, NEWTON_PAIR, EVFLAG, EFFECTS>;
  auto k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  typename ArrayTypes<DeviceType>::t_f_array f = atomKK->k_f.view<DeviceType>();
  Kernel k;
  k.x = atomKK->k_x.view<DeviceType>();
  k.v = atomKK->k_v.view<DeviceType>();
  k.type = atomKK->k_type.view<DeviceType>();
  k.tag = atomKK->k_tag.view<DeviceType>();
  k.radius = atomKK->k_radius.view<DeviceType>();
  k.neighbors = k_list->d_neighbors;
  k.ilist = k_list->d_ilist;
  k.numneigh = k_list->d_numneigh;
  auto d_eatom = k_eatom.template view<DeviceType>();
  auto d_vatom = k_vatom.template view<DeviceType>();
  if constexpr (std::is_same<typename Kernel::DUP, KKScatterDuplicated>::value &&
                std::is_same<NeedDup_v<HALFTHREAD, DeviceType>, KKScatterDuplicated>::value) {
    auto &dup_f = device_table->dup_f;
    if (!dup_f.is_allocated() || dup_f.subview().extent(0) != f.extent(0))
      dup_f = Kokkos::Experimental::create_scatter_view<KKScatterSum, KKScatterDuplicated>(f);
    else
      dup_f.reset_except(f);
    k.dup_f = dup_f;
  } else {
    k.dup_f = Kokkos::Experimental::create_scatter_view<KKScatterSum, typename Kernel::DUP>(f);
  }
  k.dup_eatom =
      Kokkos::Experimental::create_scatter_view<KKScatterSum, typename Kernel::DUP>(d_eatom);
  k.dup_vatom =
      Kokkos::Experimental::create_scatter_view<KKScatterSum, typename Kernel::DUP>(d_vatom);
  k.table = device_table->view;
  for (int s = 0; s < 4; s++) k.special_lj[s] = force->special_lj[s];
  k.half_dt = 0.5 * update->dt;
  k.nlocal = atom->nlocal;
  k.dimension = domain->dimension;
  k.eflag_global = eflag_global;
  k.eflag_atom = eflag_atom;
  k.vflag_global = vflag_global;
  k.vflag_atom = vflag_atom;

  EV_FLOAT ev;
  const int inum = list->inum;
  if (EVFLAG)
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, inum), k, ev);
  else
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, inum), k);
  if (std::is_same<typename Kernel::DUP, Kokkos::Experimental::ScatterDuplicated>::value) {
    Kokkos::Experimental::contribute(f, k.dup_f);
    if (eflag_atom) Kokkos::Experimental::contribute(d_eatom, k.dup_eatom);
    if (vflag_atom) Kokkos::Experimental::contribute(d_vatom, k.dup_vatom);
  }
  return ev;
}

namespace LAMMPS_NS {
template class PairMesoViscoElasticKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairMesoViscoElasticKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
