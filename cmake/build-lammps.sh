#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# Builds a LAMMPS with the PLUGIN package (and GRANULAR, MOLECULE, OPT, EXTRA-FIX), C++ exceptions,
# MPI, JPEG/PNG for dump image (the scenes use it), a shared library (its Python module is the
# tree's python/ folder) and LAMMPS's style testers (cmake/build-style-tester.sh), from the
# LAMMPS source tree whose src/ folder is LAMMPS_SOURCE_DIR (make passes the 29Aug2024 tree).  Cached
# outside the clone, keyed by the source tree and these options: a second call returns at once.
# Prints the build folder on its last line.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
: "${LAMMPS_SOURCE_DIR:?build-lammps: set LAMMPS_SOURCE_DIR to the src/ folder of a LAMMPS tree}"
tree=$(cd "$LAMMPS_SOURCE_DIR/.." && pwd)
cache=${MESO_CACHE:-/var/cache/meso-luciani}
# No OPENMP: the package has no /omp variants, and it would double the build time.  EXTRA-FIX
# for fix viscosity (Muller-Plathe), which examples/fluid-properties measures with.
options="-DPKG_PLUGIN=on -DPKG_GRANULAR=on -DPKG_MOLECULE=on -DPKG_OPT=on -DPKG_EXTRA-FIX=on
 -DLAMMPS_EXCEPTIONS=on -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off
 -DCMAKE_BUILD_TYPE=Release -DWITH_JPEG=on -DWITH_PNG=on -DWITH_FFMPEG=off -DWITH_GZIP=on"
key=$(printf '%s\n%s\n' "$tree" "$options" | md5sum | cut -c1-12)
build="$cache/lammps-plugin-$key"
if [ ! -f "$build/.built" ]; then
  echo "build-lammps: building LAMMPS with PLUGIN from $tree into $build (6-10 minutes)" >&2
  mkdir -p "$build"
  # shellcheck disable=SC2086
  cmake -S "$tree/cmake" -B "$build" $options >"$build/configure.log" 2>&1 ||
    { tail -n 30 "$build/configure.log" >&2; exit 1; }
  cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 ||
    { tail -n 30 "$build/build.log" >&2; exit 1; }
  touch "$build/.built"
fi
bash "$here/cmake/build-style-tester.sh" "$tree" "$build" "$(bash "$here/cmake/lammps-defines.sh" "$build")"
echo "$build"
