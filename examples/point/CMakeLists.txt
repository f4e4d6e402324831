find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(icefrac-point main.cpp)
target_link_libraries(icefrac-point PRIVATE icefrac_scene icefrac_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

if(ICEFRAC_BUILD_TESTS)
  # every path file of this folder runs to its end (exit 0) and writes its three outputs; then
  # icefrac-point-check holds its summary.json against the closed form the file was written for
  # (README.md, "The path files here"). A path file with no form named here fails its check.
  add_executable(icefrac-point-check check_summary.cpp)
  target_link_libraries(icefrac-point-check PRIVATE icefrac_scene icefrac_warnings nlohmann_json::nlohmann_json)
  set(form_uniaxial_tension cutoff_plateau)
  set(form_uniaxial_compression uniaxial_plateau)
  set(form_confined_compression confined_strength)
  set(form_triaxial triaxial_strength)
  set(form_relaxation relaxation)
  set(form_cyclic_shear shear_plateau)
  # these hold their closed forms in their own "checks" (README.md, "Checks")
  set(form_elastic_uniaxial checks)
  set(form_rate_independent_tension checks)
  set(form_power_law_explicit_tension checks)
  set(form_softening_compression checks)
  set(form_softening_tabulated_compression checks)
  set(form_softening_perzyna_compression checks)
  # a run that must exit `code` with `lines` lines on stderr matching every "%%"-separated pattern
  function(point_expect test file code lines expect)
    string(MAKE_C_IDENTIFIER "${test}" out)
    add_test(NAME "${test}"
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:icefrac-point> -DFILE=${file} -DCODE=${code}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/runs/${out} -DLINES=${lines} "-DEXPECT=${expect}" ${ARGN}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad.cmake)
  endfunction()
  file(GLOB path_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
  foreach(file ${path_files})
    get_filename_component(name ${file} NAME_WE)
    set(run ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
    add_test(NAME "point: path ${name}" COMMAND icefrac-point ${file} --quiet --out ${run})
    set_tests_properties("point: path ${name}" PROPERTIES FIXTURES_SETUP "point-${name}")
    if(NOT DEFINED form_${name})
      set(form_${name} "(none named in examples/point/CMakeLists.txt)")
    endif()
    add_test(NAME "point: path ${name} closed form" COMMAND icefrac-point-check ${run}/summary.json "${form_${name}}")
    set_tests_properties("point: path ${name} closed form" PROPERTIES FIXTURES_REQUIRED "point-${name}")
    # history.csv's dissipation increments against its stress and plastic-strain columns, >= 0
    add_test(NAME "point: path ${name} dissipation" COMMAND icefrac-point-check ${run}/summary.json dissipation)
    set_tests_properties("point: path ${name} dissipation" PROPERTIES FIXTURES_REQUIRED "point-${name}")
    # the consistent tangent against central differences of the update, at every step (exit 3 past
    # the tolerance); ExplicitEuler hands back the elastic tangent, which must fail the check
    if(name STREQUAL "power_law_explicit_tension")
      point_expect("point: path ${name} tangent is not consistent" ${file} 3 1 "tangent check failed: stage 1"
                   "-DARGS=--check-tangent --quiet")
    else()
      add_test(NAME "point: path ${name} tangent" COMMAND icefrac-point ${file} --quiet --check-tangent --out ${run}-tangent)
    endif()
  endforeach()
  # the tangent check's self-test: a tangent off by 1e-5 of |C|_max fails it
  point_expect("point: tangent check catches a perturbed tangent" ${CMAKE_CURRENT_SOURCE_DIR}/triaxial.json 3 2
               "tangent check failed: stage 1, step [0-9]+: .* at C\\(xx, xx\\)%%tangent check failed: stage 2, step [0-9]+: " "-DARGS=--check-tangent --perturb-tangent 1e-5 --quiet")
  # checks: a deliberately wrong closed form and a wrong reference CSV exit 3 naming the worst row
  point_expect("point: check fails on a wrong value" ${CMAKE_CURRENT_SOURCE_DIR}/bad/wrong_check.json 3 1
               "check failed: checks\\[1\\]: sigma_zz_pa at time 1 s \\(step 10\\): value 9500000, reference 12788461.54, \\|difference\\| 3.29e\\+06 > tolerance 1.28e-05")
  point_expect("point: check fails on a wrong reference CSV" ${CMAKE_CURRENT_SOURCE_DIR}/bad/wrong_reference.json 3 1
               "check failed: checks\\[1\\]: eps_xx at time 1 s \\(step 10\\): value -0.0003, reference -0.00025")
  # the softening check compares every row that has flowed: unloading leaves the edge and fails it
  point_expect("point: softening check fails off the edge" ${CMAKE_CURRENT_SOURCE_DIR}/bad/wrong_softening.json 3 1
               "check failed: checks\\[1\\]: sigma_zz_pa at time 2 s \\(step 60\\): value -2179263.862, reference -3129263.862")
  # path.gp names the files beside it: gnuplot redraws path.png from inside the run folder
  find_program(GNUPLOT gnuplot)
  if(GNUPLOT)
    add_test(NAME "point: gnuplot path.gp in the run folder"
             COMMAND ${CMAKE_COMMAND} -DGNUPLOT=${GNUPLOT} -DPROGRAM=$<TARGET_FILE:icefrac-point>
                     -DFILE=${CMAKE_CURRENT_SOURCE_DIR}/triaxial.json -DWORK=${CMAKE_CURRENT_BINARY_DIR}/gnuplot
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_gnuplot.cmake)
  endif()
  add_test(NAME "point: default path" COMMAND icefrac-point --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/runs/default)
  # bad files: exit 2, one line per error naming the file, the line and the JSON key (array
  # elements counted from 1), or the line and column of a syntax error
  function(bad_path name lines expect)
    point_expect("point: bad path ${name}" ${CMAKE_CURRENT_SOURCE_DIR}/bad/${name}.json 2 ${lines} "${expect}")
  endfunction()
  bad_path(unknown_key 1 "unknown_key.json:5: stages\\[1\\]\\.strian: unknown key")
  bad_path(bad_checks 4 "bad_checks.json:6: checks\\[1\\]\\.at_time: 2 is out of range%%bad_checks.json:7: checks\\[2\\]\\.column: \"sigma_zz\" is not a numeric column%%bad_checks.json:7: checks\\[2\\]\\.tolerance: missing%%bad_checks.json:8: checks\\[3\\]\\.value: not a key of a reference check")
  bad_path(bad_reference 3 "bad_reference.csv:2: column 2: \"abc\" is not a finite number%%bad_reference.csv:3: 1 values under 2 columns%%bad_reference.csv:1: no column \"eps_xx\"")
  bad_path(material_range 1 "material_range.json:3: material: .*'c' = -1 is outside the valid range")
  bad_path(syntax 1 "syntax.json:3:[0-9]+: syntax error")
  bad_path(old_fluidity_key 1 "old_fluidity_key.json:3: material.gamma_per_MPa_s: renamed gamma_per_Pa_s.*1e-6")
  bad_path(non_finite 2 "non_finite.json:3: material.nu: must be a finite number, got NaN%%non_finite.json:7: stages\\[2\\]\\.strain\\.zz: must be a finite number, got 1e400")
  bad_path(out_of_range 4 "out_of_range.json:5: stages\\[1\\]\\.strain\\.zz: -1e\\+?10 is out of range \\[-1, 1\\]%%out_of_range.json:6: stages\\[2\\]\\.stress\\.zz: -1e\\+?12 is out of range \\[-1e10, 1e10\\] Pa%%out_of_range.json:7: stages\\[3\\]\\.end_time: 1e\\+?300 is out of range \\[0, 1e9\\] s%%out_of_range.json:7: stages\\[3\\]\\.strian: unknown key")
  # the hardening block: each kind of mistake at its key, the kernels' range checks included
  bad_path(hardening_unknown_curve 1 "hardening_unknown_curve.json:4: material\\.hardening\\.curve: \"cubic\" is not one of exponential, linear, tabulated")
  bad_path(hardening_missing_key 1 "hardening_missing_key.json:4: material\\.hardening\\.kappa_scale: missing")
  bad_path(hardening_wrong_type 1 "hardening_wrong_type.json:5: material\\.hardening\\.modulus: must be a finite number, got \"-5e7\"")
  bad_path(hardening_foreign_key 1 "hardening_foreign_key.json:5: material\\.hardening\\.bound: not a parameter with \"curve\": \"exponential\"")
  bad_path(hardening_range 1 "hardening_range.json:5: material\\.hardening\\.bound: .*'bound' = 2000000 is outside the valid range \\[0, initial\\] Pa when softening")
  bad_path(hardening_table_range 5 "hardening_table_range.json:3: material\\.c: not with a tabulated \"hardening\"%%hardening_table_range.json:5: material\\.hardening\\.points\\[1\\]: .*'kappa' = 0.001 .*0 for the first point%%hardening_table_range.json:8: material\\.hardening\\.points\\[4\\]: .*strictly increasing%%hardening_table_range.json:9: material\\.hardening\\.points\\[5\\]: .*'c' = -1 is outside the valid range%%hardening_table_range.json:10: material\\.hardening\\.points\\[6\\]: expected a point \\[kappa, c\\]")
  bad_path(hardening_too_many_points 1 "hardening_too_many_points.json:5: material\\.hardening\\.points: 17 points, at most 16")
  bad_path(hardening_sharp_only 3 "hardening_sharp_only.json:4: material\\.corners: \"rounded\" cannot harden%%hardening_sharp_only.json:5: material\\.sigma_T: not with \"hardening\"%%hardening_sharp_only.json:6: material\\.overstress: \"power\" not with \"hardening\"")
  bad_path(softening_check 2 "softening_check.json:8: checks\\[1\\]\\.tolerance: .*give relative_tolerance alone%%softening_check.json:7: checks\\[1\\]\\.softening: .*needs material\\.hardening and material\\.integrator \"implicit\"")
endif()
