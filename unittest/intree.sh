#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# The in-tree build (cmake/build-lammps-intree.sh) against the plugin: the styles are compiled
# into its lmp, and a scene gives the same numbers as build/lmp-meso; Install.sh installs and
# uninstalls the package files in a src/ folder.
set -euo pipefail
intree_lmp=$1/lmp
plugin_lmp=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

help=$("$intree_lmp" -h)
for style in "meso/visco-elastic" "meso/ground" "meso/nve" "meso/contacts"; do
  grep -q "$style" <<<"$help" || { echo "in-tree lmp lacks $style"; exit 1; }
done
# The plugin entry point lives outside src/MESO-LUCIANI: nothing of it may be compiled in.
library="$1/liblammps.so"
[ -f "$library" ] || library="$1/liblammps.a"
symbols=$(nm -C --defined-only "$library" 2>/dev/null; nm -DC --defined-only "$library" 2>/dev/null || true)
if grep -q "lammpsplugin_init\|meso_luciani_register" <<<"$symbols"; then
  echo "the in-tree library holds the plugin's entry points"; exit 1
fi
grep -q "PairMesoViscoElastic::compute" <<<"$symbols" || { echo "no pair style in $library"; exit 1; }

thermo() {    # the last thermo line of the demo scene, 200 steps, with the given lmp
  "$1" -in "$root/examples/demo/in.demo" -var steps 200 -var image no -log none -nocite |
    awk '/^ *Step/{on=1; next} /^Loop time/{on=0} on && NF {last=$0} END{print last}'
}
a=$(thermo "$intree_lmp")
b=$(thermo "$plugin_lmp")
echo "in-tree: $a"
echo "plugin:  $b"
python3 - "$a" "$b" <<'PY'
import sys
a, b = ([float(w) for w in s.split()] for s in sys.argv[1:3])
assert len(a) == len(b) and a[0] == b[0] == 200, (a, b)
for x, y in zip(a[1:], b[1:]):
    assert abs(x - y) <= 1e-8 * max(1.0, abs(y)), (x, y)
print("in-tree and plugin agree")
PY

# Install.sh: mode 1 copies every file up, mode 0 removes them again
mkdir -p src/MESO-LUCIANI
cp "$root"/src/MESO-LUCIANI/* src/MESO-LUCIANI/
(cd src/MESO-LUCIANI && sh Install.sh 1)
for f in "$root"/src/MESO-LUCIANI/*.cpp "$root"/src/MESO-LUCIANI/*.h; do
  cmp -s "$f" "src/$(basename "$f")" || { echo "Install.sh did not install $(basename "$f")"; exit 1; }
done
(cd src/MESO-LUCIANI && sh Install.sh 0)
if ls src/*.cpp src/*.h 2>/dev/null | grep -q .; then echo "Install.sh 0 left files"; exit 1; fi
# the variants, copied beside LAMMPS's packages: installed only while that package is
mkdir -p src/KOKKOS src/OPENMP
cp "$root"/src/KOKKOS/* src/KOKKOS/
cp "$root"/src/OPENMP/* src/OPENMP/
(cd src/MESO-LUCIANI && sh Install.sh 1)
if ls src/*_kokkos.* src/*_omp.* 2>/dev/null | grep -q .; then
  echo "Install.sh installed variants of packages that are not installed"; exit 1
fi
touch src/kokkos.h src/thr_omp.h # as `make yes-kokkos yes-openmp` would leave them
(cd src/MESO-LUCIANI && sh Install.sh 2)
for f in "$root"/src/KOKKOS/* "$root"/src/OPENMP/*; do
  cmp -s "$f" "src/$(basename "$f")" || { echo "Install.sh did not install $(basename "$f")"; exit 1; }
done
(cd src/MESO-LUCIANI && sh Install.sh 0)
rm src/kokkos.h src/thr_omp.h
if ls src/*.cpp src/*.h 2>/dev/null | grep -q .; then echo "Install.sh 0 left files"; exit 1; fi
echo "Install.sh installs and uninstalls, the variants with their packages"
