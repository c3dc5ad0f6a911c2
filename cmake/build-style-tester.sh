#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# Builds LAMMPS's style testers (unittest/style-tester) for one LAMMPS build: the source tree
# ($1, its root), its build folder with liblammps.so ($2) and the defines it was built with
# ($3).  Into $2/style-tester; a second call only rebuilds what changed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
tree=$1 build=$2 defines=$3
# shellcheck source=lammps-common.sh
source "$here/cmake/lammps-common.sh"
out="$build/style-tester"
if [ ! -f "$out/CMakeCache.txt" ]; then
  cmake -S "$here/unittest/style-tester" -B "$out" -DLAMMPS_TREE="$tree" \
        -DLAMMPS_LIBRARY="$build/liblammps.so" "-DLAMMPS_DEFINES=$defines" $(ccache_options) >"$out.configure.log" 2>&1 ||
    { tail -n 30 "$out.configure.log" >&2; exit 1; }
fi
cmake --build "$out" -j "$(nproc)" >"$out.build.log" 2>&1 || { tail -n 30 "$out.build.log" >&2; exit 1; }
