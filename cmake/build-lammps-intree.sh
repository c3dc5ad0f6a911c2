#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# A LAMMPS built from a cached copy of the source tree whose src/ folder is LAMMPS_SOURCE_DIR.
# The in-tree build (the default): src/MESO-LUCIANI copied into the copy's src/, where LAMMPS's
# CMake compiles every style source and registers every PairStyle()/FixStyle() header.  With
# MESO_INTREE_PACKAGE=no the same LAMMPS without the package: the plugin's host
# (cmake/build-lammps.sh).  PLUGIN, GRANULAR, MOLECULE, OPT, EXTRA-FIX, MPI, exceptions, images,
# a shared library for LAMMPS's style testers (cmake/build-style-tester.sh).  With
# MESO_INTREE_ACCELERATORS=yes also KOKKOS (OpenMP and Serial backends) and OPENMP, with this
# package's variants in src/KOKKOS and src/OPENMP, as LAMMPS installs its own packages'.
# The host and the in-tree build of one tree differ only by the package, and compile through
# ccache (when installed) from copies laid out alike, so the second compiles only the files the
# package changes (about 20 of LAMMPS's and its own) instead of all of LAMMPS again.
# Cached outside the clone, keyed by the tree and options; a changed package file only
# recompiles itself.  Prints the build folder (with its lmp and style-tester/) on its last line.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
: "${LAMMPS_SOURCE_DIR:?build-lammps-intree: set LAMMPS_SOURCE_DIR to the src/ folder of a LAMMPS tree}"
tree=$(cd "$LAMMPS_SOURCE_DIR/.." && pwd)
# shellcheck source=lammps-common.sh
source "$here/cmake/lammps-common.sh"
package=${MESO_INTREE_PACKAGE:-yes}
case "$package" in
  yes | no) ;;
  *) echo "build-lammps-intree: MESO_INTREE_PACKAGE is yes or no, not '$package'" >&2
     exit 1 ;;
esac
options="-DPKG_GRANULAR=on -DPKG_MOLECULE=on -DBUILD_MPI=on -DLAMMPS_EXCEPTIONS=on
 -DBUILD_SHARED_LIBS=on -DCMAKE_BUILD_TYPE=Release -DWITH_FFMPEG=off"
# PLUGIN for the host; OPT for the benchmarks' lj/cut/opt; EXTRA-FIX for fix viscosity
# (Muller-Plathe), which examples/fluid-properties measures with; JPEG/PNG for dump image.
everyday="-DPKG_PLUGIN=on -DPKG_OPT=on -DPKG_EXTRA-FIX=on -DWITH_JPEG=on -DWITH_PNG=on -DWITH_GZIP=on"
accelerators=${MESO_INTREE_ACCELERATORS:-no}
case "$accelerators" in
  no) options="$options $everyday" ;;
  yes)
    options="$options $everyday -DPKG_KOKKOS=on -DKokkos_ENABLE_OPENMP=on
 -DKokkos_ENABLE_SERIAL=on -DPKG_OPENMP=on -DBUILD_OMP=on" ;;
  cuda) # bench/gpu/run.sh: KOKKOS on an NVIDIA Hopper GPU (sm_90), nvcc through Kokkos's
    # wrapper, and the fewest packages (no image libraries on that machine)
    options="$options -DWITH_JPEG=off -DWITH_PNG=off -DWITH_GZIP=off -DPKG_KOKKOS=on
 -DKokkos_ENABLE_CUDA=on -DKokkos_ENABLE_SERIAL=on -DKokkos_ARCH_HOPPER90=on
 -DCMAKE_CXX_COMPILER=$tree/lib/kokkos/bin/nvcc_wrapper" ;;
  *) echo "build-lammps-intree: MESO_INTREE_ACCELERATORS is no, yes or cuda, not '$accelerators'" >&2
     exit 1 ;;
esac
# MESO_INTREE_MPI=no: LAMMPS's serial STUBS instead of MPI (a machine without MPI), and then
# no style testers (they need MPI); MESO_INTREE_TESTERS=no skips the testers alone.
if [ "${MESO_INTREE_MPI:-yes}" = no ]; then
  options=${options/-DBUILD_MPI=on/-DBUILD_MPI=off}
  MESO_INTREE_TESTERS=no
fi
# LAMMPS's CMake compiles every style of an installed package, and the KOKKOS and OPENMP
# variant of every installed style; the KOKKOS ones take most of the build (up to 30 s a file
# on this machine).  Unless MESO_INTREE_STYLES=all, the copy leaves out what nothing here
# runs: the KOKKOS and OPENMP variants of charged, molecular, tabulated and short-range styles
# (under -sf kk or -sf omp LAMMPS then runs the plain style), and the MOLECULE and EXTRA-FIX
# styles but the atom and bond styles and fix viscosity (which examples/fluid-properties uses).
styles=${MESO_INTREE_STYLES:-used}
case "$styles" in
  used | all) ;;
  *) echo "build-lammps-intree: MESO_INTREE_STYLES is used or all, not '$styles'" >&2
     exit 1 ;;
esac
# (LAMMPS's style testers read in.fourmol, atom_style full: atom_vec_full_kokkos stays; so do
# pair_hybrid and pair_hybrid_overlay, for examples/moist-frictional's overlay under -sf kk.)
unused_kokkos_styles="pair_lj_charmm_coul_charmm pair_lj_charmm_coul_charmm_implicit pair_table
 pair_buck pair_buck_coul_cut pair_zbl pair_coul_cut pair_coul_debye pair_coul_dsf pair_coul_wolf
 pair_lj_cut_coul_cut pair_soft pair_yukawa pair_morse pair_lj_expand pair_lj_cut
 dihedral_harmonic dihedral_charmm dihedral_charmmfsw dihedral_opls
 dihedral_hybrid improper_harmonic improper_hybrid angle_harmonic angle_charmm angle_cosine
 angle_hybrid bond_fene bond_harmonic bond_hybrid atom_vec_angle atom_vec_charge
 atom_vec_molecular atom_vec_hybrid compute_orientorder_atom compute_coord_atom fix_spring_self
 fix_efield fix_nvt_sllod fix_wall_lj93 fix_momentum fix_nph fix_npt fix_temp_berendsen
 fix_temp_rescale fix_dt_reset fix_setforce min_cg fix_nvt compute_erotate_sphere"
# Globs relative to the copy's src/.  OPENMP's fix_nh_omp and fix_nh_sphere_omp, which its
# CMake lists by name, and its granular pair styles stay; so do what LAMMPS's style testers
# use: angle_style harmonic (test_fix_timestep) and fix numdiff (the testers' numdiff stage).
unused_sources="OPENMP/pair_[!g]*_omp.* OPENMP/angle_*_omp.* OPENMP/bond_*_omp.*
 OPENMP/dihedral_*_omp.* OPENMP/improper_*_omp.* OPENMP/fix_nph*_omp.* OPENMP/fix_npt*_omp.*
 OPENMP/fix_nvt*_omp.* MOLECULE/angle_[!h]* MOLECULE/dihedral_* MOLECULE/improper_*
 MOLECULE/pair_* MOLECULE/fix_cmap.* EXTRA-FIX/fix_[!nv]* EXTRA-FIX/fix_n[!u]*
 EXTRA-FIX/fix_viscous_*"
prune_copy() { # <src folder of the copy>
  local style
  for style in $unused_kokkos_styles; do
    rm -f "$1/KOKKOS/${style}_kokkos.cpp" "$1/KOKKOS/${style}_kokkos.h"
  done
  # shellcheck disable=SC2086 # the globs expand here
  (cd "$1" && rm -f $unused_sources)
}
# (the key of a build without KOKKOS and with every style stays what it was)
styles_key=""
if [ "$styles" = used ]; then
  styles_key="styles used, without $unused_sources"
  [ "$accelerators" = no ] || styles_key="$styles_key and the kokkos variants of $unused_kokkos_styles"
fi
key=$(printf '%s\n%s\n%s' "$tree" "$options" "$styles_key" | md5sum | cut -c1-12)
folder="$cache/lammps-intree-$key"
[ "$package" = yes ] || folder="$cache/lammps-host-$key"
copy="$folder/tree"
build="$folder/build"
if [ ! -d "$copy/src" ]; then
  mkdir -p "$copy"
  cp -a "$tree/cmake" "$tree/src" "$tree/unittest" "$copy/"
  [ "$styles" = all ] || prune_copy "$copy/src"
fi
if [ "$accelerators" != no ] && [ ! -d "$copy/lib/kokkos" ]; then
  mkdir -p "$copy/lib"
  cp -a "$tree/lib/kokkos" "$copy/lib/"
fi
# The package, as `make yes-meso-luciani` would place it.  Only files whose content differs are
# copied, so the others keep their timestamps and the incremental build recompiles just those.
# LAMMPS's CMake finds a package's variants when it is configured (a _kokkos.h beside each
# style header it knows): a new variant file configures again.
new_file=no
install_files() { # <destination> <files...>
  local to=$1 f
  shift
  for f in "$@"; do
    [ -f "$f" ] || continue
    [ -f "$to/$(basename "$f")" ] || new_file=yes
    cmp -s "$f" "$to/$(basename "$f")" || cp "$f" "$to/"
  done
}
if [ "$package" = yes ]; then
  install_files "$copy/src" "$here"/src/MESO-LUCIANI/*.cpp "$here"/src/MESO-LUCIANI/*.h
fi
if [ "$package" = yes ] && [ "$accelerators" != no ]; then
  install_files "$copy/src/KOKKOS" "$here"/src/KOKKOS/*.cpp "$here"/src/KOKKOS/*.h
  install_files "$copy/src/OPENMP" "$here"/src/OPENMP/*.cpp "$here"/src/OPENMP/*.h
fi
if [ ! -f "$build/CMakeCache.txt" ] || [ "$new_file" = yes ]; then
  echo "build-lammps-intree: configuring LAMMPS from $tree in $build (package in-tree: $package)" >&2
  mkdir -p "$build"
  # shellcheck disable=SC2086
  cmake -S "$copy/cmake" -B "$build" $options $(ccache_options) >"$build/configure.log" 2>&1 ||
    { tail -n 30 "$build/configure.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 ||
  { tail -n 30 "$build/build.log" >&2; exit 1; }
if [ "${MESO_INTREE_TESTERS:-yes}" != no ]; then
  bash "$here/cmake/build-style-tester.sh" "$copy" "$build" "$(bash "$here/cmake/lammps-defines.sh" "$build")"
fi
echo "$build"
