#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# Runs every registered example input (meso_luciani.scenes) in full, as shipped, in LAMMPS 29Aug2024 (the PLUGIN build of
# `make plugin-lammps`, the styles auto-loaded from LAMMPS_PLUGIN_PATH, one rank), and keeps
# its log beside it as log.<date>.<name>.g++.1, LAMMPS's own naming.  About 15 minutes on 2
# cores.  Outputs other than the log (dumps, pictures) are left in a scratch folder.
#   examples/make-logs.sh [NAME ...]      (default: every input of every registered scene)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESO_LUCIANI_BUILD:-$root/build}
lammps=$(cat "$build/plugin-lammps-dir")
date_tag=$(sed -n 's/^#define LAMMPS_VERSION "\([0-9]*\) \([A-Za-z]*\) \([0-9]*\)"/\1\2\3/p' \
           "$(cat "$build/lammps-2024-source-dir")/version.h")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export LAMMPS_PLUGIN_PATH="$build/plugin-lammps" LD_LIBRARY_PATH="$lammps"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mapfile -t scripts < <(PYTHONPATH="$root/python" /usr/bin/python3 -m meso_luciani.scenes inputs)
[ ${#scripts[@]} -gt 0 ] || { echo "make-logs: meso_luciani.scenes lists no input"; exit 1; }
for script in "${scripts[@]}"; do
  name=${script##*/in.}
  if [ $# -gt 0 ] && ! printf '%s\n' "$@" | grep -qx "$name"; then continue; fi
  work="$scratch/$name"
  mkdir -p "$work"
  start=$SECONDS
  (cd "$work" && "$lammps/lmp" -in "$script" -var scenes "$root/examples" -log log.lammps \
     -screen none -nocite) || { echo "make-logs: $name failed:"; tail -n 20 "$work/log.lammps"; exit 1; }
  rm -f "$(dirname "$script")"/log.*."$name".g++.*
  cp "$work/log.lammps" "$(dirname "$script")/log.$date_tag.$name.g++.1"
  echo "make-logs: $name ($((SECONDS - start)) s) -> examples/$(basename "$(dirname "$script")")/log.$date_tag.$name.g++.1"
done
