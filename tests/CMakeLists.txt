find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(icedem_tests
  unit/test_vec_quat.cpp
  unit/test_stage_profile.cpp
  unit/test_neighbor_list.cpp
  unit/test_geometry.cpp
  unit/test_mesh.cpp
  unit/test_stl.cpp
  unit/test_timestep.cpp
  unit/test_sheet.cpp
  unit/test_random_sheet.cpp
  unit/test_vtk.cpp
  unit/test_checkpoint.cpp
  unit/test_output_folder.cpp
  unit/test_scenario.cpp
  unit/test_peaks.cpp
  unit/test_psd.cpp
  unit/test_iso19906.cpp
  unit/test_failure_summary.cpp
  unit/test_strength_fit.cpp
  unit/test_scenario_bending.cpp
  unit/test_scenario_schema.cpp
  unit/test_strength_scatter.cpp
  unit/test_load_record.cpp
  unit/test_statistics.cpp
  unit/test_breaking.cpp
  unit/test_ensemble.cpp
  unit/test_decomposition.cpp
  physics/test_contact.cpp
  physics/test_bond.cpp
  physics/test_conservation.cpp
  physics/test_structures.cpp
  physics/test_water.cpp
  physics/test_bending.cpp
  physics/test_solid_ice.cpp
  physics/test_spring_mount.cpp
)
target_include_directories(icedem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(icedem_tests PRIVATE ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(icedem_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
# label unit: the unit and physics tests, the `quick` test preset (a couple of minutes)
gtest_discover_tests(icedem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS unit)

# The allocation counter replaces the global operator new, which the sanitizers' own allocator
# owns in the sanitizer build: there the test is left out.
if(NOT ICEDEM_SANITIZE)
  add_executable(icedem_alloc_tests unit/test_no_alloc.cpp)
  target_link_libraries(icedem_alloc_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
  gtest_discover_tests(icedem_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

# add_output_test(NAME REGEX COMMAND [ARGS...]): passes when the command exits with 0 and its
# output matches REGEX (tests/cli/expect_output.sh; PASS_REGULAR_EXPRESSION alone would ignore the
# exit code). A target name as COMMAND is replaced by its file.
function(add_output_test name regex command)
  if(TARGET ${command})
    set(command $<TARGET_FILE:${command}>)
  endif()
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_output.sh "${regex}"
                                ${command} ${ARGN})
endfunction()

add_output_test(cli.version "icedem [0-9]+\\.[0-9]+\\.[0-9]+(\\+g[0-9a-f]+(\\.dirty)?)?$" icedem --version)
add_output_test(cli.revision "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/revision.sh ${CMAKE_COMMAND}
         ${PROJECT_SOURCE_DIR}/cmake/revision.cmake ${CMAKE_CURRENT_BINARY_DIR}/cli-revision)
add_output_test(cli.help "bench.*run.*check.*analyze.*report.*calibrate" icedem --help)
add_output_test(cli.bench_help "--nx" icedem bench --help)
add_test(NAME cli.bad_option_exit_2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_output.sh --exit 2
                 "--nx: Value -5 not in range" $<TARGET_FILE:icedem> bench --nx -5)
add_output_test(cli.run_help "--resume" icedem run --help)
add_output_test(cli.run_time_step_override "time step 1e-05 s \\(set; the automatic choice would be"
                icedem run ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-cone.toml
                --out ${CMAKE_CURRENT_BINARY_DIR}/run-override --force --duration 0.002
                --set run.time_step=1e-5)
add_output_test(cli.bench_json "\"simd_lanes\":[248],.*\"particle_steps_per_s\".*\"state_hash\".*\"profile\".*\"bonds\".*\"memory\".*\"bytes_per_particle\".*\"peak_resident_bytes\""
                icedem bench --nx 20 --ny 20 --steps 50 --threads 1)
add_output_test(cli.bench_cone "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_cone.sh
                $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/cli-bench-cone)
add_output_test(cli.schema_markdown_is_the_document "PASS$" bash
         ${CMAKE_CURRENT_SOURCE_DIR}/cli/schema_document.sh $<TARGET_FILE:icedem>
         ${PROJECT_SOURCE_DIR}/docs/scenario-format.md ${CMAKE_CURRENT_BINARY_DIR}/schema-doc-tables.md)

# the library's folders are layers with no include going up or sideways (tools/check-layers.py)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layers.includes_go_down COMMAND ${Python3_EXECUTABLE}
         ${PROJECT_SOURCE_DIR}/tools/check-layers.py ${PROJECT_SOURCE_DIR}/src/icedem)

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
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_sample.sh $<TARGET_FILE:icedem_vtk_sample>
                 ${vtk_sample_dir})
set_tests_properties(io.vtk_sample PROPERTIES FIXTURES_SETUP vtk_sample)
add_test(NAME io.vtk_readback COMMAND ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP} ${vtk_sample_dir})
add_test(NAME io.vtk_check_series
         COMMAND ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP} --check-series ${vtk_sample_dir}/sample.pvd)
# a renamed array and a truncated snapshot: the series check fails and names both
add_output_test(io.vtk_check_series_rejects_damage "PASS$" bash
         ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_damaged_series.sh ${vtk_sample_dir}
         ${CMAKE_CURRENT_BINARY_DIR}/vtk-damaged ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP})
set_tests_properties(io.vtk_readback io.vtk_check_series io.vtk_check_series_rejects_damage
                     PROPERTIES FIXTURES_REQUIRED vtk_sample)

# scenario files and `icedem run` / `icedem check`
set(tiny_cone ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-cone.toml)
add_output_test(cli.check_example
  "# model: 2294 particles \\(62 columns x 37 rows x 1 layers, 0.03203 m thick\\), 4489 bonds"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/small-cone.toml)
add_output_test(cli.check_random_sheet_layout
  "# model: [0-9]+ particles \\([0-9]+ per layer x 1 layers, 0.032 m thick\\)"
  icedem check ${tiny_cone} --set ice.packing=random)
add_output_test(cli.bad_input "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-bad-input)
add_output_test(cli.bad_options "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_options.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-bad-options)
add_output_test(cli.run_outputs "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_outputs.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-run-outputs
         ${ICEDEM_VTK_PYTHON} ${ICEDEM_READ_VTP})
add_output_test(cli.resume_identity "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_identity.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-resume)
# a completed run extended and stopped on its way: no stale status or analysis
add_output_test(cli.resume_extension "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_extension.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-resume-extension)
# the same with scattered bond strengths (rebuilt from the resolved scenario on resume)
add_output_test(cli.resume_identity_weibull "PASS$" bash
         ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_identity.sh $<TARGET_FILE:icedem> ${tiny_cone}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-resume-weibull --set bond.strength_distribution=weibull
         --set bond.weibull_modulus=5)
# a cone on a spring: its motion rests in the checkpoint, so that a resume is exact
add_output_test(cli.resume_identity_spring_mount "PASS$" bash
         ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_identity.sh $<TARGET_FILE:icedem> ${tiny_cone}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-resume-spring-mount --set structure.mount_mass=20
         --set structure.mount_frequency=[8,0,0] --set structure.mount_damping=[0.05,0,0])
add_output_test(cli.resume_identity_modes "PASS$" bash
         ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_identity.sh $<TARGET_FILE:icedem> ${tiny_cone}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-resume-modes --set structure.mode_mass=[20,5]
         --set structure.mode_frequency=[8,30] --set structure.mode_damping=[0.05,0.02]
         --set structure.mode_shape=[[1,0,0],[0.5,0,0.2]])
add_output_test(cli.write_failure "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/write_failure.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-write-failure)
# Faults in every write and kills inside them (libfiu's POSIX preload library, Debian's
# libfiu-dev, with tests/faults/fault_point.cpp: the N-th call of open, write, fsync, rename,
# fputs, fwrite or fflush fails or is killed; label faults, about 2 minutes). Not under the
# sanitizers: their runtime must come first in the process, before any preloaded library.
find_library(ICEDEM_FIU_LIBRARY fiu)
find_file(ICEDEM_FIU_POSIX_PRELOAD fiu_posix_preload.so PATHS /usr/lib/fiu /usr/local/lib/fiu)
if(ICEDEM_FIU_LIBRARY AND ICEDEM_FIU_POSIX_PRELOAD AND NOT ICEDEM_SANITIZE)
  add_library(icedem_fault_point SHARED faults/fault_point.cpp)
  target_link_libraries(icedem_fault_point PRIVATE ${ICEDEM_FIU_LIBRARY})
  add_output_test(cli.fault_injection "PASS$" ${Python3_EXECUTABLE}
           ${CMAKE_CURRENT_SOURCE_DIR}/cli/fault_injection.py $<TARGET_FILE:icedem> ${tiny_cone}
           ${CMAKE_CURRENT_BINARY_DIR}/cli-fault-injection $<TARGET_FILE:icedem_fault_point>
           ${ICEDEM_FIU_POSIX_PRELOAD})
  set_tests_properties(cli.fault_injection PROPERTIES LABELS faults)
elseif(NOT ICEDEM_SANITIZE)
  message(STATUS "libfiu (libfiu-dev) not found: the fault-injection test is left out")
endif()
# 20 kills (SIGKILL) of a run and 20 of an ensemble at random moments, each resumed (label faults)
add_output_test(cli.kill_anywhere "PASS$" ${Python3_EXECUTABLE}
         ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_anywhere.py $<TARGET_FILE:icedem> ${tiny_cone}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-kill-anywhere)
set_tests_properties(cli.kill_anywhere PROPERTIES LABELS faults)
add_output_test(cli.non_finite_stops_cleanly "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/non_finite.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-non-finite)
add_output_test(cli.set_before_and_after_the_scenario "length = 0\\.5[^#]*width = 0\\.3"
                icedem check --set ice.length=0.5 ${tiny_cone} --set ice.width=0.3)
add_output_test(cli.analyze "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli-analyze)
find_python_with(ICEDEM_TOML_PYTHON "import tomllib" "tomllib (Python 3.11 or later)")
# the tools that take the icedem module's statistics (compare_ensembles.py, failure_map.py):
# where the module is built, with its interpreter and this build's package first on the path
if(ICEDEM_PYTHON)
  set(tools_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  add_output_test(cli.failure_map "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/failure_map.sh
           $<TARGET_FILE:icedem> ${tiny_cone} ${Python_EXECUTABLE}
           ${PROJECT_SOURCE_DIR}/tools/failure_map.py ${CMAKE_CURRENT_BINARY_DIR}/cli-failure-map)
  add_output_test(cli.compare_ensembles "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_ensembles.sh
           ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/compare_ensembles.py
           ${CMAKE_CURRENT_BINARY_DIR}/cli-compare-ensembles)
  set_tests_properties(cli.failure_map cli.compare_ensembles PROPERTIES ENVIRONMENT "${tools_env}")
endif()
# `icedem report`: its script needs Python 3.11 with matplotlib and numpy
find_python_with(ICEDEM_PLOT_PYTHON "import tomllib, matplotlib, numpy"
                 "matplotlib and numpy (python3-matplotlib, python3-numpy), for the report test")
add_output_test(cli.report "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli-report ${ICEDEM_PLOT_PYTHON})
# the run's and the ensemble's report pages rendered by headless Chromium (Debian's chromium):
# every image decoded, no raw markup in the visible text
find_program(ICEDEM_CHROMIUM NAMES chromium chromium-browser)
if(ICEDEM_CHROMIUM AND ICEDEM_PLOT_PYTHON)
  add_output_test(cli.report_in_browser "PASS$" ${Python3_EXECUTABLE}
           ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_in_browser.py $<TARGET_FILE:icedem> ${tiny_cone}
           ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
           ${CMAKE_CURRENT_BINARY_DIR}/cli-report-in-browser ${ICEDEM_PLOT_PYTHON} ${ICEDEM_CHROMIUM})
else()
  message(STATUS "chromium not found: the reports are not checked in a browser")
endif()
# a structure on springs and on modes (after ICEDEM_PLOT_PYTHON: its report's response plot)
add_output_test(cli.spring_mount "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/spring_mount.sh
         $<TARGET_FILE:icedem> ${Python3_EXECUTABLE} ${tiny_cone}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-spring-mount ${ICEDEM_PLOT_PYTHON})
# the virtual tests of scenarios/benchmarks/ (floating strips and the in-situ cantilever): bad
# input, and each test's strength at D = h, one seed, against its measured value (three runs of
# about a minute each at release speed: label "benchmark", which the ASan preset leaves out)
add_output_test(cli.benchmarks_bad_input "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/benchmarks.sh
         $<TARGET_FILE:icedem> ${ICEDEM_TOML_PYTHON} ${PROJECT_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-benchmarks-input bad_input)
add_output_test(cli.benchmarks_strength "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/benchmarks.sh
         $<TARGET_FILE:icedem> ${ICEDEM_TOML_PYTHON} ${PROJECT_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/cli-benchmarks edge slope cantilever)
set_tests_properties(cli.benchmarks_strength PROPERTIES LABELS benchmark)
add_output_test(cli.ensemble_help "--resume" icedem ensemble --help)
# `icedem ensemble`: runs, statistics, thread-count independence, resume, bad input
add_output_test(cli.ensemble "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ensemble.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${CMAKE_CURRENT_BINARY_DIR}/cli-ensemble)
# `mpirun -np N icedem ensemble`: the runs over the ranks give one process's files; the commands
# but run and bench refuse several ranks (only where icedem is linked with MPI and mpiexec is found)
if(ICEDEM_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_output_test(cli.mpi_ensemble "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_ensemble.sh
           $<TARGET_FILE:icedem> ${MPIEXEC_EXECUTABLE} ${tiny_cone}
           ${CMAKE_CURRENT_BINARY_DIR}/cli-mpi-ensemble)
  set_tests_properties(cli.mpi_ensemble PROPERTIES LABELS mpi)
  # `mpirun -np N icedem bench`: one simulation over the ranks, one process's bits
  add_output_test(cli.mpi_bench "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_bench.sh
           $<TARGET_FILE:icedem> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/cli-mpi-bench)
  set_tests_properties(cli.mpi_bench PROPERTIES LABELS mpi)
  # `mpirun -np N icedem run`: one process's files, resumes across rank counts, SIGINT, bad input
  add_output_test(cli.mpi_run "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_run.sh
           $<TARGET_FILE:icedem> ${MPIEXEC_EXECUTABLE} ${tiny_cone}
           ${CMAKE_CURRENT_BINARY_DIR}/cli-mpi-run)
  set_tests_properties(cli.mpi_run PROPERTIES LABELS mpi)
endif()
add_output_test(cli.ensemble_report "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ensemble_report.sh
         $<TARGET_FILE:icedem> ${tiny_cone} ${PROJECT_SOURCE_DIR}/scenarios/reference/hsva-1010.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli-ensemble-report ${ICEDEM_PLOT_PYTHON})
add_output_test(cli.calibrate "PASS$" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate.sh
         $<TARGET_FILE:icedem> ${PROJECT_SOURCE_DIR}/scenarios/three-point-bending.toml
         ${ICEDEM_PLOT_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/cli-calibrate ${tiny_cone})
add_output_test(cli.check_hsva_1010_paper
  "# model: 38844 particles \\(249 columns x 156 rows x 1 layers, 0.03203 m thick\\), 77283 bonds"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010-paper.toml)
# the faithful sheet (shortened) weighs as solid ice; its bonds come from its cantilevers' fit
add_output_test(cli.check_hsva_1010
  "fit-random-weibull5-cantilever.json \\(a = 0 Pa, b = 1, c = 177951 Pa.*mass model solid: 29.47 kg/m\\^2"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010.toml --set ice.length=3 --set ice.width=2.5)
# the water under the plate: rho_w l_c on the intact sheet, each piece its own share (or not)
add_output_test(cli.check_plate_added_mass_per_piece
  "rho_w l_c = 351 kg/m\\^2 of vertical added mass, 11.9 times the sheet's own; each piece its own, 0.424 rho_w sqrt\\(A / pi\\) per unit area for a piece of plan area A, the whole of it from A = 2.15 m\\^2"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010.toml --set ice.length=3 --set ice.width=2.5
  --set water.plate_added_mass=true)
add_output_test(cli.check_plate_added_mass_whole_plate
  "rho_w l_c = 351 kg/m\\^2 .*; every particle the whole of it, broken pieces too"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010.toml --set ice.length=3 --set ice.width=2.5
  --set water.plate_added_mass=true --set water.plate_added_mass_per_piece=false)
# a 1 m x 1 m sheet is smaller than that: (4 / (3 pi)) sqrt(1 m^2 / pi) / 0.351 m = 0.682
add_output_test(cli.check_plate_added_mass_small_sheet
  "rho_w l_c = 351 kg/m\\^2 of vertical added mass, of which the intact sheet carries 0.682, 8.13 times the sheet.s own"
  icedem check ${PROJECT_SOURCE_DIR}/scenarios/hsva-1010.toml --set ice.length=1 --set ice.width=1
  --set water.plate_added_mass=true)

# Slow validation (label "slow", not in the default suite; ctest --preset slow, after a release
# build): the shortened HSVA test 1010 case runs end to end (about 10 minutes on two cores), and
# the default calibration sweep reproduces the built-in fit (below). The slow suite is green when
# the program works.
# The validation targets (label "targets"; ctest --preset targets) say how far the model is from
# the tank: the shortened case against the tank's figures. They fail while the model misses the
# tank, and print by how much. (A single fracturing run is one realisation, its scatter as large
# as a time step's effect: the time step and the sheet size are checked on ensembles, below.)
set(hsva_dir ${CMAKE_CURRENT_BINARY_DIR}/validation-hsva-1010)
set(check_hsva ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_hsva.py)
add_test(NAME validation.hsva_1010_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/hsva_run.sh $<TARGET_FILE:icedem>
                 ${PROJECT_SOURCE_DIR} ${hsva_dir}/base)
set_tests_properties(validation.hsva_1010_run PROPERTIES FIXTURES_SETUP hsva_base)
add_test(NAME validation.hsva_1010_targets COMMAND ${Python3_EXECUTABLE} ${check_hsva} ${hsva_dir}/base)
set_tests_properties(validation.hsva_1010_targets PROPERTIES FIXTURES_REQUIRED hsva_base)
set_tests_properties(validation.hsva_1010_run PROPERTIES LABELS slow TIMEOUT 5400)
set_tests_properties(validation.hsva_1010_targets PROPERTIES LABELS targets TIMEOUT 5400)

# Convergence on ensembles (label "targets"; hours on two cores: 5 runs of the shortened case take
# about 2 hours, at half the time step about 4, on the full 5 m width about 4): the ensemble means
# at dt and dt/2, and on the shortened 2.5 m sheet and the tank's 5 m width, must agree within
# the 95 % Welch interval of their difference (tools/compare_ensembles.py). They report what 5
# runs can tell; the intervals' widths are printed.
set(ensemble_statistics max_force_N,mean_peak_force_N,median_peak_interval_s,dominant_frequency_Hz)
set(compare_ensembles ${PROJECT_SOURCE_DIR}/tools/compare_ensembles.py)
foreach(variant IN ITEMS dt dt_half wide)
  set(extra)
  if(variant STREQUAL "dt_half")
    set(extra --set run.time_step_safety=0.25)
  elseif(variant STREQUAL "wide")
    set(extra --set ice.width=5)
  endif()
  add_test(NAME validation.hsva_1010_ensemble_${variant}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/hsva_ensemble.sh
                   $<TARGET_FILE:icedem> ${PROJECT_SOURCE_DIR} ${hsva_dir}/ensemble_${variant} 5
                   ${extra})
  set_tests_properties(validation.hsva_1010_ensemble_${variant} PROPERTIES
                       FIXTURES_SETUP hsva_ensemble_${variant} LABELS targets TIMEOUT 36000)
endforeach()
add_test(NAME validation.hsva_1010_time_step_halved_ensembles
         COMMAND ${Python_EXECUTABLE} ${compare_ensembles} ${hsva_dir}/ensemble_dt
                 ${hsva_dir}/ensemble_dt_half --only ${ensemble_statistics})
add_test(NAME validation.hsva_1010_sheet_width_ensembles
         COMMAND ${Python_EXECUTABLE} ${compare_ensembles} ${hsva_dir}/ensemble_dt
                 ${hsva_dir}/ensemble_wide --only ${ensemble_statistics})
set_tests_properties(validation.hsva_1010_time_step_halved_ensembles PROPERTIES
                     FIXTURES_REQUIRED "hsva_ensemble_dt;hsva_ensemble_dt_half" LABELS targets
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
set_tests_properties(validation.hsva_1010_sheet_width_ensembles PROPERTIES
                     FIXTURES_REQUIRED "hsva_ensemble_dt;hsva_ensemble_wide" LABELS targets
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")

# One flexural strength whatever the test (issue 31): the faithful sheet's floating strips (edge
# load, 60 degree slope) and in-situ cantilevers, 8 seeds each (about 12 minutes on two cores),
# each within 10 % of the target at its peak. Red while the sheet's strength depends on the test.
add_test(NAME validation.strength_by_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/strength_by_test.sh
                 $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/validation-strength-by-test
                 ${PROJECT_SOURCE_DIR}/tools/strength_by_test.sh ${ICEDEM_TOML_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_strength_by_test.py)
set_tests_properties(validation.strength_by_test PROPERTIES LABELS targets TIMEOUT 7200)

# The default calibration sweep (about 12 minutes on two cores) reproduces the fit built into
# icedem (data/calibration/fit.json).
add_test(NAME validation.calibration_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/calibration_sweep.sh
                 $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/validation-sweep
                 ${ICEDEM_PLOT_PYTHON} ${Python3_EXECUTABLE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_sweep.py
                 ${PROJECT_SOURCE_DIR}/data/calibration/fit.json)
set_tests_properties(validation.calibration_sweep PROPERTIES LABELS slow TIMEOUT 5400)

# the closed forms of the tools (tools/benchmark_strength.py: the beam-column on a foundation
# against a finite-difference solution), with numpy and pytest from Debian's interpreter
find_python_with(ICEDEM_PYTEST_PYTHON "import pytest, numpy" "pytest and numpy (python3-pytest, python3-numpy)")
add_test(NAME tools.benchmark_strength
         COMMAND ${ICEDEM_PYTEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_benchmark_strength.py)

# the Python module (python/): its pytest suites, one CTest test per file, with the package of
# this build first on the path and the command-line program to compare with
if(ICEDEM_PYTHON)
  foreach(suite scenario simulation runs examples statistics)
    add_test(NAME python.${suite}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/python/tests/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ICEDEM_EXE=$<TARGET_FILE:icedem>;ICEDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2")
  endforeach()
endif()
