#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# One prepared run for a GPU machine (an NVIDIA H100, no MPI, no network): builds LAMMPS
# 29Aug2024 with KOKKOS for CUDA (Hopper), GRANULAR and this package in-tree, with
# cmake/build-lammps-intree.sh, into build/gpu/ (ignored by git); then runs the chute scaled to
# 1M and 8M grains (bench/gpu/in.chute-scaled) with meso/visco-elastic/kk and with
# gran/hooke/history/kk, prints M atom-steps/s for each, and compares the thermo of the /kk
# runs at 1M with the plain styles on the host.  Results also go to build/gpu/results.md.
#   bench/gpu/run.sh                      on the GPU machine (the tarball: MESO_LAMMPS_TARBALL,
#                                         else build/gpu/lammps-29Aug2024.tar.xz, else ../shared)
#   bench/gpu/run.sh --backend openmp --sides 20 --steps 50
#                                         the same on a CPU, with the KOKKOS + OPENMP build of
#                                         `make kokkos-lammps` (its cache), to test the script
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
backend=cuda sides="100 200" steps=200 threads=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --backend) backend=$2; shift 2 ;;
    --sides) sides=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
work=$here/build/gpu
mkdir -p "$work"
results=$work/results.md

if [ "$backend" = cuda ]; then
  export MESO_CACHE=$work/cache MESO_INTREE_ACCELERATORS=cuda MESO_INTREE_MPI=no
  if [ -z "${MESO_LAMMPS_TARBALL:-}" ] && [ -f "$work/lammps-29Aug2024.tar.xz" ]; then
    export MESO_LAMMPS_TARBALL=$work/lammps-29Aug2024.tar.xz
  fi
  kokkos=(-k on g 1 -sf kk)
  gran_list=(-pk kokkos neigh half)     # gran/hooke/history/kk takes half lists only
else
  export MESO_INTREE_ACCELERATORS=yes
  kokkos=(-k on t "$threads" -sf kk)
  gran_list=()
fi
start=$SECONDS
source_dir=$(bash "$here/cmake/lammps-29Aug2024.sh" | tail -n 1)
lmp_dir=$(LAMMPS_SOURCE_DIR=$source_dir bash "$here/cmake/build-lammps-intree.sh" | tail -n 1)
lmp=$lmp_dir/lmp
echo "run.sh: LAMMPS with KOKKOS ($backend) in $lmp_dir, built in $((SECONDS - start)) s" >&2
device=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -n 1 || true)
device=${device:-$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -n 1), $threads threads}

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export OMP_PROC_BIND=false
# run <name> <pair> <side> <flags...>: the log's last thermo line and its loop time
run() {
  local name=$1 pair=$2 side=$3
  shift 3
  (cd "$scratch" && "$lmp" -in "$here/bench/gpu/in.chute-scaled" -var side "$side" \
     -var layers "$side" -var steps "$steps" -var pair "$pair" -log "$name.log" -screen none \
     -nocite "$@") || { tail -n 20 "$scratch/$name.log" >&2; exit 1; }
}
loop_line() { grep "^Loop time" "$scratch/$1.log" | tail -n 1; }
rate() { # M atom-steps/s of a log
  loop_line "$1" | awk '{printf "%.2f", $12 * $9 / $4 / 1e6}'
}
last_thermo() { awk '/^ *Step/{on=1; next} /^Loop time/{on=0} on && NF {last=$0} END{print last}' "$scratch/$1.log"; }

{
  echo "Device: $device; LAMMPS 29Aug2024 KOKKOS ($backend); $steps steps of bench/gpu/in.chute-scaled"
  echo
  echo "| grains | style | loop (s) | M atom-steps/s |"
  echo "|---|---|---|---|"
} >"$results"
first=${sides%% *}
for side in $sides; do
  for pair in meso gran; do
    flags=("${kokkos[@]}")
    [ "$pair" = gran ] && flags+=("${gran_list[@]}")
    run "$pair-$side-kk" "$pair" "$side" "${flags[@]}"
    style=$([ "$pair" = meso ] && echo meso/visco-elastic/kk || echo gran/hooke/history/kk)
    echo "| $(loop_line "$pair-$side-kk" | awk '{print $12}') | $style | $(loop_line "$pair-$side-kk" | awk '{print $4}') | $(rate "$pair-$side-kk") |" >>"$results"
  done
done
# the same thermo from the plain styles on the host: the device computed the same forces
echo >>"$results"
for pair in meso gran; do
  run "$pair-$first-host" "$pair" "$first"
  a=$(last_thermo "$pair-$first-kk") b=$(last_thermo "$pair-$first-host")
  python3 - "$pair" "$a" "$b" >>"$results" <<'PY'
import sys
pair, a, b = sys.argv[1], [float(w) for w in sys.argv[2].split()], [float(w) for w in sys.argv[3].split()]
rel = [abs(x - y) / max(abs(y), 1e-300) for x, y in zip(a[1:], b[1:])]
print(f"{pair}: /kk against the plain style on the host after {int(a[0])} steps, relative "
      f"differences: ke {rel[0]:.2e}, pe {rel[1]:.2e}, press {rel[2]:.2e}")
PY
done
cat "$results"
