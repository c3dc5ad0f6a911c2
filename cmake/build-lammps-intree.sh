#!/usr/bin/env bash
# The in-tree build: src/MESO-LUCIANI copied into (a copy of) a LAMMPS source tree, whose CMake
# compiles every style source it finds in src/ and registers every PairStyle()/FixStyle() header
# there.  Minimal packages (GRANULAR, MOLECULE), MPI, exceptions.  Cached outside the clone,
# keyed by the tree and options; a changed package file only recompiles itself.
# Also builds LAMMPS's own force-style tester (unittest/force-styles, target test_pair_style),
# offline: its googletest download is pointed at a tarball of Debian's /usr/src/googletest.
# Prints the build folder (with its lmp and unittest/force-styles/test_pair_style) on its last line.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
src=${LAMMPS_SOURCE_DIR:-$(bash "$here/cmake/setup-debian.sh" | tail -n 1)}
tree=$(cd "$src/.." && pwd)
options="-DPKG_GRANULAR=on -DPKG_MOLECULE=on -DBUILD_MPI=on -DLAMMPS_EXCEPTIONS=on
 -DCMAKE_BUILD_TYPE=Release -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=off
 -DENABLE_TESTING=on"
key=$(printf '%s\n%s\n' "$tree" "$options" | md5sum | cut -c1-12)
cache=${MESO_CACHE:-/var/cache/meso-luciani}
gtest_version=$(dpkg-query -W -f='${Version}' googletest)
gtest_tarball="$cache/googletest-$gtest_version.tar.gz"
if [ ! -f "$gtest_tarball" ]; then
  tar -C /usr/src -czf "$gtest_tarball.tmp" googletest
  mv "$gtest_tarball.tmp" "$gtest_tarball"
fi
gtest_options="-DGTEST_URL=$gtest_tarball -DGTEST_MD5=$(md5sum "$gtest_tarball" | cut -c1-32)"
copy="$cache/lammps-intree-$key/tree"
build="$cache/lammps-intree-$key/build"
if [ ! -d "$copy/unittest" ]; then
  mkdir -p "$copy"
  cp -a "$tree/cmake" "$tree/src" "$tree/unittest" "$tree/potentials" "$copy/"
fi
# The package, as `make yes-meso-luciani` would place it.  Only files whose content differs are
# copied, so the others keep their timestamps and the incremental build recompiles just those.
for f in "$here"/src/MESO-LUCIANI/*.cpp "$here"/src/MESO-LUCIANI/*.h; do
  cmp -s "$f" "$copy/src/$(basename "$f")" || cp "$f" "$copy/src/"
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "build-lammps-intree: configuring LAMMPS with MESO-LUCIANI in-tree in $build" >&2
  mkdir -p "$build"
  # shellcheck disable=SC2086
  cmake -S "$copy/cmake" -B "$build" $options $gtest_options >"$build/configure.log" 2>&1 ||
    { tail -n 30 "$build/configure.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$(nproc)" --target lmp test_pair_style >"$build/build.log" 2>&1 ||
  { tail -n 30 "$build/build.log" >&2; exit 1; }
echo "$build"
