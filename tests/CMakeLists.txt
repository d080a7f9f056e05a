# Boost.Test executables, registered with CTest. Labels: unit (fast unit tests), and the labels of
# later suites (agreement, verification, manufactured, hard-cases, sliding).
function(pfsph_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE pfsph_app Boost::unit_test_framework pfsph_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK PFSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             PFSPH_BINARY="$<TARGET_FILE:pfsph>")
  add_test(NAME ${name} COMMAND ${name} --log_level=test_suite --report_level=short)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT})
endfunction()

pfsph_test(test_kernel LABEL unit SOURCES test_kernel.cpp)
pfsph_test(test_eos LABEL unit SOURCES test_eos.cpp)
pfsph_test(test_pair LABEL unit SOURCES test_pair.cpp)
pfsph_test(test_noise LABEL unit SOURCES test_noise.cpp)
pfsph_test(test_integrator LABEL unit SOURCES test_integrator.cpp)
pfsph_test(test_energy LABEL physics SOURCES test_energy.cpp TIMEOUT 900)
