#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# Regenerates the reference values of every YAML case here with LAMMPS's own testers (-g),
# after a deliberate change of a style.  Then run unittest/python/test_force_style_refs.py: it
# checks the new values against the laws written again in Python (and fix meso/nve against
# LAMMPS's own fix nve reference), so a reference is never only what the code printed.
# The testers are built by cmake/build-lammps-intree.sh and cmake/build-lammps.sh, for example:
#   unittest/force-styles/regenerate.sh "$(tail -n 1 build/intree-lammps-dirs)/style-tester"
# For a PLUGIN build's testers, set LAMMPS_PLUGIN_PATH to the folder of mesolucianiplugin.so.
set -euo pipefail
testers=${1:?usage: regenerate.sh PATH/TO/style-tester}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for case in "$here"/*-pair-meso_*.yaml "$here"/bond-meso_*.yaml "$here"/fix-timestep-meso_*.yaml; do
  case $(basename "$case") in
    *-pair-*) tester=test_pair_style ;;
    bond-*) tester=test_bond_style ;;
    *) tester=test_fix_timestep ;;
  esac
  (cd "$work" && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    "$testers/$tester" "$case" -g generated.yaml >/dev/null)
  mv "$work/generated.yaml" "$case"
  echo "regenerated $(basename "$case")"
done
