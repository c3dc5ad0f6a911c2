#!/usr/bin/env bash
# Regenerates the reference values of every YAML case here with LAMMPS's own tester (-g), after
# a deliberate change of the law.  Then run unittest/python/test_force_style_refs.py: it checks
# the new values against the law written again in Python, so a reference is never only what the
# code printed.  The tester is built by cmake/build-lammps-intree.sh:
#   unittest/force-styles/regenerate.sh "$(cat build/intree-lammps-dir)/unittest/force-styles/test_pair_style"
set -euo pipefail
tester=${1:?usage: regenerate.sh PATH/TO/test_pair_style}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for case in "$here"/mol-pair-meso_*.yaml; do
  (cd "$work" && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    "$tester" "$case" -g generated.yaml >/dev/null)
  mv "$work/generated.yaml" "$case"
  echo "regenerated $(basename "$case")"
done
