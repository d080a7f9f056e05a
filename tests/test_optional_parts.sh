#!/usr/bin/env bash
# An optional part that is missing or broken never fails the configure or the build of the rest (issue 32).
#   tests/test_optional_parts.sh SOURCE_DIR WORK_DIR
# 1. A LAMMPS CMake package config in a temporary prefix (not the system's) whose imported target names a
#    library file that does not exist, written as CMake's own export files write it (the check of
#    _IMPORT_CHECK_FILES and its FATAL_ERROR): the failure of Debian's liblammps-dev config without the
#    `lammps` package. pfsph is configured against it (LAMMPS_DIR): the configure must succeed, print
#    exactly one line about pfsph-lammps on stderr that names the missing file and how to get it, define
#    no pfsph-lammps target, and `pfsph` must build and run (-O0 -g0: this checks the build, not speed).
# 2. No config at all (an empty LAMMPS_DIR, the system's hidden): the configure succeeds with a line saying no config was found.
# Before the fix (f9aadb6) step 1's configure stopped with "CMake Error ... references the file".
set -euo pipefail
src=$1
work=$2
rm -rf "$work" && mkdir -p "$work/prefix/lib/cmake/LAMMPS" "$work/empty"
missing=$work/prefix/lib/liblammps.so.0
cat >"$work/prefix/lib/cmake/LAMMPS/LAMMPSConfig.cmake" <<EOF
# a broken config, shaped as CMake's export files are (the file it imports does not exist)
add_library(LAMMPS::lammps SHARED IMPORTED)
set_target_properties(LAMMPS::lammps PROPERTIES IMPORTED_LOCATION "$missing")
list(APPEND _cmake_import_check_targets LAMMPS::lammps)
list(APPEND _cmake_import_check_files_for_LAMMPS::lammps "$missing")
foreach(_cmake_target IN LISTS _cmake_import_check_targets)
  foreach(_cmake_file IN LISTS "_cmake_import_check_files_for_\${_cmake_target}")
    if(NOT EXISTS "\${_cmake_file}")
      message(FATAL_ERROR "The imported target \"\${_cmake_target}\" references the file
   \"\${_cmake_file}\"
but this file does not exist.  Possible reasons include:
* The file was deleted, renamed, or moved to another location.
")
    endif()
  endforeach()
endforeach()
EOF

fail() { echo "test_optional_parts: FAIL: $*" >&2; exit 1; }

configure() {  # build dir, LAMMPS_DIR, more cmake arguments -> stdout and stderr in build dir.out/.err
  local b=$1 dir=$2
  shift 2
  cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O0 -g0" -DPFSPH_TESTS=OFF \
        "-DLAMMPS_DIR=$dir" "-DCMAKE_PREFIX_PATH=$work/prefix" "$@" >"$b.out" 2>"$b.err" ||
    { cat "$b.out" "$b.err" >&2; fail "configure against $dir failed"; }
}

# 1. the broken config
configure "$work/broken" "$work/prefix/lib/cmake/LAMMPS"
lines=$(grep -c 'pfsph-lammps' "$work/broken.err" || true)
[ "$lines" = 1 ] || { cat "$work/broken.err" >&2; fail "expected one line about pfsph-lammps on stderr, got $lines"; }
line=$(grep 'pfsph-lammps' "$work/broken.err")
echo "message: $line"
grep -q "^pfsph-lammps: not built: " <<<"$line" || fail "the line does not say pfsph-lammps is not built"
grep -qF "$missing" <<<"$line" || fail "the line does not name the missing file $missing"
grep -q "does not exist" <<<"$line" || fail "the line does not say the file does not exist"
grep -q "scripts/install-deps" <<<"$line" || fail "the line does not say how to get LAMMPS"
if ninja -C "$work/broken" -t targets all | grep -q '^pfsph-lammps:'; then fail "a pfsph-lammps target was defined"; fi
cmake --build "$work/broken" --target pfsph -j1 >"$work/build.log" 2>&1 || { tail -30 "$work/build.log" >&2; fail "pfsph did not build"; }
"$work/broken/pfsph" --version >/dev/null || fail "the pfsph built beside the broken config does not run"

# 2. no config at all (the system's, if any, is hidden from this configure)
configure "$work/none" "$work/empty" -DCMAKE_DISABLE_FIND_PACKAGE_LAMMPS=ON
grep -q '^pfsph-lammps: not built: no LAMMPS CMake package config found' "$work/none.err" ||
  { cat "$work/none.err" >&2; fail "no config: the line does not say so"; }

rm -rf "$work"
echo "test_optional_parts: pass (a broken and a missing LAMMPS config: configure and pfsph build)"
