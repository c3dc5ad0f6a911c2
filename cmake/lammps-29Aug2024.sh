#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Unpacks the LAMMPS 29Aug2024 source into the cache, once, and prints its src/ folder on the
# last line.  The source is, in this order: MESO_LAMMPS_TARBALL; ../shared/lammps beside the
# clone (this project's machines); else the upstream release, fetched from MESO_LAMMPS_URL
# (default: the stable_29Aug2024 tag's archive on GitHub; a file:// URL works too) and kept in
# the cache.  Whatever it came from must say "29 Aug 2024" in its src/version.h.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cache=${MESO_CACHE:-/var/cache/meso-luciani}
tree="$cache/lammps-29Aug2024"
url=${MESO_LAMMPS_URL:-https://github.com/lammps/lammps/archive/refs/tags/stable_29Aug2024.tar.gz}
shared="$here/../shared/lammps/lammps-29Aug2024.tar.xz"
if [ ! -f "$tree/.unpacked" ]; then
  mkdir -p "$cache"
  if [ -n "${MESO_LAMMPS_TARBALL:-}" ]; then
    tarball=$MESO_LAMMPS_TARBALL
    [ -f "$tarball" ] || { echo "lammps-29Aug2024: no tarball at $tarball (MESO_LAMMPS_TARBALL)" >&2; exit 1; }
  elif [ -f "$shared" ]; then
    tarball=$shared
  else
    tarball="$cache/downloads/$(basename "${url%%\?*}")"
    if [ ! -f "$tarball" ]; then
      echo "lammps-29Aug2024: fetching $url" >&2
      mkdir -p "$cache/downloads"
      # Python's urllib: https and file:// alike, and no curl or wget needed
      /usr/bin/env python3 - "$url" "$tarball.part" <<'EOF' ||
import shutil, sys, urllib.request
with urllib.request.urlopen(sys.argv[1], timeout=120) as response, open(sys.argv[2], "wb") as out:
    shutil.copyfileobj(response, out)
EOF
        { rm -f "$tarball.part"
          echo "lammps-29Aug2024: no tarball at $shared, and fetching $url failed.  Either" \
               "put LAMMPS 29Aug2024's source tarball there or name it with MESO_LAMMPS_TARBALL," \
               "or set MESO_LAMMPS_URL to where the release can be fetched (file:// works)." >&2
          exit 1; }
      mv "$tarball.part" "$tarball"
    fi
  fi
  echo "lammps-29Aug2024: unpacking $tarball into $cache" >&2
  # The tarball's one top folder (lammps-29Aug2024/ here, lammps-stable_29Aug2024/ upstream)
  # becomes $tree.
  scratch=$(mktemp -d "$cache/unpack.XXXXXX")
  trap 'rm -rf "$scratch"' EXIT
  tar -C "$scratch" -xf "$tarball" ||
    { echo "lammps-29Aug2024: cannot unpack $tarball" >&2; exit 1; }
  top=("$scratch"/*)
  if [ ${#top[@]} -ne 1 ] || ! grep -qs '"29 Aug 2024"' "${top[0]}/src/version.h"; then
    echo "lammps-29Aug2024: $tarball is not LAMMPS 29 Aug 2024 (no src/version.h saying so" \
         "in its one top folder)" >&2
    exit 1
  fi
  rm -rf "$tree"
  mv "${top[0]}" "$tree"
  touch "$tree/.unpacked"
fi
echo "$tree/src"
