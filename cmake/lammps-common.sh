# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Sourced by the LAMMPS build scripts: the cache folder, and ccache for the compilers.
# CCACHE_BASEDIR makes the paths ccache hashes relative to the cache folder, so that two copies
# of one tree laid out alike (<folder>/tree, <folder>/build) share every object they compile
# alike: the plugin's host and the in-tree build of 29Aug2024 (cmake/build-lammps-intree.sh).
cache=${MESO_CACHE:-/var/cache/meso-luciani}
mkdir -p "$cache"
ccache_options() {
  command -v ccache >/dev/null || return 0
  echo "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
}
export CCACHE_DIR=${CCACHE_DIR:-$cache/ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$cache}
# Depend mode: on a miss, the compiler's own -MD list of headers (CMake passes -MD) keys the
# object, instead of a second, preprocessor-only pass over each file: on a fresh machine every
# file misses, and that pass is 1-3 s of a KOKKOS file's 9-17 s.  The two copies still share
# their objects (the headers' paths are relative to CCACHE_BASEDIR).
export CCACHE_DEPEND=${CCACHE_DEPEND:-1}
# The two 29Aug2024 builds with KOKKOS take about 1.5 GB.
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-4G}
