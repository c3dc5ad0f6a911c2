# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Sourced by the LAMMPS build scripts: the cache folder and the offline googletest that
# LAMMPS's unittest/ CMake would otherwise download (a tarball of Debian's /usr/src/googletest).
cache=${MESO_CACHE:-/var/cache/meso-luciani}
mkdir -p "$cache"
gtest_version=$(dpkg-query -W -f='${Version}' googletest)
gtest_tarball="$cache/googletest-$gtest_version.tar.gz"
if [ ! -f "$gtest_tarball" ]; then
  tar -C /usr/src -czf "$gtest_tarball.tmp" googletest
  mv "$gtest_tarball.tmp" "$gtest_tarball"
fi
gtest_options="-DGTEST_URL=file://$gtest_tarball -DGTEST_MD5=$(md5sum "$gtest_tarball" | cut -c1-32)"
