#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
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
cat > bond.in <<'IN'
units lj
atom_style bond
atom_modify map array
dimension 2
boundary f f p
comm_modify vel yes cutoff 2.0
region box block -12 12 -12 12 -0.5 0.5
create_box 1 box bond/types 1 extra/bond/per/atom 8 extra/special/per/atom 30
mass 1 1.0
lattice hex 1.1547
region block block -4 4 0 4 -0.5 0.5
create_atoms 1 region block
pair_style meso/visco-elastic
pair_coeff * * 200 1.0 1.0 1.0
bond_style meso/visco-elastic
bond_coeff 1 300 1.0 2.0 break 1.25 plastic 0.05 0.5
create_bonds many all all 1 0.9 1.1
special_bonds lj 1 1 1
region left block INF -3 INF INF INF INF units box
region right block 3 INF INF INF INF INF units box
group left region left
group right region right
group ends union left right
group rest subtract all ends
fix pull_left left move linear -2.0 0 0
fix pull_right right move linear 2.0 0 0
fix move rest nve
fix flat all enforce2d
timestep 0.002
thermo_style custom step ebond bonds f_MESO_BOND_STATE
run 300
write_restart bond.restart
write_data bond.data
IN
cat > bond-restart.in <<'IN'
read_restart bond.restart
fix move all nve
fix flat all enforce2d
run 20
IN
for scene in "$root/examples/demo/in.demo" "$root/examples/ground-slide/in.ground-slide" \
             "$root/examples/ground-rest/in.ground-rest" nve.in bond.in bond-restart.in; do
  valgrind -q --error-exitcode=9 "$lmp" -in "$scene" -var steps 50 -var image no \
    -log none -screen none
  echo "memcheck clean: $(basename "$scene")"
done
# A lanes scene: fix deposit into two lanes, compute meso/contacts, pair/local, the flux.
valgrind -q --error-exitcode=9 "$lmp" -in "$root/examples/granular-pile/in.granular-pile" \
  -var short 1 -var time 1.5 -var lanes 2 -var jet_every 10 -var image no \
  -var scenes "$root/examples" -log none -screen none
echo "memcheck clean: in.granular-pile"
