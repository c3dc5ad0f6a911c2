# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# LAMMPS's own style testers (test_pair_style, test_bond_style, test_fix_timestep), compiled
# from the unittest/force-styles sources of the LAMMPS tree under test and linked to that
# tree's shared liblammps.  Nothing of LAMMPS is copied: the sources are read in place.  This
# replaces LAMMPS's ENABLE_TESTING, which configures every unit test of the tree and, in the
# 29Aug2024 tarball, needs examples/ folders the tarball leaves out.
cmake_minimum_required(VERSION 3.16)
project(meso_style_tester LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(LAMMPS_TREE "" CACHE PATH "root of the LAMMPS source tree (src/ and unittest/ inside)")
set(LAMMPS_LIBRARY "" CACHE FILEPATH "that tree's shared liblammps")
set(LAMMPS_DEFINES "LAMMPS_SMALLBIG" CACHE STRING "the defines that liblammps was built with")
set(TESTER ${LAMMPS_TREE}/unittest/force-styles)
if(NOT EXISTS ${TESTER}/test_pair_style.cpp OR NOT EXISTS ${LAMMPS_LIBRARY})
  message(FATAL_ERROR "style tester: need LAMMPS_TREE with unittest/force-styles and LAMMPS_LIBRARY")
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)
find_library(YAML_LIBRARY NAMES yaml REQUIRED)
find_path(YAML_INCLUDE_DIR yaml.h REQUIRED)

add_library(style_tests STATIC ${TESTER}/yaml_writer.cpp ${TESTER}/error_stats.cpp
                               ${TESTER}/test_config_reader.cpp ${TESTER}/test_main.cpp)
target_compile_definitions(style_tests PRIVATE TEST_INPUT_FOLDER=${TESTER}/tests)
target_compile_definitions(style_tests PUBLIC ${LAMMPS_DEFINES} OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_include_directories(style_tests PUBLIC ${LAMMPS_TREE}/src ${TESTER} ${YAML_INCLUDE_DIR})
target_link_libraries(style_tests PUBLIC GTest::gmock GTest::gtest ${YAML_LIBRARY} ${LAMMPS_LIBRARY}
                                         MPI::MPI_CXX)

foreach(tester test_pair_style test_bond_style test_fix_timestep)
  add_executable(${tester} ${TESTER}/${tester}.cpp)
  target_link_libraries(${tester} PRIVATE style_tests)
endforeach()
