#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# The in-tree build: src/MESO-LUCIANI copied into (a copy of) the LAMMPS source tree whose src/
# folder is LAMMPS_SOURCE_DIR.  LAMMPS's CMake compiles every style source it finds in src/ and
# registers every PairStyle()/FixStyle() header there.  Minimal packages (GRANULAR, MOLECULE),
# MPI, exceptions, a shared library for LAMMPS's style testers (cmake/build-style-tester.sh).
# Cached outside the clone, keyed by the tree and options; a changed package file only
# recompiles itself.  Prints the build folder (with its lmp and style-tester/) on its last line.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
: "${LAMMPS_SOURCE_DIR:?build-lammps-intree: set LAMMPS_SOURCE_DIR to the src/ folder of a LAMMPS tree}"
tree=$(cd "$LAMMPS_SOURCE_DIR/.." && pwd)
cache=${MESO_CACHE:-/var/cache/meso-luciani}
options="-DPKG_GRANULAR=on -DPKG_MOLECULE=on -DBUILD_MPI=on -DLAMMPS_EXCEPTIONS=on
 -DBUILD_SHARED_LIBS=on -DCMAKE_BUILD_TYPE=Release -DWITH_JPEG=off -DWITH_PNG=off
 -DWITH_FFMPEG=off -DWITH_GZIP=off"
key=$(printf '%s\n%s\n' "$tree" "$options" | md5sum | cut -c1-12)
copy="$cache/lammps-intree-$key/tree"
build="$cache/lammps-intree-$key/build"
if [ ! -d "$copy/src" ]; then
  mkdir -p "$copy"
  cp -a "$tree/cmake" "$tree/src" "$tree/unittest" "$copy/"
fi
# The package, as `make yes-meso-luciani` would place it.  Only files whose content differs are
# copied, so the others keep their timestamps and the incremental build recompiles just those.
for f in "$here"/src/MESO-LUCIANI/*.cpp "$here"/src/MESO-LUCIANI/*.h; do
  cmp -s "$f" "$copy/src/$(basename "$f")" || cp "$f" "$copy/src/"
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "build-lammps-intree: configuring LAMMPS from $tree with MESO-LUCIANI in-tree in $build" >&2
  mkdir -p "$build"
  # shellcheck disable=SC2086
  cmake -S "$copy/cmake" -B "$build" $options >"$build/configure.log" 2>&1 ||
    { tail -n 30 "$build/configure.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 ||
  { tail -n 30 "$build/build.log" >&2; exit 1; }
bash "$here/cmake/build-style-tester.sh" "$copy" "$build" "$(bash "$here/cmake/lammps-defines.sh" "$build")"
echo "$build"
