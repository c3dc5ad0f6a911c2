/* -*- c++ -*- -------------------------------------------------------------
   MESO-LUCIANI: the few LAMMPS APIs that changed after 29Sep2021, in one place.
   LAMMPS_VERSION_NUMBER exists only in newer trees; 29Sep2021 takes the #else branches,
   which are the only ones built and tested here.  The newer branches follow LAMMPS's
   documented API and are untested (no newer tree is reachable from this project's machines).
------------------------------------------------------------------------- */

#ifndef LMP_MESO_LAMMPS_COMPAT_H
#define LMP_MESO_LAMMPS_COMPAT_H

#include "domain.h"
#include "comm.h"
#include "neighbor.h"
#include "region.h"

#include <string>

namespace LAMMPS_NS {
namespace MesoCompat {

// A default half neighbour list for a pair style (`instance` is Pair::instance_me).
template <class PairType>
inline void request_half_list(Neighbor *neighbor, PairType *pair, int instance)
{
#if defined(LAMMPS_VERSION_NUMBER) && LAMMPS_VERSION_NUMBER >= 20220324
  (void) instance;
  neighbor->add_request(pair);
#else
  neighbor->request(pair, instance);
#endif
}

// Sum a compute's ghost-atom values into their owners (Compute::pack/unpack_reverse_comm).
template <class ComputeType> inline void reverse_comm_compute(Comm *comm, ComputeType *compute)
{
#if defined(LAMMPS_VERSION_NUMBER) && LAMMPS_VERSION_NUMBER >= 20220324
  comm->reverse_comm(compute);
#else
  comm->reverse_comm_compute(compute);
#endif
}

// The region with this ID, or nullptr.
inline Region *find_region(Domain *domain, const std::string &id)
{
#if defined(LAMMPS_VERSION_NUMBER) && LAMMPS_VERSION_NUMBER >= 20220324
  return domain->get_region_by_id(id);
#else
  const int index = domain->find_region(id);
  return index < 0 ? nullptr : domain->regions[index];
#endif
}

} // namespace MesoCompat
} // namespace LAMMPS_NS

#endif
