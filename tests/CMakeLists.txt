# Boost.Test executables, registered with CTest. Labels: unit (fast unit tests), and the labels of
# later suites (agreement, verification, manufactured, hard-cases, sliding).
#
# Threads: `ctest -j N` runs N tests at once, so every test runs on one OpenMP thread unless it is a
# thread test, which declares its threads as PROCESSORS (ctest then schedules it with fewer others) and
# waits passively. Seen on CI (2 cores, ctest -j2): two verification tests of 2 spinning threads
# each, about 2 minutes alone, hit the 1200 s timeout; results do not depend on the thread
# count (determinism), so one thread per test loses nothing but the oversubscription.
set(PFSPH_TEST_ENV OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE)
function(pfsph_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE pfsph_app Boost::unit_test_framework pfsph_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK PFSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             PFSPH_BINARY="$<TARGET_FILE:pfsph>"
                                             $<$<OR:$<BOOL:${PFSPH_COVERAGE}>,$<BOOL:${PFSPH_SANITIZE}>>:PFSPH_INSTRUMENTED=1>)
  add_test(NAME ${name} COMMAND ${name} --log_level=test_suite --report_level=short)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT} ENVIRONMENT "${PFSPH_TEST_ENV}")
endfunction()

pfsph_test(test_kernel LABEL unit SOURCES test_kernel.cpp)
pfsph_test(test_eos LABEL unit SOURCES test_eos.cpp)
pfsph_test(test_pair LABEL unit SOURCES test_pair.cpp)
pfsph_test(test_noise LABEL unit SOURCES test_noise.cpp)
pfsph_test(test_integrator LABEL unit SOURCES test_integrator.cpp)
pfsph_test(test_energy LABEL physics SOURCES test_energy.cpp TIMEOUT 900)
pfsph_test(test_scene LABEL unit SOURCES test_scene.cpp)
target_link_libraries(test_scene PRIVATE pfsph_sliding)  # the shipped sweeps expand to scenes
pfsph_test(test_observables LABEL unit SOURCES test_observables.cpp)
pfsph_test(test_structure LABEL unit SOURCES test_structure.cpp)
# local contact angles (core/contact_line.hpp) on synthetic lattice drops of known local angle
pfsph_test(test_contact_line LABEL unit SOURCES test_contact_line.cpp)
# the walls' force on a drop (core/wall_force.hpp): bookkeeping on both backends, the contact-line split
pfsph_test(test_wall_force LABEL unit SOURCES test_wall_force.cpp)
pfsph_test(test_io LABEL unit SOURCES test_io.cpp)
pfsph_test(test_cli LABEL cli SOURCES test_cli.cpp)
pfsph_test(test_hostile LABEL cli SOURCES test_hostile.cpp)
target_link_libraries(test_hostile PRIVATE pfsph_lammps_setup)  # pfsph-lammps's scene reader
pfsph_test(test_walls LABEL physics SOURCES test_walls.cpp)

# pfsph against pfsph-lammps (issue 20): one state, 200 steps on 1 and 2 MPI ranks, noise; Release only
# (the instrumented stages run the unit, cli and agreement labels; export-lammps is covered by test_cli).
if(PFSPH_HAVE_LAMMPS AND NOT PFSPH_COVERAGE AND NOT PFSPH_SANITIZE)
  pfsph_test(test_lammps LABEL lammps SOURCES test_lammps.cpp)
  target_compile_definitions(test_lammps PRIVATE PFSPH_LAMMPS_BINARY="$<TARGET_FILE:pfsph-lammps>")
  add_dependencies(test_lammps pfsph-lammps)
  set_tests_properties(test_lammps PROPERTIES PROCESSORS 2)  # its 2-rank runs: ctest -j2 runs it alone
endif()

# Reference against optimised backend, at 1, 2 and 4 threads (the backend's default is OMP_NUM_THREADS).
# In instrumented builds (coverage, sanitizers: -O0) the tests run a subset of their work
# (PFSPH_INSTRUMENTED); the Release build runs all of it, at 1, 2 and 4 threads.
pfsph_test(test_agreement LABEL agreement SOURCES test_agreement.cpp TIMEOUT 1200)
cmake_host_system_information(RESULT pfsph_cores QUERY NUMBER_OF_PHYSICAL_CORES)
foreach(t 2 4)
  add_test(NAME test_agreement_${t}threads COMMAND test_agreement --log_level=test_suite --report_level=short)
  set(procs ${t})
  if(pfsph_cores GREATER 0 AND procs GREATER pfsph_cores)
    set(procs ${pfsph_cores})
  endif()
  set_tests_properties(test_agreement_${t}threads PROPERTIES LABELS agreement TIMEOUT 1200 PROCESSORS ${procs}
                       ENVIRONMENT "OMP_NUM_THREADS=${t};OMP_WAIT_POLICY=PASSIVE")
endforeach()

# The verification suite's statistics, drop-shape observables and checkers (unit), and its quick
# cases (verification: `pfsph verify --quick CASE`, Release only; the full mode is a separate command).
pfsph_test(test_verification LABEL unit SOURCES test_verification.cpp)
target_link_libraries(test_verification PRIVATE pfsph_verification)
# thermostat and diffusion share their runs, so they run in one process
foreach(c young-laplace contact-angle "thermostat diffusion" critical-angle backend-agreement fluid-state)
  separate_arguments(names UNIX_COMMAND "${c}")
  string(REPLACE " " "_" tname "${c}")
  add_test(NAME verify_${tname} COMMAND pfsph verify --quick --output ${CMAKE_BINARY_DIR}/verification-quick ${names})
  set_tests_properties(verify_${tname} PROPERTIES LABELS verification TIMEOUT 1200 ENVIRONMENT "${PFSPH_TEST_ENV}")
endforeach()

# Manufactured and analytic solutions: the exact answers and the gates (unit), and the quick cases
# (manufactured: `pfsph manufactured --quick CASE`, Release; the full tables are `pfsph manufactured`).
pfsph_test(test_manufactured LABEL unit SOURCES test_manufactured.cpp)
target_link_libraries(test_manufactured PRIVATE pfsph_manufactured)
foreach(c operators integrator poiseuille couette hydrostatic)
  add_test(NAME manufactured_${c} COMMAND pfsph manufactured --quick --output ${CMAKE_BINARY_DIR}/manufactured-quick ${c})
  set_tests_properties(manufactured_${c} PROPERTIES LABELS manufactured TIMEOUT 900 ENVIRONMENT "${PFSPH_TEST_ENV}")
endforeach()

# Fuzz targets' kept corpus and crashers (fuzz/README.md): accepted or refused with a message, never a
# crash (unit: the sanitizer build runs it under ASan + UBSan).
pfsph_test(test_fuzz_corpus LABEL unit SOURCES test_fuzz_corpus.cpp)
target_link_libraries(test_fuzz_corpus PRIVATE pfsph_fuzz_targets)

# Hard cases (hard-cases: `pfsph hard-cases --quick CASE`; in the sanitizer build the smoke sizes,
# --smoke). The full report is `pfsph hard-cases` (docs/reports/hard-cases.md).
if(PFSPH_SANITIZE)
  set(pfsph_hard_size --smoke)
else()
  set(pfsph_hard_size --quick)
endif()
foreach(c timestep high-reynolds strong-adhesion noise slide-impact close-pairs degenerate mach long-run)
  add_test(NAME hard_${c} COMMAND pfsph hard-cases ${pfsph_hard_size} --output ${CMAKE_BINARY_DIR}/hard-cases-quick ${c})
  set_tests_properties(hard_${c} PROPERTIES LABELS hard-cases TIMEOUT 900 ENVIRONMENT "${PFSPH_TEST_ENV}")
endforeach()

# The accuracy-cost study (accuracy-cost: the quick variants of its cheap cases, Release only; the
# resolution, thermostat and statistics cases reuse the verification cases' measurements, whose quick
# variants run under the verification label). The full report is `pfsph study` (docs/reports/accuracy-cost.md).
if(NOT PFSPH_SANITIZE AND NOT PFSPH_COVERAGE)
  add_test(NAME study_quick COMMAND pfsph study --quick --output ${CMAKE_BINARY_DIR}/study-quick poiseuille-dt kernel backend
                                   noise-distribution)
  set_tests_properties(study_quick PROPERTIES LABELS accuracy-cost TIMEOUT 900 ENVIRONMENT "${PFSPH_TEST_ENV}")
endif()

# Sliding drops and sweeps (issue 7; docs/reports/sliding-drops.md): the measurements, groups, fit and sweep
# bookkeeping on synthetic data and a tiny scene (unit), and the quick sliding-drop case (sliding:
# sweeps/sliding-quick.toml through the sweep engine, Release only).
pfsph_test(test_sliding LABEL unit SOURCES test_sliding.cpp)
target_link_libraries(test_sliding PRIVATE pfsph_sliding)
if(NOT PFSPH_SANITIZE AND NOT PFSPH_COVERAGE)
  pfsph_test(test_sliding_quick LABEL sliding SOURCES test_sliding_quick.cpp TIMEOUT 900)
  target_link_libraries(test_sliding_quick PRIVATE pfsph_sliding)
endif()
# `pfsph sweep` from the shell: GNU Parallel executing the manifest, collect-only, SIGTERM and resume.
if(PFSPH_COVERAGE OR PFSPH_SANITIZE)
  set(pfsph_sweep_long 300)  # -O0: a shorter killed run (the script's usage says why it is enough)
else()
  set(pfsph_sweep_long 1200)
endif()
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:pfsph> ${CMAKE_SOURCE_DIR}
                                 ${CMAKE_BINARY_DIR}/sweep-cli ${pfsph_sweep_long})
set_tests_properties(sweep_cli PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT "${PFSPH_TEST_ENV}")

# docs/model.md's "where each term lives", the architecture page, the README and the suites' READMEs: every
# repository path they name exists (and the check is shown
# to fail on a missing path by its self-test).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_model_paths COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check_doc_paths.py
                                       ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/docs/model.md
                                       ${CMAKE_SOURCE_DIR}/docs/architecture.md ${CMAKE_SOURCE_DIR}/docs/units.md
                                       ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/verification/README.md
                                       ${CMAKE_SOURCE_DIR}/manufactured/README.md ${CMAKE_SOURCE_DIR}/optimized/README.md)
add_test(NAME docs_model_paths_self_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check_doc_paths.py --self-test)
set_tests_properties(docs_model_paths docs_model_paths_self_test PROPERTIES LABELS unit TIMEOUT 60)
# The before/after comparison of a change of structure (tools/capture_outputs.sh, tools/compare_outputs.py):
# its self-test shows equal captures compare equal and a changed row or value is reported.
add_test(NAME compare_outputs_self_test COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/compare_outputs.py --self-test)
set_tests_properties(compare_outputs_self_test PROPERTIES LABELS unit TIMEOUT 60)

# tools/plot_state.py on a folder that is not a run's: one line and exit status 2, no traceback.
add_test(NAME test_plot_state COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_state.sh ${CMAKE_SOURCE_DIR}
                                      ${CMAKE_BINARY_DIR}/plot-state-test)
set_tests_properties(test_plot_state PROPERTIES LABELS unit TIMEOUT 60)

# The include layering (docs/architecture.md, folder table): no #include runs upward, and the check
# itself fails on trees with an upward include (tests/test_layering.py).
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layering.py ${CMAKE_SOURCE_DIR})
add_test(NAME test_layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_layering.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layering test_layering PROPERTIES LABELS unit TIMEOUT 60)

# An optional part missing or broken never fails the configure or the build of the rest (issue 32): a
# broken LAMMPS package config in a temporary prefix, and none at all; pfsph builds beside them.
add_test(NAME test_optional_parts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_optional_parts.sh ${CMAKE_SOURCE_DIR}
                                          ${CMAKE_BINARY_DIR}/optional-parts)
set_tests_properties(test_optional_parts PROPERTIES LABELS setup TIMEOUT 900)

# Scheduling: `ctest -j` starts tests in descending COST, and a fresh clone has no cost data of its own
# runs, so the tests that take minutes are given theirs (seconds measured in Release on 2 shared cores,
# issue 32) to start first instead of ending the stage alone on one core.
foreach(pair "test_optional_parts;400" "test_energy;300" "verify_critical-angle;230" "verify_backend-agreement;210"
             "verify_thermostat_diffusion;150" "verify_contact-angle;90" "verify_young-laplace;80"
             "manufactured_operators;75" "test_agreement;60" "test_agreement_2threads;55" "test_agreement_4threads;55"
             "test_contact_line;50")
  list(GET pair 0 t)
  list(GET pair 1 c)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST ${c})
  endif()
endforeach()
