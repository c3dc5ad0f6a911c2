#!/usr/bin/env bash
# Builds a LAMMPS with the PLUGIN package (and GRANULAR, MOLECULE, DPD-BASIC, OPENMP, OPT,
# EXTRA-PAIR), C++ exceptions, MPI, JPEG/PNG for dump image (the scenes use it) and a shared
# library (its Python module is the tree's python/ folder), from a LAMMPS source tree: by
# default Debian's source package of the installed version (the tree cmake/setup-debian.sh
# unpacks), or LAMMPS_SOURCE_DIR (its src/ folder).  Cached outside the clone, keyed by the source tree
# and these options: a second call returns at once.  Prints the build folder on its last line.
set -euo pipefail

src=${LAMMPS_SOURCE_DIR:-$(bash "$(dirname "$0")/setup-debian.sh" | tail -n 1)}
tree=$(cd "$src/.." && pwd)
options="-DPKG_PLUGIN=on -DPKG_GRANULAR=on -DPKG_MOLECULE=on -DPKG_DPD-BASIC=on -DPKG_OPENMP=on
 -DPKG_OPT=on -DPKG_EXTRA-PAIR=on -DLAMMPS_EXCEPTIONS=on -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on
 -DBUILD_OMP=on -DCMAKE_BUILD_TYPE=Release -DWITH_JPEG=on -DWITH_PNG=on -DWITH_FFMPEG=off
 -DWITH_GZIP=on"
key=$(printf '%s\n%s\n' "$tree" "$options" | md5sum | cut -c1-12)
cache=${MESO_CACHE:-/var/cache/meso-luciani}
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
echo "$build"
