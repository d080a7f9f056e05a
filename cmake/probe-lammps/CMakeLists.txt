# A child configure that loads LAMMPS's CMake package config alone (CMakeLists.txt runs it before
# find_package). An exported config whose imported targets name a missing file (Debian's
# LAMMPSConfig.cmake imports LAMMPS::lmp, /usr/bin/lmp of the `lammps` package, beside the library of
# liblammps-dev) stops its configure with a FATAL_ERROR that no caller can catch: here it stops only
# this child, and the parent reads the cause from its output and builds the rest without pfsph-lammps.
cmake_minimum_required(VERSION 3.25)
project(pfsph_probe_lammps LANGUAGES CXX)
find_package(LAMMPS CONFIG)
if(NOT LAMMPS_FOUND)
  message(FATAL_ERROR "PFSPH-PROBE: no LAMMPS CMake package config found")
endif()
if(NOT TARGET LAMMPS::lammps)
  message(FATAL_ERROR "PFSPH-PROBE: the LAMMPS config defines no target LAMMPS::lammps")
endif()
message(STATUS "PFSPH-PROBE-OK ${LAMMPS_DIR}")
