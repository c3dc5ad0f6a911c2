# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Install (1), update (2) or uninstall (0) the MESO-LUCIANI package in a LAMMPS src/ folder for
# the traditional make build.  From lammps/src, with this folder copied there as MESO-LUCIANI:
#   add MESO-LUCIANI to PACKUSER in src/Makefile, then `make yes-meso-luciani`, or run
#   `cd MESO-LUCIANI && sh Install.sh 1 && cd ..` by hand; then `make mpi` as usual.
# LAMMPS's CMake build needs no script: copy the files into src/ (cmake/build-lammps-intree.sh).

mode=$1

# one file: copy it to ../ (install/update, when it differs) or remove it (uninstall)
action () {
  if test "$mode" = 0; then
    rm -f "../$1"
  elif ! cmp -s "$1" "../$1"; then
    cp "$1" ..
    if test "$mode" = 2; then
      echo "  updating src/$1"
    fi
  fi
}

for file in *.cpp *.h; do
  action "$file"
done
