# The floors rule (docs/architecture.md): a file may include only headers of its own floor and
# of the floors its target links, directly or through them. Run at configure time from
# lib/CMakeLists.txt (a violation stops the build) and as a script by the ctest lint.floors:
#   cmake -DTEC_FLOOR_MANIFEST=build/floors.cmake -DTEC_FLOOR_ROOT=lib -P cmake/check_floors.cmake
# The manifest sets TEC_FLOORS and, per floor F, TEC_FLOOR_F_DIR (its folder under tec/),
# TEC_FLOOR_F_SOURCES (tec/DIR/NAME.cpp) and TEC_FLOOR_F_FLOORS (the floors it links).
# A header belongs to the floor of its .cpp; a header without one to the floor named as its
# folder (else the folder's first floor).
cmake_policy(VERSION 3.18)
get_filename_component(TEC_FLOOR_ROOT "${TEC_FLOOR_ROOT}" ABSOLUTE)
include(${TEC_FLOOR_MANIFEST})

foreach(f IN LISTS TEC_FLOORS)
  foreach(s IN LISTS TEC_FLOOR_${f}_SOURCES)
    string(REGEX REPLACE "\\.cpp$" "" stem "${s}")
    set("tec_owner_${stem}" ${f})
  endforeach()
  set(d ${TEC_FLOOR_${f}_DIR})
  if(NOT DEFINED "tec_dir_floor_${d}" OR f STREQUAL d)
    set("tec_dir_floor_${d}" ${f})
  endif()
endforeach()

# The floor a file belongs to (tec/DIR/NAME.hpp or .cpp); empty when none.
function(tec_floor_of path out)
  string(REGEX REPLACE "\\.(hpp|cpp)$" "" stem "${path}")
  if(DEFINED "tec_owner_${stem}")
    set(${out} ${tec_owner_${stem}} PARENT_SCOPE)
  elseif(path MATCHES "\\.hpp$" AND path MATCHES "^tec/([^/]+)/")
    set(${out} "${tec_dir_floor_${CMAKE_MATCH_1}}" PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

# Every floor F reaches: F and what it links, transitively.
foreach(f IN LISTS TEC_FLOORS)
  set(reach ${f})
  set(todo ${TEC_FLOOR_${f}_FLOORS})
  while(todo)
    list(POP_FRONT todo g)
    if(NOT g IN_LIST reach)
      list(APPEND reach ${g})
      list(APPEND todo ${TEC_FLOOR_${g}_FLOORS})
    endif()
  endwhile()
  set("tec_reach_${f}" ${reach})
endforeach()

file(GLOB tec_floor_files RELATIVE ${TEC_FLOOR_ROOT} ${TEC_FLOOR_ROOT}/tec/*/*.hpp ${TEC_FLOOR_ROOT}/tec/*/*.cpp)
list(SORT tec_floor_files)
set(tec_floor_violations "")
foreach(file IN LISTS tec_floor_files)
  tec_floor_of(${file} floor)
  if(floor STREQUAL "")
    continue()  # not in a floor's library (the PCD module, which links io_base itself)
  endif()
  file(STRINGS ${TEC_FLOOR_ROOT}/${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"tec/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^[^\"]*\"([^\"]+)\".*$" "\\1" header "${line}")
    tec_floor_of(${header} to)
    if(NOT to STREQUAL "")
      if(NOT to IN_LIST "tec_reach_${floor}")
        string(APPEND tec_floor_violations
               "  lib/${file} (floor ${floor}) includes ${header} (floor ${to}), which ${floor} does not link\n")
      endif()
    endif()
  endforeach()
endforeach()
if(NOT tec_floor_violations STREQUAL "")
  message(FATAL_ERROR "An include runs back up the floors (docs/architecture.md): a floor includes only "
                      "itself and the floors it links (lib/CMakeLists.txt):\n${tec_floor_violations}")
endif()
