cmake_minimum_required(VERSION 3.25)
project(pfsph VERSION 0.1.0 LANGUAGES CXX)

# pfsph: pairwise-force SPH (Kordilla, Geyer, Tartakovsky) for droplet and film flow on fractures.
# Layout: model/ (the physics, once) -> core/ (state, backend interface, time loop) -> io/ (scenes,
# files) ; reference/ and optimized/ implement the backend interface ; runs/ (backend factory, run
# assembly) ; the suites ; app/ is the `pfsph` program. tools/check_layering.py checks the order.
# See docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PFSPH_WERROR "Treat warnings as errors (CI)" OFF)
option(PFSPH_COVERAGE "Instrument for gcov/gcovr" OFF)
option(PFSPH_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PFSPH_FUZZ "libFuzzer targets (clang only; scripts/fuzz): every library built with fuzzer-no-link + ASan + UBSan" OFF)
option(PFSPH_TESTS "Build the tests" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_path(TOML11_INCLUDE_DIR toml.hpp REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(pfsph_warnings INTERFACE)
target_compile_options(pfsph_warnings INTERFACE -Wall -Wextra $<$<BOOL:${PFSPH_WERROR}>:-Werror>)
# The instrumented builds' optimisation (issue 32: the test command within 30 minutes). gcc places the
# gcov counters early, on blocks that keep their source lines through later optimisation, so -O1 still
# maps lines (docs/architecture.md gives the coverage measured at both levels); the tests run several
# times faster than at -O0 -fno-inline. ASan's documentation recommends -O1 for reasonable speed with
# exact reports (-fno-omit-frame-pointer kept).
set(PFSPH_COVERAGE_FLAGS "-O1" CACHE STRING "Optimisation of the coverage build (gcov counts lines at any level)")
set(PFSPH_SANITIZE_FLAGS "-O1" CACHE STRING "Optimisation of the sanitizer build")
separate_arguments(_pfsph_cov_flags UNIX_COMMAND "${PFSPH_COVERAGE_FLAGS}")
separate_arguments(_pfsph_san_flags UNIX_COMMAND "${PFSPH_SANITIZE_FLAGS}")
if(PFSPH_COVERAGE)
  target_compile_options(pfsph_warnings INTERFACE --coverage ${_pfsph_cov_flags})
  target_link_options(pfsph_warnings INTERFACE --coverage)
endif()
if(PFSPH_SANITIZE)
  # -Wno-maybe-uninitialized: at -O1 with ASan, gcc 12 reports libstdc++'s own std::regex state move
  # (bits/regex_automaton.h, included by io/run_folder.cpp) as maybe uninitialised, a false positive of
  # the instrumented flow analysis that -Werror turned into a failed build; the Release build (-O3,
  # -Werror) keeps the warning for the project's code.
  target_compile_options(pfsph_warnings INTERFACE ${_pfsph_san_flags} -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  target_link_options(pfsph_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(PFSPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PFSPH_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz does)")
  endif()
  target_compile_options(pfsph_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(pfsph_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Build provenance (git describe), refreshed at every build.
set(PFSPH_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/pfsph_version.hpp)
add_custom_target(pfsph_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${PFSPH_VERSION_HEADER}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}$<$<BOOL:${PFSPH_COVERAGE}>:+coverage>$<$<BOOL:${PFSPH_SANITIZE}>:+sanitize>
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PFSPH_VERSION_HEADER}
  COMMENT "pfsph version header")

# model/: kernels, EOS, pair terms, noise, effects, box. Depends on nothing else of the project.
add_library(pfsph_model STATIC model/interaction.cpp model/eos.cpp model/effects.cpp)
target_include_directories(pfsph_model PUBLIC ${CMAKE_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(pfsph_model PUBLIC Eigen3::Eigen GSL::gsl PRIVATE pfsph_warnings)

# core/: particles, backend interface, time loop, guards, observables.
add_library(pfsph_core STATIC core/particles.cpp core/backend.cpp core/run_config.cpp core/timestep.cpp
                              core/observables.cpp core/drop_shape.cpp core/contact_line.cpp core/wall_force.cpp
                              core/simulation.cpp core/structure.cpp)
target_link_libraries(pfsph_core PUBLIC pfsph_model OpenMP::OpenMP_CXX PRIVATE pfsph_warnings)

# reference/: the all-pairs serial backend.
add_library(pfsph_reference STATIC reference/reference_backend.cpp)
target_link_libraries(pfsph_reference PUBLIC pfsph_core PRIVATE pfsph_warnings)

# optimized/: cell lists + Verlet skin, half lists, OpenMP colour phases, per-effect-set loops.
# Built for this machine's vector units (PFSPH_NATIVE): the pair loop is written to vectorise.
option(PFSPH_NATIVE "Build the optimised backend with -march=native" ON)
set(PFSPH_NATIVE_FLAGS "-march=native -mprefer-vector-width=512" CACHE STRING
    "Flags of the optimised backend when PFSPH_NATIVE is on (512-bit vectors measured faster here)")
add_library(pfsph_optimized STATIC optimized/pair_finder.cpp optimized/optimized_backend.cpp optimized/force_pass_part0.cpp
                                   optimized/force_pass_part1.cpp optimized/force_pass_part2.cpp optimized/force_pass_part3.cpp)
target_link_libraries(pfsph_optimized PUBLIC pfsph_core OpenMP::OpenMP_CXX PRIVATE pfsph_warnings)
separate_arguments(PFSPH_NATIVE_LIST UNIX_COMMAND "${PFSPH_NATIVE_FLAGS}")
target_compile_options(pfsph_optimized PRIVATE -fno-math-errno $<$<BOOL:${PFSPH_NATIVE}>:${PFSPH_NATIVE_LIST}>)

# io/: scene files, generators, VTU/PVD, CSV, checkpoints, run outputs.
# The contact-angle calibration table (pfsph verify contact-angle, full mode) compiled into io/.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/contact-angle-calibration.csv)
if(EXISTS ${CMAKE_SOURCE_DIR}/data/contact-angle-calibration.csv)
  file(READ ${CMAKE_SOURCE_DIR}/data/contact-angle-calibration.csv PFSPH_CALIBRATION_TEXT)
else()
  set(PFSPH_CALIBRATION_TEXT "")  # no table: physics.contact_angle is refused with a message
endif()
# ... and sigma(s_ff) of the flat slab (pfsph verify young-laplace), for the sliding drops' Ca, Bo
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/surface-tension-calibration.csv)
file(READ ${CMAKE_SOURCE_DIR}/data/surface-tension-calibration.csv PFSPH_SIGMA_CALIBRATION_TEXT)
configure_file(cmake/calibration.hpp.in ${CMAKE_BINARY_DIR}/generated/pfsph_calibration.hpp @ONLY)

add_library(pfsph_io STATIC io/scene.cpp io/calibration.cpp io/scene_keys.cpp io/generators.cpp io/csv.cpp io/vtu.cpp io/atomic_file.cpp io/input_file.cpp io/checkpoint.cpp
                            io/run_output.cpp io/run_folder.cpp io/scene_diff.cpp)
add_dependencies(pfsph_io pfsph_version_header)
target_include_directories(pfsph_io PUBLIC ${TOML11_INCLUDE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(pfsph_io PUBLIC pfsph_core PRIVATE pfsph_warnings)

# runs/: the backend factory (the one place that knows every backend) and the one way to assemble a run
# (scene -> particles -> backend -> Simulation, resume with its checks, provenance and outputs), below
# every suite and the program.
add_library(pfsph_runs STATIC runs/backend_factory.cpp runs/run.cpp runs/lammps_export.cpp)
target_link_libraries(pfsph_runs PUBLIC pfsph_reference pfsph_optimized pfsph_io PRIVATE pfsph_warnings)
# pfsph_app: what the program and the tests link for runs (kept as a name: tests/CMakeLists.txt links it).
add_library(pfsph_app INTERFACE)
target_link_libraries(pfsph_app INTERFACE pfsph_runs)

# bench/: `pfsph bench`, whole-step timings with machine-readable RESULT lines (docs/reports/performance.md).
add_library(pfsph_bench STATIC bench/bench.cpp)
target_link_libraries(pfsph_bench PUBLIC pfsph_runs PRIVATE pfsph_warnings)

# suite/: what every suite shares (`pfsph verify`, `manufactured`, `hard-cases`, `study`): the case and
# CASE.json format, the driver and the report writer (prose from each suite's fragments/), runs from scene
# text, tables, statistics and fits, and the scene builder SceneText. None of the paper's cases.
add_library(pfsph_suite STATIC suite/case.cpp suite/statistics.cpp suite/runner.cpp suite/driver.cpp suite/scene_text.cpp)
target_link_libraries(pfsph_suite PUBLIC pfsph_runs nlohmann_json::nlohmann_json PRIVATE pfsph_warnings)

# verification/: `pfsph verify`, the calibration and analytic targets of the paper (docs/reports/verification.md).
add_library(pfsph_verification STATIC verification/suite.cpp verification/young_laplace.cpp verification/contact_angle.cpp
            verification/thermostat.cpp verification/critical_angle.cpp verification/backend_agreement.cpp
            verification/fluid_state.cpp)
target_link_libraries(pfsph_verification PUBLIC pfsph_suite PRIVATE pfsph_warnings)

# manufactured/: `pfsph manufactured`, exact answers by construction (docs/reports/manufactured.md); it runs
# through the shared suite driver (suite/).
add_library(pfsph_manufactured STATIC manufactured/analytic.cpp manufactured/operators.cpp manufactured/integrator.cpp
            manufactured/channel.cpp manufactured/hydrostatic.cpp manufactured/suite.cpp)
target_link_libraries(pfsph_manufactured PUBLIC pfsph_suite PRIVATE pfsph_warnings)

# hardcases/: `pfsph hard-cases`, scenes chosen to break a weaker code (docs/reports/hard-cases.md); the same driver.
add_library(pfsph_hardcases STATIC hardcases/probe.cpp hardcases/cases.cpp hardcases/suite.cpp)
target_link_libraries(pfsph_hardcases PUBLIC pfsph_suite PRIVATE pfsph_warnings)

# studies/: `pfsph study`, what accuracy costs in time (docs/reports/accuracy-cost.md); the same driver.
add_library(pfsph_studies STATIC studies/accuracy_cost.cpp studies/suite.cpp)
target_link_libraries(pfsph_studies PUBLIC pfsph_manufactured pfsph_verification PRIVATE pfsph_warnings)

# sliding/: sliding drops and sweeps (`pfsph sweep`, docs/reports/sliding-drops.md): the drop's measurements, the
# dimensionless groups and the Podgorski fit, sweep expansion, resumable runs, manifests, the report.
add_library(pfsph_sliding STATIC sliding/measure.cpp sliding/dimensionless.cpp sliding/sweep.cpp sliding/report.cpp)
target_link_libraries(pfsph_sliding PUBLIC pfsph_runs nlohmann_json::nlohmann_json PRIVATE pfsph_warnings)

# lammps/setup.cpp: what pfsph-lammps reads from its scene.toml, without LAMMPS (always built: the fuzz target
# lammps_input drives it; pfsph-lammps links it).
add_library(pfsph_lammps_setup STATIC lammps/setup.cpp)
target_link_libraries(pfsph_lammps_setup PUBLIC pfsph_runs PRIVATE pfsph_warnings)

# fuzz/: the entry points of the fuzz targets (scene parser, its --set path, CSV reader, checkpoint reader, sweep
# file, LAMMPS export, pfsph-lammps's scene), shared by the libFuzzer executables (PFSPH_FUZZ, clang) and the corpus
# regression test (tests/test_fuzz_corpus.cpp).
add_library(pfsph_fuzz_targets STATIC fuzz/targets.cpp)
target_compile_definitions(pfsph_fuzz_targets PRIVATE PFSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(pfsph_fuzz_targets PUBLIC pfsph_io pfsph_runs pfsph_sliding pfsph_lammps_setup PRIVATE pfsph_warnings)
if(PFSPH_FUZZ)
  foreach(t scene scene_set restart csv checkpoint sweep lammps_export lammps_input)
    add_executable(fuzz_${t} fuzz/fuzz_main.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE PFSPH_FUZZ_TARGET=${t})
    target_link_libraries(fuzz_${t} PRIVATE pfsph_fuzz_targets pfsph_warnings)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

add_executable(pfsph app/main.cpp)
target_include_directories(pfsph PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(pfsph PRIVATE PFSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(pfsph PRIVATE pfsph_app pfsph_bench pfsph_verification pfsph_manufactured pfsph_hardcases pfsph_studies pfsph_sliding pfsph_warnings)

# pfsph-lammps (lammps/, issue 20): the model as a LAMMPS pair style and integrator fix, in a driver linked
# against Debian's liblammps. An optional part: built when the library, MPI and the LAMMPS source headers
# of the library's exact version are present (scripts/install-deps installs all three; its VERSION file
# names the version). Missing or broken, it never fails the configure or the build of the rest: one
# line on stderr (message NOTICE) says what is missing and how to get it (tests/test_optional_parts.sh).
option(PFSPH_LAMMPS "Build pfsph-lammps when Debian's LAMMPS and its matching source headers are present" ON)
set(PFSPH_LAMMPS_HEADERS /usr/local/src/pfsph-lammps CACHE PATH "LAMMPS src/ headers (scripts/install-deps)")
set(PFSPH_HAVE_LAMMPS OFF)
include(cmake/optional_lammps.cmake)
if(PFSPH_LAMMPS)
  pfsph_find_lammps(_lammps_usable _lammps_why)
  if(_lammps_usable)
    set(PFSPH_HAVE_LAMMPS ON)
    add_library(pfsph_lammps STATIC lammps/pair_pfsph.cpp lammps/fix_pfsph_verlet.cpp)
    # The source headers first: Debian's /usr/include/lammps (the imported target's) lacks the bundled fmt.
    target_include_directories(pfsph_lammps SYSTEM BEFORE PUBLIC ${PFSPH_LAMMPS_HEADERS}/src)
    target_link_libraries(pfsph_lammps PUBLIC pfsph_lammps_setup pfsph_runs LAMMPS::lammps MPI::MPI_CXX PRIVATE pfsph_warnings)
    add_executable(pfsph-lammps lammps/main.cpp)
    target_link_libraries(pfsph-lammps PRIVATE pfsph_lammps pfsph_warnings)
    message(STATUS "pfsph-lammps: built against LAMMPS ${_lammps_why}")
  else()
    message(NOTICE "pfsph-lammps: not built: ${_lammps_why}")
  endif()
endif()

if(PFSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
