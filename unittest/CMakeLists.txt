# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
find_package(GTest REQUIRED)

add_executable(test_meso_law cpp/test_meso_law.cpp)
target_include_directories(test_meso_law PRIVATE ${PKG})
target_link_libraries(test_meso_law PRIVATE GTest::gtest_main)
target_compile_definitions(test_meso_law PRIVATE
                           LJ_EXAMPLE="${CMAKE_SOURCE_DIR}/examples/lj-linearised/in.lj-linearised")
gtest_discover_tests(test_meso_law)

add_executable(test_plugin_init cpp/test_plugin_init.cpp)
target_include_directories(test_plugin_init PRIVATE ${LAMMPS_SOURCE_DIR})
target_compile_definitions(test_plugin_init PRIVATE ${LAMMPS_DEFINES} OMPI_SKIP_MPICXX)
target_link_libraries(test_plugin_init PRIVATE GTest::gtest ${LAMMPS_LIBRARY} MPI::MPI_CXX
                                               ${CMAKE_DL_LIBS})
target_compile_definitions(test_plugin_init PRIVATE
                           PLUGIN_PATH="$<TARGET_FILE:mesolucianiplugin>")
add_dependencies(test_plugin_init mesolucianiplugin)
gtest_discover_tests(test_plugin_init)

# The LAMMPS-level tests use Debian's python3-lammps, which works only with /usr/bin/python3.
# COST (seconds, measured, but `pytest` raised): on a clean clone, with no timings of its own
# yet, ctest -j starts the highest first.  The Debian lane goes first so that its explorer
# tests (a rate limit measured against the clock) do not run beside the accelerator lane's
# oversubscribed threads: there the flood test once saw no rejection.
find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
# With the 29Aug2024 plugin lane (below), the model's measurements (conftest.py) run once, in
# a test of their own there, and both suite lanes leave them out; the version-independent
# modules (conftest.py) run once, in the plugin lane, and the Debian lane leaves them out.
set(MESO_PLUGIN_LAMMPS_DIR "" CACHE PATH "build folder of a LAMMPS with the PLUGIN package")
set(MESO_PLUGIN_LAMMPS_SRC "" CACHE PATH "src/ folder of the tree that LAMMPS was built from")
set(PLUGIN_LANE OFF)
set(SUITE_SELECTION "")
set(DEBIAN_SELECTION "")
if(MESO_PLUGIN_LAMMPS_DIR AND EXISTS "${MESO_PLUGIN_LAMMPS_DIR}/liblammps.so")
  set(PLUGIN_LANE ON)
  set(SUITE_SELECTION -m "not measurement")
  set(DEBIAN_SELECTION -m "not measurement and not version_independent")
endif()
add_test(NAME pytest
         COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider ${DEBIAN_SELECTION}
                 ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR};MESO_LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  TIMEOUT 1500 COST 720)

# The doc figures are made by the styles themselves; keep the scripts working.
foreach(figure force_law ground_dimple)
  add_test(NAME doc_figure_${figure}
           COMMAND ${DEBIAN_PYTHON} ${CMAKE_SOURCE_DIR}/doc/figures/${figure}.py
                   ${CMAKE_BINARY_DIR}/doc/${figure}.png)
  set_tests_properties(doc_figure_${figure} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR}")
endforeach()

# `make install` into a temporary prefix; its commands run from a temporary folder.
add_test(NAME install_from_anywhere
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/from-anywhere.sh ${CMAKE_BINARY_DIR}
                 ${MESO_PYTHON_INSTALL_DIR})
set_tests_properties(install_from_anywhere PROPERTIES TIMEOUT 300)

find_program(VALGRIND valgrind)
if(VALGRIND)
  add_test(NAME memcheck_scenes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memcheck.sh $<TARGET_FILE:lmp-meso>)
  set_tests_properties(memcheck_scenes PROPERTIES TIMEOUT 600)
endif()

# The YAML cases of LAMMPS's own style testers (test_pair_style, test_bond_style,
# test_fix_timestep, built by cmake/build-style-tester.sh for each LAMMPS build).  Their
# reference values are checked against the law independently by python/test_force_style_refs.py.
file(GLOB PAIR_STYLE_CASES ${CMAKE_CURRENT_SOURCE_DIR}/force-styles/*-pair-meso_*.yaml)
file(GLOB BOND_STYLE_CASES ${CMAKE_CURRENT_SOURCE_DIR}/force-styles/bond-meso_*.yaml)
file(GLOB FIX_STYLE_CASES ${CMAKE_CURRENT_SOURCE_DIR}/force-styles/fix-timestep-meso_*.yaml)
set(MPI_ROOT_ENV "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# add_style_tester_tests(<lane> <LAMMPS build folder> [environment...]): every case through
# the testers of that build, as force_style_<lane>_<case>.
function(add_style_tester_tests lane build)
  set(env ${MPI_ROOT_ENV} ${ARGN})
  set(work ${CMAKE_BINARY_DIR}/force-styles/${lane})
  file(MAKE_DIRECTORY ${work})
  foreach(kind pair bond fix)
    if(kind STREQUAL "pair")
      set(tester test_pair_style)
      set(cases ${PAIR_STYLE_CASES})
    elseif(kind STREQUAL "bond")
      set(tester test_bond_style)
      set(cases ${BOND_STYLE_CASES})
    else()
      set(tester test_fix_timestep)
      set(cases ${FIX_STYLE_CASES})
    endif()
    foreach(case ${cases})
      get_filename_component(name ${case} NAME_WE)
      string(REGEX REPLACE "^(mol-pair-|atomic-pair-|bond-|fix-timestep-)" "" name ${name})
      add_test(NAME force_style_${lane}_${kind}_${name}
               COMMAND ${build}/style-tester/${tester} ${case} WORKING_DIRECTORY ${work})
      set_tests_properties(force_style_${lane}_${kind}_${name} PROPERTIES TIMEOUT 300
                           ENVIRONMENT "${env}")
    endforeach()
  endforeach()
endfunction()

# The OPENMP and KOKKOS stages of the pair tester (omp, kokkos_omp) once more, alone, for a
# build with both packages: a stage skips when its suffixed style is missing, and here that
# fails the test.  The ground fix's omp stage runs its plain fix when the variant is missing, so
# python/test_accelerators.py checks that the variant ran.
function(add_accelerator_tester_tests lane build)
  set(work ${CMAKE_BINARY_DIR}/force-styles/${lane}-accelerators)
  file(MAKE_DIRECTORY ${work})
  foreach(case ${PAIR_STYLE_CASES} ${CMAKE_CURRENT_SOURCE_DIR}/force-styles/fix-timestep-meso_ground.yaml)
    get_filename_component(name ${case} NAME_WE)
    if(name MATCHES "^fix-timestep-")
      set(tester test_fix_timestep)
      set(stages "FixTimestep.omp")
    else()
      set(tester test_pair_style)
      set(stages "PairStyle.omp:PairStyle.kokkos_omp")
    endif()
    string(REGEX REPLACE "^(mol-pair-|atomic-pair-|fix-timestep-)" "" name ${name})
    set(test force_style_${lane}_accelerators_${name})
    add_test(NAME ${test} COMMAND ${build}/style-tester/${tester} ${case} --gtest_filter=${stages}
             WORKING_DIRECTORY ${work})
    set_tests_properties(${test} PROPERTIES TIMEOUT 300 ENVIRONMENT "${MPI_ROOT_ENV}"
                         FAIL_REGULAR_EXPRESSION "SKIPPED")
  endforeach()
endfunction()

# `plugin load` for real, in the PLUGIN-enabled LAMMPS of cmake/build-lammps.sh (29Aug2024 from
# make test, which passes its build folder and source tree here): the plugin tests, then the
# whole suite again with that LAMMPS's Python module, its lmp and `plugin load` (conftest.py,
# MESO_LUCIANI_TARGET), then LAMMPS's style testers with the plugin auto-loaded from
# LAMMPS_PLUGIN_PATH.
if(PLUGIN_LANE)
  get_filename_component(PLUGIN_LAMMPS_TREE "${MESO_PLUGIN_LAMMPS_SRC}" DIRECTORY)
  meso_lammps_version("${MESO_PLUGIN_LAMMPS_SRC}" PLUGIN_LAMMPS_VERSION)
  set(PLUGIN_BUILD ${CMAKE_BINARY_DIR}/plugin-lammps)
  set(PLUGIN_TARGET_ENV
      "PYTHONPATH=${PLUGIN_LAMMPS_TREE}/python:${CMAKE_SOURCE_DIR}/python"
      "LD_LIBRARY_PATH=${MESO_PLUGIN_LAMMPS_DIR}"
      "MESO_LUCIANI_PLUGIN=${PLUGIN_BUILD}/mesolucianiplugin.so"
      "MESO_LUCIANI_LMP=${MESO_PLUGIN_LAMMPS_DIR}/lmp" "MESO_LUCIANI_TARGET=plugin"
      "MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR}" "MESO_LAMMPS_SOURCE_DIR=${MESO_PLUGIN_LAMMPS_SRC}"
      "MESO_EXPECT_LAMMPS=${PLUGIN_LAMMPS_VERSION}"
      ${MPI_ROOT_ENV} "OMPI_MCA_rmaps_base_oversubscribe=1")
  add_test(NAME plugin_load
           COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/plugin)
  set_tests_properties(plugin_load PROPERTIES ENVIRONMENT "${PLUGIN_TARGET_ENV}" TIMEOUT 600)
  add_test(NAME pytest_plugin_load
           COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider -rs ${SUITE_SELECTION}
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest_plugin_load PROPERTIES ENVIRONMENT "${PLUGIN_TARGET_ENV}" TIMEOUT 1500
                       COST 620)
  add_test(NAME pytest_measurements
           COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider -rs -m measurement
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest_measurements PROPERTIES ENVIRONMENT "${PLUGIN_TARGET_ENV}"
                       TIMEOUT 1500 COST 710)
  add_style_tester_tests(plugin ${MESO_PLUGIN_LAMMPS_DIR} "LAMMPS_PLUGIN_PATH=${PLUGIN_BUILD}")
endif()

# The in-tree builds (cmake/build-lammps-intree.sh; make test passes 29Aug2024's, with KOKKOS
# and OPENMP, and `make intree-lammps` also builds 29Sep2021's): each against the plugin, and
# LAMMPS's style testers on each.
set(MESO_INTREE_LAMMPS_DIRS "" CACHE STRING "build folders of LAMMPS with MESO-LUCIANI in-tree")
foreach(intree ${MESO_INTREE_LAMMPS_DIRS})
  if(NOT EXISTS "${intree}/lmp")
    message(FATAL_ERROR "MESO-LUCIANI: no lmp in the in-tree build ${intree}")
  endif()
  file(STRINGS "${intree}/../tree/src/version.h" version_line REGEX "LAMMPS_VERSION \"")
  string(REGEX REPLACE ".*\"([0-9]+) ([A-Za-z]+) ([0-9]+)\".*" "\\1\\2\\3" lane "${version_line}")
  add_test(NAME intree_build_${lane}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/intree.sh ${intree} $<TARGET_FILE:lmp-meso>)
  set_tests_properties(intree_build_${lane} PROPERTIES TIMEOUT 600 ENVIRONMENT "${MPI_ROOT_ENV}")
  add_style_tester_tests(intree${lane} ${intree})
  file(STRINGS "${intree}/CMakeCache.txt" kokkos_on REGEX "^PKG_KOKKOS:BOOL=(ON|on|1|TRUE|YES)$")
  if(kokkos_on)
    add_accelerator_tester_tests(intree${lane} ${intree})
    add_test(NAME accelerators_${lane}
             COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider -rs
                     ${CMAKE_CURRENT_SOURCE_DIR}/accelerators)
    set_tests_properties(accelerators_${lane} PROPERTIES TIMEOUT 2400 COST 380
                         ENVIRONMENT "MESO_KOKKOS_LMP=${intree}/lmp;${MPI_ROOT_ENV}")
  endif()
endforeach()

# The explorer in a real browser: Debian's chromium driven by playwright-core (installed by
# `make browser-deps` into unittest/browser/node_modules).  Exit code 77 = skipped (no chromium).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/browser/node_modules/playwright-core")
  add_test(NAME browser_explorer
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/explorer_e2e.mjs)
  set_tests_properties(browser_explorer PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
    ENVIRONMENT "OUT=${CMAKE_BINARY_DIR}/explorer-e2e;MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR}")
else()
  message(STATUS "MESO-LUCIANI: no node or no unittest/browser/node_modules: the browser test "
                 "is left out (make browser-deps installs it)")
endif()
