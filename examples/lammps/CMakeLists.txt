# icefrac inside LAMMPS: icefrac-lammps (liblammps with the icefrac styles registered) and the
# specimen writer. On when Debian's liblammps-dev is found (it ships a CMake config, LAMMPS::lammps).
find_package(LAMMPS CONFIG QUIET)
option(ICEFRAC_BUILD_LAMMPS "Build icefrac-lammps (bond style icefrac/cpm) and its MPI tests" ${LAMMPS_FOUND})
if(NOT ICEFRAC_BUILD_LAMMPS)
  return()
endif()
find_package(LAMMPS CONFIG REQUIRED)
find_package(fmt REQUIRED) # only for the headers LAMMPS' headers include (see fmt_compat.hpp)

add_executable(icefrac-lammps main.cpp bond_cpm.cpp cpm_state.cpp newton.cpp sums.cpp)
target_link_libraries(icefrac-lammps PRIVATE icefrac::icefrac icefrac_warnings LAMMPS::lammps)
target_include_directories(icefrac-lammps SYSTEM PRIVATE $<TARGET_PROPERTY:fmt::fmt,INTERFACE_INCLUDE_DIRECTORIES>)

add_executable(icefrac-lammps-specimen specimen.cpp)
target_link_libraries(icefrac-lammps-specimen PRIVATE icefrac::icefrac icefrac_warnings)
target_include_directories(icefrac-lammps-specimen PRIVATE ${PROJECT_SOURCE_DIR}/examples) # the scene kit's Morton order

# ctest label "engines": one sheared bond (force, torques, virial against a hand calculation), the bar (closed forms, restart, 1 == 2 ranks) and the hyperboloid (within
# 2 % of icefrac-cylinder on the same packing, 1 == 2 ranks). mpirun runs with --oversubscribe.
if(ICEFRAC_BUILD_TESTS)
  set(run ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh)
  set(bin $<TARGET_FILE_DIR:icefrac-lammps>)
  set(decks ${CMAKE_CURRENT_SOURCE_DIR})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/tests)
  foreach(np 1 2)
    add_test(NAME "lammps: bar np${np}" COMMAND ${run} bar ${np} ${bin} ${decks} ${work}/bar)
    add_test(NAME "lammps: shear np${np}" COMMAND ${run} shear ${np} ${bin} ${decks} ${work}/shear)
    add_test(NAME "lammps: hyperboloid np${np}" COMMAND ${run} hyperboloid ${np} ${bin} ${decks} ${work}/hyperboloid)
    set_tests_properties("lammps: bar np${np}" "lammps: shear np${np}" "lammps: hyperboloid np${np}" PROPERTIES LABELS engines
                         PROCESSORS ${np})
  endforeach()
  add_test(NAME "lammps: hyperboloid reference (icefrac-cylinder)"
           COMMAND ${run} hyperboloid-reference ${bin} ${decks} ${work}/hyperboloid)
  set_tests_properties("lammps: hyperboloid reference (icefrac-cylinder)" PROPERTIES LABELS engines FIXTURES_SETUP lammps_hyperboloid)
  # the 2-rank runs compare their thermo lines with the 1-rank ones
  set_tests_properties("lammps: bar np1" PROPERTIES FIXTURES_SETUP lammps_bar_np1)
  set_tests_properties("lammps: bar np2" PROPERTIES FIXTURES_REQUIRED lammps_bar_np1)
  set_tests_properties("lammps: hyperboloid np1" PROPERTIES FIXTURES_REQUIRED lammps_hyperboloid FIXTURES_SETUP lammps_hyperboloid_np1)
  set_tests_properties("lammps: hyperboloid np2" PROPERTIES FIXTURES_REQUIRED "lammps_hyperboloid;lammps_hyperboloid_np1")
endif()
