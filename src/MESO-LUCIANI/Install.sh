# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Install (1), update (2) or uninstall (0) the MESO-LUCIANI package in a LAMMPS src/ folder for
# the traditional make build.  From lammps/src, with this folder copied there as MESO-LUCIANI:
#   add MESO-LUCIANI to PACKUSER in src/Makefile, then `make yes-meso-luciani`, or run
#   `cd MESO-LUCIANI && sh Install.sh 1 && cd ..` by hand; then `make mpi` as usual.
# LAMMPS's CMake build needs no script: copy the files into src/, and the variants into
# src/KOKKOS and src/OPENMP (cmake/build-lammps-intree.sh).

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

# The /kk and /omp variants.  The project keeps them in src/KOKKOS and src/OPENMP, as LAMMPS
# keeps its packages' variants: copied there beside LAMMPS's own, they are installed while
# that package is installed too (its header in src/), and removed otherwise.
variant () { # variant <package folder> <a header that package installs>
  for file in ../"$1"/*meso_*.cpp ../"$1"/*meso_*.h; do
    test -f "$file" || continue
    name=$(basename "$file")
    if test "$mode" = 0 || ! test -e "../$2"; then
      rm -f "../$name"
    elif ! cmp -s "$file" "../$name"; then
      cp "$file" ..
      if test "$mode" = 2; then
        echo "  updating src/$name"
      fi
    fi
  done
}
variant KOKKOS kokkos.h
variant OPENMP thr_omp.h
