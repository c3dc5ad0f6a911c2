/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: a packed table of the law (meso_law.h) in device memory, for
   the KOKKOS styles: the same three arrays, and the TableView their kernels
   read.
------------------------------------------------------------------------- */

#ifndef LMP_MESO_KOKKOS_TABLE_H
#define LMP_MESO_KOKKOS_TABLE_H

#include "kokkos_type.h"
#include "meso_law.h"

#include <string>

namespace LAMMPS_NS {

template <class DeviceType> struct MesoDeviceTable {
  Kokkos::View<MesoLuciani::PackedPair *, DeviceType> pairs;
  Kokkos::View<MesoLuciani::PieceRange *, DeviceType> ranges;
  Kokkos::View<MesoLuciani::PackedPiece *, DeviceType> pieces;
  MesoLuciani::TableView view;    // over the device arrays

  void upload(const MesoLuciani::PackedTable &t, const std::string &label)
  {
    copy(pairs, t.pairs, label + ":pairs");
    copy(ranges, t.ranges, label + ":ranges");
    copy(pieces, t.pieces, label + ":pieces");
    view.pairs = pairs.data();
    view.ranges = ranges.data();
    view.pieces = pieces.data();
    view.stride = t.stride;
    view.margin = t.margin;
  }

 private:
  template <class View, class Vector>
  static void copy(View &to, const Vector &from, const std::string &label)
  {
    using Value = typename View::value_type;
    to = View(label, from.size());
    Kokkos::deep_copy(
        to,
        Kokkos::View<const Value *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(
            from.data(), from.size()));
  }
};

}    // namespace LAMMPS_NS

#endif
