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
find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME pytest
         COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR};MESO_LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  TIMEOUT 1500)

# The doc figures are made by the styles themselves; keep the scripts working.
foreach(figure force_law ground_dimple)
  add_test(NAME doc_figure_${figure}
           COMMAND ${DEBIAN_PYTHON} ${CMAKE_SOURCE_DIR}/doc/figures/${figure}.py
                   ${CMAKE_BINARY_DIR}/doc/${figure}.png)
  set_tests_properties(doc_figure_${figure} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR}")
endforeach()

find_program(VALGRIND valgrind)
if(VALGRIND)
  add_test(NAME memcheck_scenes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memcheck.sh $<TARGET_FILE:lmp-meso>)
  set_tests_properties(memcheck_scenes PROPERTIES TIMEOUT 600)
endif()

# `plugin load` for real, in the PLUGIN-enabled LAMMPS of cmake/build-lammps.sh (make test
# builds it and passes its folder here): the plugin tests, then the whole suite again with
# that LAMMPS's Python module, its lmp and `plugin load` (conftest.py, MESO_LUCIANI_TARGET).
set(MESO_PLUGIN_LAMMPS_DIR "" CACHE PATH "build folder of a LAMMPS with the PLUGIN package")
if(MESO_PLUGIN_LAMMPS_DIR AND EXISTS "${MESO_PLUGIN_LAMMPS_DIR}/liblammps.so")
  get_filename_component(LAMMPS_TREE "${LAMMPS_SOURCE_DIR}" DIRECTORY)
  set(PLUGIN_TARGET_ENV
      "PYTHONPATH=${LAMMPS_TREE}/python:${CMAKE_SOURCE_DIR}/python"
      "LD_LIBRARY_PATH=${MESO_PLUGIN_LAMMPS_DIR}"
      "MESO_LUCIANI_PLUGIN=${CMAKE_BINARY_DIR}/plugin-lammps/mesolucianiplugin.so"
      "MESO_LUCIANI_LMP=${MESO_PLUGIN_LAMMPS_DIR}/lmp" "MESO_LUCIANI_TARGET=plugin"
      "MESO_LUCIANI_BUILD=${CMAKE_BINARY_DIR}" "MESO_LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR}"
      "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
      "OMPI_MCA_rmaps_base_oversubscribe=1")
  add_test(NAME plugin_load
           COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/plugin)
  set_tests_properties(plugin_load PROPERTIES ENVIRONMENT "${PLUGIN_TARGET_ENV}" TIMEOUT 600)
  add_test(NAME pytest_plugin_load
           COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider -rs ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest_plugin_load PROPERTIES ENVIRONMENT "${PLUGIN_TARGET_ENV}" TIMEOUT 1500)
endif()

# The in-tree build (cmake/build-lammps-intree.sh), against the plugin.
set(MESO_INTREE_LAMMPS_DIR "" CACHE PATH "build folder of a LAMMPS with MESO-LUCIANI in-tree")
if(MESO_INTREE_LAMMPS_DIR AND EXISTS "${MESO_INTREE_LAMMPS_DIR}/lmp")
  add_test(NAME intree_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/intree.sh ${MESO_INTREE_LAMMPS_DIR}
                   $<TARGET_FILE:lmp-meso>)
  set_tests_properties(intree_build PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()

# LAMMPS's own force-style tester (unittest/force-styles/test_pair_style of the same tree, built
# with the in-tree LAMMPS) on our YAML cases.  Their reference values are checked against the
# law independently by python/test_force_style_refs.py.
set(PAIR_STYLE_TESTER "${MESO_INTREE_LAMMPS_DIR}/unittest/force-styles/test_pair_style")
if(MESO_INTREE_LAMMPS_DIR AND EXISTS "${PAIR_STYLE_TESTER}")
  file(GLOB FORCE_STYLE_CASES ${CMAKE_CURRENT_SOURCE_DIR}/force-styles/mol-pair-meso_*.yaml)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/force-styles)
  foreach(case ${FORCE_STYLE_CASES})
    get_filename_component(name ${case} NAME_WE)
    string(REPLACE "mol-pair-" "" name ${name})
    add_test(NAME force_style_${name} COMMAND ${PAIR_STYLE_TESTER} ${case}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/force-styles)
    set_tests_properties(force_style_${name} PROPERTIES TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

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
