#!/usr/bin/env bash
# Every style on a short scene under valgrind memcheck: an uninitialised read or invalid
# access fails the test (valgrind exits 9), even where the numbers happen to come out right.
set -euo pipefail
lmp=$1
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat > nve.in <<'IN'
units lj
atom_style atomic
lattice sc 0.5
region box block 0 4 0 4 0 4
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 3.0 9 loop geom
comm_modify vel yes
pair_style meso/visco-elastic
pair_coeff 1 1 200 1.3 5 1.5
fix move all meso/nve
compute cnt all meso/contacts
dump counts all custom 25 counts.dump id c_cnt[1] c_cnt[2]
run 50
write_restart state.restart
IN
for scene in "$root/examples/demo/in.demo" "$root/examples/ground-slide/in.ground-slide" \
             "$root/examples/ground-rest/in.ground-rest" nve.in; do
  valgrind -q --error-exitcode=9 "$lmp" -in "$scene" -var steps 50 -var image no \
    -log none -screen none
  echo "memcheck clean: $(basename "$scene")"
done
# A lanes scene: fix deposit into two lanes, compute meso/contacts, pair/local, the flux.
valgrind -q --error-exitcode=9 "$lmp" -in "$root/examples/granular-pile/in.granular-pile" \
  -var short 1 -var time 1.5 -var lanes 2 -var jet_every 10 -var image no \
  -var scenes "$root/examples" -log none -screen none
echo "memcheck clean: in.granular-pile"
