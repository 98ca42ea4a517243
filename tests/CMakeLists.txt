find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(icedem_tests
  unit/test_vec_quat.cpp
  unit/test_neighbor_list.cpp
  unit/test_geometry.cpp
  unit/test_mesh.cpp
  unit/test_stl.cpp
  unit/test_timestep.cpp
  unit/test_sheet.cpp
  unit/test_vtk.cpp
  unit/test_checkpoint.cpp
  unit/test_scenario.cpp
  unit/test_peaks.cpp
  unit/test_psd.cpp
  unit/test_iso19906.cpp
  unit/test_failure_summary.cpp
  unit/test_strength_fit.cpp
  unit/test_scenario_bending.cpp
  unit/test_scenario_schema.cpp
  physics/test_contact.cpp
  physics/test_bond.cpp
  physics/test_conservation.cpp
  physics/test_structures.cpp
  physics/test_water.cpp
  physics/test_bending.cpp
)
target_include_directories(icedem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(icedem_tests PRIVATE ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(icedem_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
gtest_discover_tests(icedem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The allocation counter replaces the global operator new, which the sanitizers' own allocator
# owns in the sanitizer build: there the test is left out.
if(NOT ICEDEM_SANITIZE)
  add_executable(icedem_alloc_tests unit/test_no_alloc.cpp)
  target_link_libraries(icedem_alloc_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
  gtest_discover_tests(icedem_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

add_test(NAME cli.version COMMAND icedem --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "icedem [0-9]+\\.[0-9]+")
add_test(NAME cli.help COMMAND icedem --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "bench.*check.*run")
add_test(NAME cli.bench_help COMMAND icedem bench --help)
set_tests_properties(cli.bench_help PROPERTIES PASS_REGULAR_EXPRESSION "--nx")
add_test(NAME cli.bad_option_exit_2
         COMMAND sh -c "\"$1\" bench --nx -5; test $? -eq 2" sh $<TARGET_FILE:icedem>)
add_test(NAME cli.run_help COMMAND icedem run --help)
set_tests_properties(cli.run_help PROPERTIES PASS_REGULAR_EXPRESSION "--resume")
add_test(NAME cli.run_time_step_override
         COMMAND sh -c "\"$1\" run \"$3\" --out \"$2\" --force --duration 0.002 --set run.time_step=1e-5"
                 sh $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/run-override
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-cone.toml)
set_tests_properties(cli.run_time_step_override PROPERTIES
  PASS_REGULAR_EXPRESSION "time step 1e-05 s \\(set; the automatic choice would be")
add_test(NAME cli.schema_markdown_is_the_document
         COMMAND sh -c "sed -n '/<!-- schema:begin/,/<!-- schema:end/p' \"$2\" > \"$3\" && \"$1\" schema --markdown | grep -v '^$' | diff \"$3\" -"
                 sh $<TARGET_FILE:icedem> ${PROJECT_SOURCE_DIR}/docs/scenario-format.md
                 ${CMAKE_CURRENT_BINARY_DIR}/schema-doc-tables.md)
add_test(NAME cli.bench_json COMMAND icedem bench --nx 20 --ny 20 --steps 50 --threads 1)
set_tests_properties(cli.bench_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"particle_steps_per_s\".*\"state_hash\"")

# the code follows .clang-format
add_test(NAME format.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-format.sh)

# VTK snapshots (src/icedem/io/vtk.cpp) read back by VTK's own XML reader. icedem_vtk_sample
# writes a small known simulation and the values its arrays should hold; io/read_vtp.py checks them
# (and, with --check-series, the structure of any snapshot series).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# Debian's Python packages (python3-vtk9, python3-matplotlib, ...) install into the system
# interpreter: a python3 that comes first in PATH (pyenv, a virtual environment) may not see them,
# then /usr/bin/python3 is taken. find_python_with(VAR CODE DOC) sets the cache variable VAR to the
# first interpreter that runs CODE; without one, to Python3_EXECUTABLE, and the tests that use it
# fail and say why.
function(find_python_with var code doc)
  if(NOT ${var})
    foreach(candidate IN ITEMS "${Python3_EXECUTABLE}" /usr/bin/python3)
      execute_process(COMMAND "${candidate}" -c "${code}" RESULT_VARIABLE failed
                      OUTPUT_QUIET ERROR_QUIET)
      if(failed EQUAL 0)
        set(${var} "${candidate}" CACHE FILEPATH "Python interpreter with ${doc}")
        return()
      endif()
    endforeach()
    message(WARNING "No Python interpreter here imports ${doc}: the tests that need it will fail "
                    "until it is installed (tools/setup.sh)")
    set(${var} "${Python3_EXECUTABLE}" PARENT_SCOPE)
  endif()
endfunction()
find_python_with(ICEDEM_VTK_PYTHON "import vtkmodules.vtkIOXML"
                 "VTK's module (python3-vtk9), for the snapshot read-back tests")
set(ICEDEM_READ_VTP ${CMAKE_CURRENT_SOURCE_DIR}/io/read_vtp.py)

add_executable(icedem_vtk_sample io/vtk_sample.cpp)
target_link_libraries(icedem_vtk_sample PRIVATE icedem_core icedem_warnings)
target_include_directories(icedem_vtk_sample PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

set(vtk_sample_dir ${CMAKE_CURRENT_BINARY_DIR}/vtk-sample)
add_test(NAME io.vtk_sample
         COMMAND sh -c "rm -rf \"$2\" && \"$1\" \"$2\"" sh $<TARGET_FILE:icedem_vtk_sample>
                 ${vtk_sample_dir})
set_tests_properties(io.vtk_sample PROPERTIES FIXTURES_SETUP vtk_sample)
add_test(NAME io.vtk_readback COMMAND ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP} ${vtk_sample_dir})
add_test(NAME io.vtk_check_series
         COMMAND ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP} --check-series ${vtk_sample_dir}/sample.pvd)
# a renamed array and a truncated snapshot: the series check fails and names both
add_test(NAME io.vtk_check_series_rejects_damage
         COMMAND sh -c "rm -rf \"$2\" && mkdir -p \"$2/more\" && cp \"$1/sample.pvd\" \"$2/\" && \
sed 's/Name=\"radius\"/Name=\"radiux\"/' \"$1/sample.vtp\" > \"$2/sample.vtp\" && \
head -c 3000 \"$1/more/sample_1.vtp\" > \"$2/more/sample_1.vtp\" || exit 2; \
out=$(\"$3\" \"$4\" --check-series \"$2/sample.pvd\" 2>&1); rc=$?; printf '%s\\n' \"$out\"; \
test $rc -eq 1 && printf '%s' \"$out\" | grep -q \"'radius' is missing\" && \
printf '%s' \"$out\" | grep -q 'more/sample_1.vtp: VTK'"
                 sh ${vtk_sample_dir} ${CMAKE_CURRENT_BINARY_DIR}/vtk-damaged ${ICEDEM_VTK_PYTHON}
                 ${ICEDEM_READ_VTP})
set_tests_properties(io.vtk_readback io.vtk_check_series io.vtk_check_series_rejects_damage
                     PROPERTIES FIXTURES_REQUIRED vtk_sample)

# scenario files and `icedem run` / `icedem check`
set(tiny_cone ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-cone.toml)
add_test(NAME cli.check_example
         COMMAND icedem check ${PROJECT_SOURCE_DIR}/scenarios/small-cone.toml)
set_tests_properties(cli.check_example PROPERTIES PASS_REGULAR_EXPRESSION
  "# model: 2294 particles \\(62 columns x 37 rows x 1 layers, 0.03203 m thick\\), 4489 bonds")
add_test(NAME cli.bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-bad-input)
add_test(NAME cli.run_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_outputs.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-run-outputs
         ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP})
add_test(NAME cli.resume_identity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_identity.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-resume)
add_test(NAME cli.non_finite_stops_cleanly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/non_finite.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-non-finite)
set_tests_properties(cli.bad_input cli.run_outputs cli.resume_identity cli.non_finite_stops_cleanly
                     PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME cli.set_before_and_after_the_scenario
         COMMAND icedem check --set ice.length=0.5 ${tiny_cone} --set ice.width=0.3)
set_tests_properties(cli.set_before_and_after_the_scenario PROPERTIES
  PASS_REGULAR_EXPRESSION "length = 0\\.5[^#]*width = 0\\.3")
add_test(NAME cli.analyze COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli-analyze)
set_tests_properties(cli.analyze PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
# `icedem report`: its script needs Python 3.11 with matplotlib and numpy
find_python_with(ICEDEM_PLOT_PYTHON "import tomllib, matplotlib, numpy"
                 "matplotlib and numpy (python3-matplotlib, python3-numpy), for the report test")
add_test(NAME cli.report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli-report ${ICEDEM_PLOT_PYTHON})
set_tests_properties(cli.report PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME cli.calibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate.sh
         $<TARGET_FILE:icedem> ${PROJECT_SOURCE_DIR}/scenarios/three-point-bending.toml
         ${ICEDEM_PLOT_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/cli-calibrate ${tiny_cone})
set_tests_properties(cli.calibrate PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME cli.check_hsva_1010
         COMMAND icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010.toml)
set_tests_properties(cli.check_hsva_1010 PROPERTIES PASS_REGULAR_EXPRESSION
  "# model: 38844 particles \\(249 columns x 156 rows x 1 layers, 0.03203 m thick\\), 77283 bonds")

# Slow validation (label "slow", not in the default suite; ctest --preset slow, after a release
# build): the shortened HSVA test 1010 case against the tank's figures, and the same case with the
# time step halved against it. About 10 + 20 minutes on two cores (one after the other).
set(hsva_dir ${CMAKE_CURRENT_BINARY_DIR}/validation-hsva-1010)
set(check_hsva ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_hsva.py)
add_test(NAME validation.hsva_1010_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/hsva_run.sh $<TARGET_FILE:icedem>
                 ${PROJECT_SOURCE_DIR} ${hsva_dir}/base)
add_test(NAME validation.hsva_1010_dt_half_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/hsva_run.sh $<TARGET_FILE:icedem>
                 ${PROJECT_SOURCE_DIR} ${hsva_dir}/dt_half --set run.time_step_safety=0.25)
set_tests_properties(validation.hsva_1010_run PROPERTIES FIXTURES_SETUP hsva_base)
set_tests_properties(validation.hsva_1010_dt_half_run PROPERTIES FIXTURES_SETUP hsva_dt_half)
add_test(NAME validation.hsva_1010_targets COMMAND ${Python3_EXECUTABLE} ${check_hsva} ${hsva_dir}/base)
set_tests_properties(validation.hsva_1010_targets PROPERTIES FIXTURES_REQUIRED hsva_base)
add_test(NAME validation.hsva_1010_time_step_halved
         COMMAND ${Python3_EXECUTABLE} ${check_hsva} ${hsva_dir}/base --compare ${hsva_dir}/dt_half)
set_tests_properties(validation.hsva_1010_time_step_halved PROPERTIES
                     FIXTURES_REQUIRED "hsva_base;hsva_dt_half")
set_tests_properties(validation.hsva_1010_run validation.hsva_1010_dt_half_run
                     validation.hsva_1010_targets validation.hsva_1010_time_step_halved
                     PROPERTIES LABELS slow TIMEOUT 5400)
set_tests_properties(validation.hsva_1010_targets validation.hsva_1010_time_step_halved
                     PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")

# The default calibration sweep (about 12 minutes on two cores) reproduces the fit built into
# icedem (data/calibration/fit.json).
add_test(NAME validation.calibration_sweep
         COMMAND sh -c "rm -rf \"$2\" && \"$1\" calibrate sweep --out \"$2\" --quiet --python \"$3\" >/dev/null && \"$4\" \"$5\" \"$2\" \"$6\""
                 sh $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/validation-sweep
                 ${ICEDEM_PLOT_PYTHON} ${Python3_EXECUTABLE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_sweep.py
                 ${PROJECT_SOURCE_DIR}/data/calibration/fit.json)
set_tests_properties(validation.calibration_sweep PROPERTIES LABELS slow TIMEOUT 5400
                     PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
