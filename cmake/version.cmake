# Writes pfsph_version.hpp with `git describe` of the source tree; rewritten only when it changes,
# so a commit refreshes the provenance without rebuilding everything. Run at every build.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY "${SRC}" OUTPUT_VARIABLE desc OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR desc STREQUAL "")
  set(desc "unknown (not a git checkout)")
endif()
set(content "#pragma once\n#define PFSPH_GIT_DESCRIBE \"${desc}\"\n#define PFSPH_BUILD_TYPE \"${BUILD_TYPE}\"\n#define PFSPH_COMPILER \"${COMPILER}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUT}" "${content}")
endif()
