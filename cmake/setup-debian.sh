#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# Installs everything MESO-LUCIANI needs on Debian bookworm and fetches the LAMMPS source tree whose
# headers exactly match Debian's liblammps (it ships neither fmt/ nor lammpsplugin.h).
# Idempotent: a second call checks and returns in well under a second.
# Prints the LAMMPS source directory on its last line.
set -euo pipefail

cache=${MESO_CACHE:-/var/cache/meso-luciani}
packages=(lammps liblammps-dev python3-lammps python3-numpy python3-scipy python3-pytest python3-matplotlib
          openmpi-bin libopenmpi-dev cmake g++ make libgtest-dev googletest dpkg-dev valgrind
          libyaml-dev python3-yaml libpng-dev libjpeg-dev zlib1g-dev
          python3-aiohttp chromium clang-format ccache
          ffmpeg python3-skimage blender)         # movies, surfaces, renders (doc/animation.md)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
sudo=""
[ "$(id -u)" -ne 0 ] && sudo=sudo
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

version=$(dpkg-query -W -f='${Version}' liblammps-dev)
src=$(ls -d "$cache"/lammps-[0-9]*+ds*/src 2>/dev/null | head -n 1 || true)
stamp="$cache/source-version"
if [ -z "$src" ] || [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$version" ]; then
  srcs=/etc/apt/sources.list.d/meso-luciani-deb-src.sources
  if [ ! -f "$srcs" ]; then
    echo "setup: adding a deb-src entry for bookworm to fetch the matching LAMMPS headers" >&2
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm bookworm-updates\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      | $sudo tee "$srcs" >/dev/null
    $sudo apt-get update -qq >&2
  fi
  # only the old source package: the cache also holds the LAMMPS builds of the other scripts
  $sudo rm -rf "$cache"/lammps-[0-9]*+ds* "$cache"/lammps_*
  $sudo mkdir -p "$cache"
  (cd "$cache" && $sudo apt-get source -qq "lammps=$version" >&2)
  echo "$version" | $sudo tee "$stamp" >/dev/null
  src=$(ls -d "$cache"/lammps-[0-9]*+ds*/src | head -n 1)
fi
echo "$src"
