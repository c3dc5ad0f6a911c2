#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# The plugin's host: a LAMMPS with the PLUGIN package and none of this package, built from the
# LAMMPS source tree whose src/ folder is LAMMPS_SOURCE_DIR (make passes the 29Aug2024 tree,
# with MESO_INTREE_ACCELERATORS=yes: KOKKOS and OPENMP, for the plugin's /omp variants and so
# that it shares its compiled files with the in-tree KOKKOS build).  Its packages, options and
# cache are cmake/build-lammps-intree.sh's, without the package.  Its Python module is the
# tree's python/ folder.  Prints the build folder on its last line.
set -euo pipefail
MESO_INTREE_PACKAGE=no exec bash "$(dirname "$0")/build-lammps-intree.sh"
