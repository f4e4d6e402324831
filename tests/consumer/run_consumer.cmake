# cmake -DMODE=install|subdirectory -DICEFRAC_SOURCE_DIR=... -DWORK_DIR=... -DCXX=... -P run_consumer.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(consumer_src ${CMAKE_CURRENT_LIST_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake)
set(off -DICEFRAC_BUILD_TESTS=OFF -DICEFRAC_BUILD_BENCH=OFF -DICEFRAC_BUILD_EXAMPLES=OFF)
if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} -S ${ICEFRAC_SOURCE_DIR} -B ${WORK_DIR}/icefrac-build -DCMAKE_CXX_COMPILER=${CXX} ${off}
      -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/icefrac-build)
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
  # the license travels with the package
  file(GLOB license ${WORK_DIR}/prefix/share/doc/*/LICENSE)
  if(NOT license)
    message(FATAL_ERROR "LICENSE is not installed under ${WORK_DIR}/prefix/share/doc")
  endif()
  # Version rule for 0.x (SameMinorVersion): the installed major.minor satisfies a request for
  # itself and for an earlier patch of it, and no other minor, earlier or later.
  file(READ ${ICEFRAC_SOURCE_DIR}/CMakeLists.txt top)
  string(REGEX MATCH "project\\(icefrac VERSION ([0-9]+)\\.([0-9]+)\\.([0-9]+)" _ "${top}")
  set(major ${CMAKE_MATCH_1})
  set(minor ${CMAKE_MATCH_2})
  math(EXPR next_minor "${minor} + 1")
  set(cases "${major}.${minor}.0\;found" "${major}.${minor}\;found" "${major}.${next_minor}\;refused")
  if(minor GREATER 0)
    math(EXPR prev_minor "${minor} - 1")
    list(APPEND cases "${major}.${prev_minor}\;refused")
  endif()
  foreach(case IN LISTS cases)
    list(GET case 0 request)
    list(GET case 1 expect)
    execute_process(COMMAND ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/version-${request}
                            -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                            -DICEFRAC_REQUEST_VERSION=${request}
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if((expect STREQUAL "found" AND NOT rc EQUAL 0) OR (expect STREQUAL "refused" AND rc EQUAL 0))
      message(FATAL_ERROR "find_package(icefrac ${request}): expected ${expect}, configure returned ${rc}")
    endif()
    message(STATUS "find_package(icefrac ${request}): ${expect}, as expected")
  endforeach()
else()
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DICEFRAC_SOURCE_DIR=${ICEFRAC_SOURCE_DIR})
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
if(MODE STREQUAL "install")
  run(${WORK_DIR}/build/consumer_checks)
endif()
