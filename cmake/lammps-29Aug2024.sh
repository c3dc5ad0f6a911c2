#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Unpacks the LAMMPS 29Aug2024 source tarball (../shared/lammps beside the clone, or
# MESO_LAMMPS_TARBALL) into the cache, once.  Prints its src/ folder on the last line.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
tarball=${MESO_LAMMPS_TARBALL:-$here/../shared/lammps/lammps-29Aug2024.tar.xz}
cache=${MESO_CACHE:-/var/cache/meso-luciani}
tree="$cache/lammps-29Aug2024"
if [ ! -f "$tree/.unpacked" ]; then
  [ -f "$tarball" ] || { echo "lammps-29Aug2024: no tarball at $tarball (set MESO_LAMMPS_TARBALL)" >&2; exit 1; }
  echo "lammps-29Aug2024: unpacking $tarball into $cache" >&2
  rm -rf "$tree"
  mkdir -p "$cache"
  tar -C "$cache" -xJf "$tarball"
  grep -q '"29 Aug 2024"' "$tree/src/version.h" ||
    { echo "lammps-29Aug2024: $tarball is not LAMMPS 29 Aug 2024" >&2; exit 1; }
  touch "$tree/.unpacked"
fi
echo "$tree/src"
