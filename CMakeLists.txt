# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
cmake_minimum_required(VERSION 3.16)
# The version's one home is the Python package (meso_luciani.__version__).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/python/meso_luciani/__init__.py MESO_VERSION_LINE
     REGEX "^__version__ = \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
string(REGEX REPLACE "^__version__ = \"([0-9.]+)\"$" "\\1" MESO_VERSION "${MESO_VERSION_LINE}")
project(meso_luciani LANGUAGES CXX VERSION ${MESO_VERSION})
message(STATUS "MESO-LUCIANI ${PROJECT_VERSION}")

# LAMMPS's default standard: the package must build wherever LAMMPS itself does.
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The plugin must be compiled against the headers of the LAMMPS it is loaded into:
# a LAMMPS source tree (its src/ holds every header, fmt/ and lammpsplugin.h among them).
# LAMMPS_BUILD_DIR, a LAMMPS's CMake build folder, gives its sources, library and defines
# (cmake/LammpsBuild.cmake); or name the three below yourself.
set(LAMMPS_BUILD_DIR "" CACHE PATH "build folder of a LAMMPS built with CMake (sets the three below)")
set(LAMMPS_SOURCE_DIR "" CACHE PATH "src/ folder of the LAMMPS source tree to build against")
set(LAMMPS_DEFINES "LAMMPS_SMALLBIG" CACHE STRING "size and feature defines LAMMPS was built with")
if(LAMMPS_BUILD_DIR)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/LammpsBuild.cmake)
  meso_from_lammps_build("${LAMMPS_BUILD_DIR}")
endif()
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/lammpsplugin.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' has no lammpsplugin.h; "
                      "point it at the src/ folder of the LAMMPS tree (make does this for you)")
endif()
find_library(LAMMPS_LIBRARY NAMES lammps REQUIRED
             DOC "liblammps shared library the launcher and tests link to")

# LAMMPS defines no version number macro; its CMake reads src/version.h, and so do we.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/LammpsVersion.cmake)
meso_lammps_version("${LAMMPS_SOURCE_DIR}" LAMMPS_VERSION_NUMBER)
message(STATUS "MESO-LUCIANI: LAMMPS ${LAMMPS_VERSION_NUMBER}, headers ${LAMMPS_SOURCE_DIR}, "
               "library ${LAMMPS_LIBRARY}")

find_package(MPI REQUIRED COMPONENTS CXX)

set(PKG ${CMAKE_SOURCE_DIR}/src/MESO-LUCIANI)
file(GLOB PKG_SOURCES CONFIGURE_DEPENDS ${PKG}/*.cpp)
# The one register-all function and lammpsplugin_init: outside the package folder, so that an
# in-tree copy of src/MESO-LUCIANI does not compile a plugin entry point into liblammps.
set(LOADER ${CMAKE_SOURCE_DIR}/src/plugin)

# Compiled once, used by the plugin and the launcher alike.
add_library(meso_luciani_objects OBJECT ${PKG_SOURCES} ${LOADER}/meso_luciani_plugin.cpp)
set_source_files_properties(${LOADER}/meso_luciani_plugin.cpp PROPERTIES
                            COMPILE_DEFINITIONS MESO_LUCIANI_VERSION="${PROJECT_VERSION}")
set_target_properties(meso_luciani_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(meso_luciani_objects PUBLIC ${PKG} ${LOADER} ${LAMMPS_SOURCE_DIR})
# Open MPI's C++ bindings leave MPI::Datatype::Free undefined in a plugin.
target_compile_definitions(meso_luciani_objects PUBLIC ${LAMMPS_DEFINES} OMPI_SKIP_MPICXX
                           MPICH_SKIP_MPICXX LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER})
# sqrt of a distance never needs errno; without this GCC guards every sqrtsd with a branch.
target_compile_options(meso_luciani_objects PRIVATE -Wall -Wextra -fno-math-errno)
target_link_libraries(meso_luciani_objects PUBLIC MPI::MPI_CXX)

# The /omp variants (src/OPENMP) come with the plugin where the LAMMPS it is built for has the
# OPENMP package, that is, where its library exports ThrOMP: they derive from ThrOMP, so in a
# LAMMPS without that package a plugin holding them would not load at all.
set(MESO_PLUGIN_OPENMP AUTO CACHE STRING
    "the /omp variants in the plugin: AUTO (where LAMMPS has OPENMP), ON or OFF")
set_property(CACHE MESO_PLUGIN_OPENMP PROPERTY STRINGS AUTO ON OFF)
set(PLUGIN_OPENMP ${MESO_PLUGIN_OPENMP})
if(MESO_PLUGIN_OPENMP STREQUAL AUTO)
  execute_process(COMMAND ${CMAKE_NM} -D --defined-only ${LAMMPS_LIBRARY}
                  COMMAND grep -q -m 1 _ZN9LAMMPS_NS6ThrOMP RESULT_VARIABLE no_thr_omp
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_thr_omp EQUAL 0)
    set(PLUGIN_OPENMP ON)
  else()
    set(PLUGIN_OPENMP OFF)
  endif()
elseif(NOT MESO_PLUGIN_OPENMP MATCHES "^(ON|OFF)$")
  message(FATAL_ERROR "MESO_PLUGIN_OPENMP='${MESO_PLUGIN_OPENMP}': expected AUTO, ON or OFF")
endif()
if(PLUGIN_OPENMP)
  if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/OPENMP/thr_omp.h")
    message(FATAL_ERROR "MESO_PLUGIN_OPENMP: ${LAMMPS_SOURCE_DIR}/OPENMP has no thr_omp.h")
  endif()
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  file(GLOB OMP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/OPENMP/*.cpp)
  target_sources(meso_luciani_objects PRIVATE ${OMP_SOURCES})
  target_include_directories(meso_luciani_objects PUBLIC ${CMAKE_SOURCE_DIR}/src/OPENMP
                                                         ${LAMMPS_SOURCE_DIR}/OPENMP)
  target_compile_definitions(meso_luciani_objects PUBLIC MESO_PLUGIN_OPENMP)
  target_link_libraries(meso_luciani_objects PUBLIC OpenMP::OpenMP_CXX)
endif()
message(STATUS "MESO-LUCIANI: /omp variants in the plugin: ${PLUGIN_OPENMP}")

add_library(mesolucianiplugin MODULE $<TARGET_OBJECTS:meso_luciani_objects>)
set_target_properties(mesolucianiplugin PROPERTIES PREFIX "" SUFFIX ".so")
target_link_libraries(mesolucianiplugin PRIVATE meso_luciani_objects ${LAMMPS_LIBRARY})
target_link_options(mesolucianiplugin PRIVATE -Wl,--no-undefined)

add_executable(lmp-meso tools/lmp_meso.cpp $<TARGET_OBJECTS:meso_luciani_objects>)
target_link_libraries(lmp-meso PRIVATE meso_luciani_objects ${LAMMPS_LIBRARY})

# `make install` (cmake --install): lmp-meso on PATH, the plugin, the examples, and the Python
# package where Debian's /usr/bin/python3 looks (for the default prefix /usr/local,
# /usr/local/lib/python3.X/dist-packages), with a file that tells it where the rest went.
include(GNUInstallDirs)
execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE MESO_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
set(MESO_PYTHON_INSTALL_DIR "lib/python${MESO_PYTHON_VERSION}/dist-packages" CACHE STRING
    "Where, under the install prefix, the meso_luciani Python package goes")
set(MESO_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/meso-luciani")
# keep the rpath of a LAMMPS outside the system library path (a 29Aug2024 build)
set_target_properties(lmp-meso mesolucianiplugin PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS lmp-meso RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mesolucianiplugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/meso-luciani)
install(DIRECTORY examples/ DESTINATION ${MESO_DATA_INSTALL_DIR}/examples
        PATTERN "log.*" EXCLUDE)
install(DIRECTORY python/meso_luciani DESTINATION ${MESO_PYTHON_INSTALL_DIR}
        PATTERN "__pycache__" EXCLUDE PATTERN "node_modules" EXCLUDE)
install(CODE "
  set(prefix \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}\")
  file(WRITE \"\${prefix}/${MESO_PYTHON_INSTALL_DIR}/meso_luciani/_installed.py\"
    \"# Written by make install: where the installed package finds the rest.\\n\"
    \"PLUGIN = '\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/meso-luciani/mesolucianiplugin.so'\\n\"
    \"EXAMPLES = '\${CMAKE_INSTALL_PREFIX}/${MESO_DATA_INSTALL_DIR}/examples'\\n\")
")

include(CTest)
if(BUILD_TESTING)
  find_package(GTest)
  if(GTest_FOUND)
    add_subdirectory(unittest)
  else()
    message(STATUS "MESO-LUCIANI: no GoogleTest: tests left out (the plugin builds as usual)")
  endif()
endif()
