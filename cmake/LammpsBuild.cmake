# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# meso_from_lammps_build(<build folder>): a user's own LAMMPS, from the folder it was configured
# and built in with CMake.  Its CMakeCache.txt says where its sources are (the src/ beside the
# cmake/ folder it was configured from), the build holds its shared library, and the cache
# holds the defines that change the layout of LAMMPS's classes (cmake/lammps-defines.sh: its
# size model LAMMPS_SMALLBIG, LAMMPS_BIGBIG or LAMMPS_SMALLSMALL, and LAMMPS_EXCEPTIONS where
# the version still has it as an option).  The other defines such a LAMMPS prints
# (LAMMPS_MEMALIGN, LAMMPS_JPEG, LMP_PLUGIN, ...) change nothing a plugin sees.  Sets
# LAMMPS_SOURCE_DIR, LAMMPS_LIBRARY and LAMMPS_DEFINES in the cache.
set(MESO_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})

function(meso_from_lammps_build build)
  # An installed LAMMPS (cmake --install, what find_package(LAMMPS) finds) keeps only the
  # headers of its library interface in include/lammps: no version.h, lammpsplugin.h or
  # neigh_request.h, which a style needs.  So it cannot build a plugin; its build folder can.
  file(GLOB installed "${build}/lib*/cmake/LAMMPS/LAMMPSConfig.cmake")
  if(NOT EXISTS "${build}/CMakeCache.txt" AND installed)
    message(FATAL_ERROR "MESO-LUCIANI: LAMMPS_BUILD_DIR='${build}' is an installed LAMMPS: its "
                        "include/lammps has only the headers of LAMMPS's library interface, "
                        "not version.h, lammpsplugin.h and the others a pair style or fix "
                        "needs.  Point LAMMPS_BUILD_DIR at the folder LAMMPS was built in, or "
                        "give its source tree with -DLAMMPS_SOURCE_DIR=.../src and "
                        "-DLAMMPS_LIBRARY=.../liblammps.so (doc/building.md)")
  endif()
  if(NOT EXISTS "${build}/CMakeCache.txt")
    message(FATAL_ERROR "MESO-LUCIANI: LAMMPS_BUILD_DIR='${build}' has no CMakeCache.txt: point "
                        "it at the folder where LAMMPS was configured and built with CMake")
  endif()
  load_cache("${build}" READ_WITH_PREFIX LMP_ lammps_SOURCE_DIR BUILD_SHARED_LIBS BUILD_MPI PKG_PLUGIN)
  if(NOT LMP_lammps_SOURCE_DIR)
    message(FATAL_ERROR "MESO-LUCIANI: ${build}/CMakeCache.txt is not a LAMMPS build's (no "
                        "lammps_SOURCE_DIR)")
  endif()
  if(NOT LMP_BUILD_SHARED_LIBS)
    message(FATAL_ERROR "MESO-LUCIANI: the LAMMPS in ${build} was built as a static library; "
                        "a plugin needs liblammps.so: configure LAMMPS with "
                        "-DBUILD_SHARED_LIBS=on and build it again")
  endif()
  # A serial LAMMPS (its STUBS mpi.h) and the system MPI the plugin links would disagree on
  # every MPI type: refused rather than a silent ABI mismatch.
  if(DEFINED LMP_BUILD_MPI AND NOT LMP_BUILD_MPI)
    message(FATAL_ERROR "MESO-LUCIANI: the LAMMPS in ${build} was built without MPI "
                        "(BUILD_MPI=off, LAMMPS's serial STUBS): the plugin is compiled against "
                        "the system MPI, whose types its mpi.h does not share.  Configure LAMMPS "
                        "with -DBUILD_MPI=on, or build it in-tree with this package "
                        "(doc/building.md)")
  endif()
  get_filename_component(src "${LMP_lammps_SOURCE_DIR}/../src" ABSOLUTE)
  set(library "${build}/liblammps${CMAKE_SHARED_LIBRARY_SUFFIX}")
  if(NOT EXISTS "${library}")
    message(FATAL_ERROR "MESO-LUCIANI: no ${library}: build that LAMMPS first "
                        "(cmake --build ${build})")
  endif()
  # The define rule has one home, shared with the Makefile's builds and LAMMPS's testers.
  execute_process(COMMAND bash ${MESO_CMAKE_DIR}/lammps-defines.sh ${build}
                  OUTPUT_VARIABLE defines OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "MESO-LUCIANI: cannot read the defines of ${build}")
  endif()
  if(NOT LMP_PKG_PLUGIN)
    message(WARNING "MESO-LUCIANI: the LAMMPS in ${build} has no PLUGIN package: the plugin "
                    "builds, but only Python's meso_luciani.load() and lmp-meso can load it "
                    "(no `plugin load`)")
  endif()
  set(LAMMPS_SOURCE_DIR "${src}" CACHE PATH "src/ folder of the LAMMPS source tree" FORCE)
  set(LAMMPS_LIBRARY "${library}" CACHE FILEPATH "liblammps shared library" FORCE)
  set(LAMMPS_DEFINES "${defines}" CACHE STRING "size and feature defines LAMMPS was built with"
      FORCE)
  message(STATUS "MESO-LUCIANI: from the LAMMPS build ${build}: defines ${defines}")
endfunction()
