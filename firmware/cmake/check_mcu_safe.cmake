# Fails unless the firmware's sources include, of the library's headers (include/ismc/), only those listed
# as MCU-safe. Runs the cross compiler's dependency output (-M: every header a translation unit reads,
# transitively) over each source with the images' flags. Called from firmware/CMakeLists.txt as
#   cmake -DARGS=<file> -P check_mcu_safe.cmake
# where <file> (written at configure time) sets CXX (the compiler), FLAGS (its arguments), SOURCES,
# INCLUDE_ROOT (.../include), ALLOWED (paths below include/), STAMP and DEPFILE. Writes STAMP on success and
# DEPFILE (make syntax) naming every header read, so that the check runs again when any of them changes.
cmake_minimum_required(VERSION 3.25)
include("${ARGS}")
foreach(v CXX FLAGS SOURCES INCLUDE_ROOT ALLOWED STAMP DEPFILE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_mcu_safe.cmake: ${v} not set")
  endif()
endforeach()

file(REAL_PATH "${INCLUDE_ROOT}" root)
set(bad "")
set(seen "")
set(all_deps "")
foreach(src IN LISTS SOURCES)
  execute_process(COMMAND ${CXX} ${FLAGS} -M ${src}
                  OUTPUT_VARIABLE deps ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_mcu_safe.cmake: ${CXX} -M ${src} failed:\n${err}")
  endif()
  # "target.o: a.cpp b.hpp \<newline> c.hpp ..." -> one path per element (no spaces in our paths).
  string(REPLACE "\\\n" " " deps "${deps}")
  string(REGEX REPLACE "^[^:]*:" "" deps "${deps}")
  string(REGEX MATCHALL "[^ \t\r\n]+" paths "${deps}")
  foreach(p IN LISTS paths)
    file(REAL_PATH "${p}" abs)
    list(APPEND all_deps "${abs}")
    string(FIND "${abs}" "${root}/ismc/" at)
    if(NOT at EQUAL 0)
      continue()
    endif()
    file(RELATIVE_PATH rel "${root}" "${abs}")
    list(APPEND seen "${rel}")
    if(NOT rel IN_LIST ALLOWED)
      list(APPEND bad "${rel} (read by ${src})")
    endif()
  endforeach()
endforeach()

list(REMOVE_DUPLICATES bad)
if(bad)
  list(JOIN bad "\n  " text)
  message(FATAL_ERROR "The firmware includes library headers that are not listed as MCU-safe "
                      "(firmware/CMakeLists.txt, ISMC_MCU_SAFE_HEADERS; docs/firmware-protocol.md):\n  ${text}\n"
                      "Either keep them out of the firmware or make them MCU-safe (header-only, no heap, no "
                      "exceptions, no I/O or file formats) and add them to the list.")
endif()

list(REMOVE_DUPLICATES seen)
list(REMOVE_DUPLICATES all_deps)
list(JOIN all_deps " \\\n  " dep_text)
file(WRITE "${DEPFILE}" "${STAMP}: \\\n  ${dep_text}\n")
list(LENGTH seen n)
file(WRITE "${STAMP}" "firmware includes ${n} MCU-safe headers of include/ismc\n")
