# o0_o2.cmake -- the -O0 / -O2 identity check (issue "Stability at the
# extremes"): the same scene run by an unoptimised and an optimised build of
# `tdv` gives byte-identical series.csv and final.mesh (revision line
# aside).  Optimisation may reorder nothing that changes a double: the
# project compiles with -ffp-contract=off and no fast-math (STYLE §6 rule 5),
# so a difference here is a bug (an uninitialised value, undefined
# behaviour, a reduction whose order depends on the compiler).
#
# Run as a ctest test (tests/CMakeLists.txt) in script mode:
#   cmake -DSOURCE_DIR=<repo> -DBINARY_O2=<tdv of this build>
#         -DWORK_DIR=<scratch> [-DJOBS=2] -P o0_o2.cmake
# It configures the "O0" preset (CMakePresets.json: Debug, -O0 -g) into
# <repo>/build/O0, reusing it when present, and builds only its `tdv`
# target there; a lock file serialises two such tests on one tree.  Then it
# runs two small scenes with both binaries and compares the files.

foreach(var SOURCE_DIR BINARY_O2 WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "o0_o2.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()

set(o0_dir "${SOURCE_DIR}/build/O0")
set(o0_binary "${o0_dir}/tdv")
file(MAKE_DIRECTORY "${SOURCE_DIR}/build")

# One build of build/O0 at a time (two test runs of the same tree).
file(LOCK "${SOURCE_DIR}/build/O0.lock" GUARD PROCESS TIMEOUT 3000 RESULT_VARIABLE lock_rc)
if(NOT lock_rc EQUAL 0)
  message(FATAL_ERROR "o0_o2.cmake: cannot lock ${SOURCE_DIR}/build/O0.lock: ${lock_rc}")
endif()

# ccache, when installed, makes a rebuild after a source change cheap.
set(launcher "")
find_program(ccache_program ccache)
if(ccache_program)
  set(launcher -DCMAKE_C_COMPILER_LAUNCHER=${ccache_program}
               -DCMAKE_CXX_COMPILER_LAUNCHER=${ccache_program})
endif()

execute_process(COMMAND "${CMAKE_COMMAND}" --preset O0 ${launcher}
                WORKING_DIRECTORY "${SOURCE_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "o0_o2.cmake: configuring the O0 preset failed (${rc}):\n${out}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${o0_dir}" --target tdv -j ${JOBS}
                WORKING_DIRECTORY "${SOURCE_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "o0_o2.cmake: building tdv in ${o0_dir} failed (${rc}):\n${out}")
endif()
file(LOCK "${SOURCE_DIR}/build/O0.lock" RELEASE)

# Two scenes that exercise every stage: a sheared lattice (T1s, handover,
# multigrid flattening) and hard disks with exact constructions and the
# paper's feedback law: 300 steps of 280 vertices with 389 T1s, 100 steps of
# 54 disk cells with 48 T1s, small enough for an -O0 binary.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
file(WRITE "${WORK_DIR}/lattice.ini" "[run]
seed = 3
duration = 1.5
dt = 0.005
output_every = 5
[initial]
kind = lattice
nx = 20
ny = 14
shear = 0.3
[output]
pictures = 0
")
file(WRITE "${WORK_DIR}/disks.ini" "[run]
seed = 8
duration = 0.5
dt = 0.005
output_every = 5
[initial]
kind = hard_disks
nx = 10
ny = 12
[tension]
law = power
[geometry]
constructions = exact
[output]
pictures = 0
")

# final.mesh without its "# revision" line (the two builds may have been
# configured at different revisions of the tree).
function(read_mesh path out)
  file(STRINGS "${path}" lines)
  list(FILTER lines EXCLUDE REGEX "^# revision ")
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

foreach(scene lattice disks)
  foreach(build O0 O2)
    if(build STREQUAL "O0")
      set(binary "${o0_binary}")
    else()
      set(binary "${BINARY_O2}")
    endif()
    execute_process(COMMAND "${binary}" run "${WORK_DIR}/${scene}.ini" --out "${WORK_DIR}/${scene}_${build}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "o0_o2.cmake: ${binary} run ${scene}.ini exited ${rc}:\n${out}")
    endif()
  endforeach()
  set(a "${WORK_DIR}/${scene}_O0")
  set(b "${WORK_DIR}/${scene}_O2")
  file(READ "${a}/series.csv" sa)
  file(READ "${b}/series.csv" sb)
  string(LENGTH "${sa}" len)
  if(len LESS 1000)
    message(FATAL_ERROR "o0_o2.cmake: ${a}/series.csv has only ${len} bytes")
  endif()
  if(NOT sa STREQUAL sb)
    message(FATAL_ERROR "o0_o2.cmake: ${scene}: series.csv differs between -O0 and -O2 "
                        "(${a}/series.csv, ${b}/series.csv)")
  endif()
  read_mesh("${a}/final.mesh" ma)
  read_mesh("${b}/final.mesh" mb)
  if(NOT ma STREQUAL mb)
    message(FATAL_ERROR "o0_o2.cmake: ${scene}: final.mesh differs between -O0 and -O2 "
                        "(${a}/final.mesh, ${b}/final.mesh)")
  endif()
  message(STATUS "${scene}: series.csv (${len} bytes) and final.mesh identical at -O0 and -O2")
endforeach()
