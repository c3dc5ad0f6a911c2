# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# meso_lammps_version(<src dir> <out var>): the version of the LAMMPS tree as a number
# (20240829 for "29 Aug 2024"), read from its src/version.h as LAMMPS's own CMake does;
# a fatal error for a tree older than the oldest supported release, and a warning for one newer
# than the newest tested (meso_lammps_compat.h may not cover its API: doc/building.md's table).
set(MESO_OLDEST_LAMMPS 20210929)
set(MESO_NEWEST_TESTED_LAMMPS 20240829)
set(MESO_TESTED_LAMMPS "29Sep2021 (Debian bookworm's 29Sep2021 Update 2) and 29Aug2024")

function(meso_lammps_version src out)
  if(NOT EXISTS "${src}/version.h")
    message(FATAL_ERROR "MESO-LUCIANI: '${src}' has no version.h: point LAMMPS_SOURCE_DIR at "
                        "the src/ folder of a LAMMPS tree")
  endif()
  file(STRINGS "${src}/version.h" line REGEX "^#define LAMMPS_VERSION \"")
  if(NOT line MATCHES "\"([0-9]+) ([A-Za-z]+) ([0-9][0-9][0-9][0-9])\"")
    message(FATAL_ERROR "MESO-LUCIANI: cannot read the version from ${src}/version.h ('${line}')")
  endif()
  set(day ${CMAKE_MATCH_1})
  set(name ${CMAKE_MATCH_2})
  set(year ${CMAKE_MATCH_3})
  set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND months "${name}" month)
  if(month LESS 0)
    message(FATAL_ERROR "MESO-LUCIANI: unknown month '${name}' in ${src}/version.h")
  endif()
  math(EXPR number "${year} * 10000 + (${month} + 1) * 100 + ${day}")
  if(number LESS MESO_OLDEST_LAMMPS)
    message(FATAL_ERROR "MESO-LUCIANI: LAMMPS ${day} ${name} ${year} (${number}) in ${src} is "
                        "too old: the package needs LAMMPS 29Sep2021 or newer (tested: "
                        "${MESO_TESTED_LAMMPS})")
  endif()
  if(number GREATER MESO_NEWEST_TESTED_LAMMPS)
    message(WARNING "MESO-LUCIANI: LAMMPS ${day} ${name} ${year} (${number}) in ${src} is newer "
                    "than the versions this package is tested with (${MESO_TESTED_LAMMPS}): "
                    "its compatibility layer (src/MESO-LUCIANI/meso_lammps_compat.h) may not "
                    "cover that version's API.  If it builds, run `make test` against it, and "
                    "see doc/building.md for the versions tried.")
  endif()
  set(${out} ${number} PARENT_SCOPE)
endfunction()
